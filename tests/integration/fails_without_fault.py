#!/usr/bin/python3
"""A scenario with its faults and hidden effects removed (`pta-harness run --without-faults`) must FAIL, on a check
and not on a broken run: a scenario that passes with or without its fault tests nothing. For a scenario that fails
on purpose (expect_failure), some check other than that testcase must fail.

usage: fails_without_fault.py SCENARIO OUT"""
import json
import os
import subprocess
import sys

BUILD = os.environ["PTA_BUILD"]
scenario, out = sys.argv[1], sys.argv[2]
run = subprocess.run([f"{BUILD}/bin/pta-harness", "run", scenario, "--without-faults", "--out", out],
                     capture_output=True, text=True, timeout=600)
print(run.stdout.strip())
summary = json.load(open(os.path.join(out, "summary.json")))
failing = [c for c in summary["checks"] if not c["passed"] and not c["probe"]]
for c in failing:
    print(f"fails without its fault: {c['name']}: {c['message']}")
if summary["error"]:
    print(f"FAILED: the run did not complete ({summary['error']}): a broken run proves nothing about the checks")
    sys.exit(1)
if run.returncode != 1 or not failing:
    print(f"FAILED: without its fault the scenario still passes (exit {run.returncode}, no failing check)")
    sys.exit(1)
print(f"ok: {len(failing)} of {len(summary['checks'])} checks fail without the fault")
