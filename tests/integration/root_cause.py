#!/usr/bin/python3
"""CI-grade results (issue 16). A controller build that exits mid-run (pta-controller stopped by timeout after 1 s of
wall time) is one failure, testcase 'process controller build'; every check whose span reaches past the cut is
skipped, naming the cause, the ones before it are judged, and the safe state after it is judged and passes. A run
that cannot start (a SocketCAN interface this host lacks) still writes junit.xml (one error testcase, 'run starts',
naming the cause) and summary.json, exit 2. Both files valid JUnit (xmllint, tests/junit/junit.xsd); summary.json
carries the program's version and commit, the UTC start time and the host."""
import json
import os
import re
import stat
import subprocess
import sys

from rig_processes import BUILD, SOURCE, fail, junit_outcomes

work = os.path.join(sys.argv[1], "root-cause")
os.makedirs(work, exist_ok=True)
harness = os.path.join(BUILD, "bin/pta-harness")
fig7 = os.path.join(SOURCE, "scenarios/paper_fig7.yaml")
# paper_fig7 lasting 60 s: 10 s ran in about 1 s of wall time, so a controller stopped after 1 s could outlive the run.
long_fig7 = os.path.join(work, "paper_fig7_60s.yaml")
with open(fig7) as original, open(long_fig7, "w") as longer:
    longer.write(re.sub(r"(?m)^duration: .*$", "duration: 60.0", original.read())
                 .replace("plant: plants/", f"plant: {SOURCE}/scenarios/plants/")
                 .replace("controller: controllers/", f"controller: {SOURCE}/scenarios/controllers/"))


dies = os.path.join(work, "controller-that-exits")
with open(dies, "w") as script:
    script.write(f'#!/bin/sh\nexec timeout 1 {os.path.join(BUILD, "bin/pta-controller")} "$@"\n')
os.chmod(dies, os.stat(dies).st_mode | stat.S_IXUSR)
out = os.path.join(work, "exits")
run = subprocess.run([harness, "run", long_fig7, "--out", out, "--controller-build", dies], capture_output=True,
                     text=True, timeout=120)
if run.returncode != 1:
    fail(f"exit {run.returncode}, 1 expected:\n{run.stderr}")
cases = junit_outcomes(out)
failures = [name for name, (status, _) in cases.items() if status in ("failure", "error")]
if failures != ["process controller build"]:
    fail(f"one root cause, one failure expected; failing: {failures}")
summary = json.load(open(os.path.join(out, "summary.json")))
cut = float(re.search(r"at t = ([0-9.]+) s", cases["run completes"][1])[1])
for check in summary["checks"]:
    status, message = cases[check["name"]]
    span_end = re.search(r"ended \(t = ([0-9.]+) s\)", message)
    if check["name"] == "safe_state_within":
        if status != "passed":
            fail(f"safe_state_within after the cut at {cut} s: {status} {message}")
    elif status == "skipped":
        if "controller build exited with 124" not in message or span_end is None or float(span_end[1]) <= cut:
            fail(f"{check['name']} skipped without its reason: {message}")
    elif status != "passed":
        fail(f"{check['name']} is {status}: {message}")
skipped = [name for name, (status, _) in cases.items() if status == "skipped"]
if not skipped:
    fail("nothing skipped after the cut")
print(f"cut at {cut} s by 'process controller build', the one failure; skipped: {', '.join(skipped)}")
for field in ("version", "commit", "host", "started_utc"):
    if not summary.get(field):
        fail(f"summary.json has no {field}")
if not re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", summary["started_utc"]):
    fail(f"started_utc {summary['started_utc']} is not UTC ISO 8601")
print(f"summary.json: {summary['program']} {summary['version']} (commit {summary['commit']}) on {summary['host']}, "
      f"started {summary['started_utc']}")

out = os.path.join(work, "cannot-start")
run = subprocess.run([harness, "run", fig7, "--out", out, "--bus", "socketcan:pta-none0"], capture_output=True,
                     text=True, timeout=60)
if run.returncode != 2:
    fail(f"a run that cannot start: exit {run.returncode}, 2 expected:\n{run.stderr}")
cases = junit_outcomes(out)
if list(cases) != ["run starts"] or cases["run starts"][0] != "error" or "pta-none0" not in cases["run starts"][1]:
    fail(f"a run that cannot start: testcases {cases}")
summary = json.load(open(os.path.join(out, "summary.json")))
if summary["verdict"] != "error" or "pta-none0" not in summary["error"]:
    fail(f"a run that cannot start: summary verdict {summary['verdict']}, error {summary['error']}")
print(f"cannot start: one error testcase, 'run starts': {cases['run starts'][1]}")
