#!/usr/bin/python3
"""pta-harness nightly on a small scenario folder (tests/nightly: one passing, one failing, one failing as it expects,
one that does not load, one that loads but cannot start): the verdict and exit code, the merged JUnit XML (valid
against tests/junit/junit.xsd by xmllint; failures and errors apart, as a CI server shows them; counts that add up;
testcase times; timestamp and hostname), the index page's links, and GoogleTest's
sharding (GTEST_TOTAL_SHARDS, GTEST_SHARD_INDEX, GTEST_SHARD_STATUS_FILE): the shards split the scenarios without
overlap or gap, and a bad shard index is refused; the shards run with --compress, and each run they ran recorded
frames.log.gz and signals.csv.gz (the whole nightly, without it, plain files). Then the order of starting: a real-time scenario runs beside the
lockstep ones (it waits on the clock, not on a core), and the lockstep ones start longest first.

usage: nightly_shards.py WORK_DIR"""
import json
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

from rig_processes import junit_problem

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
SCENARIOS = os.path.join(SOURCE, "tests", "nightly")
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def nightly(out, *options, **shards):
    env = {k: v for k, v in os.environ.items() if not k.startswith("GTEST_")}
    env.update({k: str(v) for k, v in shards.items()})
    run = subprocess.run([f"{BUILD}/bin/pta-harness", "nightly", "--scenarios", SCENARIOS, "--out", out, "--jobs", "2",
                          *options], capture_output=True, text=True, timeout=300, env=env)
    return run


def suites(out, outcome="failure"):
    """Each suite's testcases with that outcome (failure, error or skipped), after checking the whole file."""
    junit = os.path.join(out, "junit.xml")
    problem = junit_problem(junit)
    check(not problem, f"{out}: junit.xml is valid JUnit (xmllint): {problem}")
    root = ElementTree.parse(junit).getroot()
    result = {}
    for suite in root.findall("testsuite"):
        cases = suite.findall("testcase")
        for kind, attribute in (("failure", "failures"), ("error", "errors"), ("skipped", "skipped")):
            named = [c.get("name") for c in cases if c.find(kind) is not None]
            check(int(suite.get(attribute)) == len(named),
                  f"{out}: suite {suite.get('name')} counts its {len(named)} {attribute}")
            if kind == outcome:
                result[suite.get("name")] = named
        check(int(suite.get("tests")) == len(cases), f"{out}: suite {suite.get('name')} counts its {len(cases)} testcases")
        check(all(c.get("classname") == suite.get("name") for c in cases), f"{out}: classname = scenario")
        check(suite.get("timestamp", "").startswith("20") and bool(suite.get("hostname")), f"{out}: timestamp and hostname")
    total = sum(len(s.findall("testcase")) for s in root.findall("testsuite"))
    check(int(root.get("tests")) == total, f"{out}: testsuites counts {total} testcases")
    for attribute, kind in (("failures", "failure"), ("errors", "error")):
        count = sum(1 for c in root.iter("testcase") if c.find(kind) is not None)
        check(int(root.get(attribute)) == count, f"{out}: testsuites counts {count} {attribute}")
    return result


whole = os.path.join(WORK, "nightly-whole")
run = nightly(whole)
print(run.stdout.strip())
check(run.returncode == 1, f"a failing scenario fails the nightly (exit {run.returncode})")
found = suites(whole)
errors = suites(whole, "error")
check(set(found) == {"quick_pass", "quick_fail", "quick_expected_failure", "quick_broken", "quick_cannot_start"},
      f"one suite per scenario: {sorted(found)}")
check(found.get("quick_pass") == [] and found.get("quick_expected_failure") == [],
      "the passing scenario and the one failing as it expects have no failures")
check(found.get("quick_fail") == ["move 1: max_tracking_error"], f"quick_fail fails its check: {found.get('quick_fail')}")
check(errors.get("quick_broken") == ["scenario loads"] and found.get("quick_broken") == [],
      f"the scenario that does not load is an error, not a failure or a crash: {errors.get('quick_broken')}")
check(errors.get("quick_cannot_start") == ["run starts"] and found.get("quick_cannot_start") == [],
      f"the scenario that cannot start is an error naming why: {errors.get('quick_cannot_start')}")
check(errors.get("quick_fail") == [] and errors.get("quick_pass") == [], "a failing run has no error")
root = ElementTree.parse(os.path.join(whole, "junit.xml")).getroot()
timed = [c for s in root.findall("testsuite") if s.get("name") == "quick_pass" for c in s.findall("testcase")]
check(all(float(c.get("time")) > 0 for c in timed), "the passing run's testcases have their wall times")
merged = {p.get("name"): p.get("value") for s in root.findall("testsuite") if s.get("name") == "quick_pass"
          for p in s.findall("properties/property")}
check(merged.get("scenario_file", "").endswith("quick_pass.yaml") and merged.get("seed") == "1" and "commit" in merged
      and len(merged.get("scenario_sha256", "")) == 64,
      f"the merged JUnit keeps each run's properties: {merged}")
check("2 of 5 scenarios pass" in run.stdout, "the terminal gives the count")
index = open(os.path.join(whole, "index.html")).read()
links = set(re.findall(r'href="([^"]+)/report.html"', index))
check(links == {"quick_pass", "quick_fail", "quick_expected_failure"}, f"the index links each run's report: {links}")
check(all(os.path.exists(os.path.join(whole, link, "report.html")) for link in links), "the linked reports exist")
check(all(os.path.exists(os.path.join(whole, link, "frames.log")) for link in links), "without --compress, frames.log")

seen = []
for index_ in range(3):
    out = os.path.join(WORK, f"nightly-shard-{index_}")
    status = os.path.join(WORK, f"nightly-shard-{index_}.status")
    if os.path.exists(status):
        os.remove(status)
    run = nightly(out, "--compress", GTEST_TOTAL_SHARDS=3, GTEST_SHARD_INDEX=index_, GTEST_SHARD_STATUS_FILE=status)
    shard = suites(out)
    recorded = {name: sorted(f for f in os.listdir(os.path.join(out, name)) if f.startswith(("frames", "signals")))
                for name in shard if os.path.exists(os.path.join(out, name, "report.html"))}
    check(all(files == ["frames.log.gz", "signals.csv.gz"] for files in recorded.values()),
          f"shard {index_}'s runs recorded compressed: {recorded}")
    check(os.path.exists(status), f"shard {index_} touched GTEST_SHARD_STATUS_FILE")
    expected_code = 1 if {"quick_fail", "quick_broken", "quick_cannot_start"} & set(shard) else 0
    check(run.returncode == expected_code, f"shard {index_}: {sorted(shard)}, exit {run.returncode}")
    seen += list(shard)
check(sorted(seen) == sorted(found), f"the shards together run every scenario once: {sorted(seen)}")

run = nightly(os.path.join(WORK, "nightly-bad"), GTEST_TOTAL_SHARDS=3, GTEST_SHARD_INDEX=3)
check(run.returncode != 0 and "GTEST_SHARD_INDEX=3 must be below GTEST_TOTAL_SHARDS=3" in run.stderr,
      "a shard index outside the shards is refused, naming both variables")
run = nightly(os.path.join(WORK, "nightly-bad"), GTEST_TOTAL_SHARDS="two")
check(run.returncode != 0 and "GTEST_TOTAL_SHARDS=two: expected a non-negative integer" in run.stderr,
      "a malformed shard count is refused")

# The order of starting, with one job: written in file order a short lockstep run, a long one, a real-time one.
ordered = os.path.join(WORK, "nightly-order-scenarios")
os.makedirs(ordered, exist_ok=True)
for name, clock, target, duration in (("a_short", "lockstep", "inproc", 0.5), ("b_long", "lockstep", "emulator", 3.0),
                                      ("c_real_time", "real_time", "emulator", 1.5)):
    with open(os.path.join(ordered, name + ".yaml"), "w") as f:
        f.write(f"name: {name}\nplant: {SOURCE}/scenarios/plants/pta200.yaml\n"
                f"controller: {SOURCE}/scenarios/controllers/paper.yaml\ntarget: {target}\nclock: {clock}\n"
                f"duration: {duration}\nchecks:\n  - {{check: travel_within, range: [0.01, 0.03]}}\n")
out = os.path.join(WORK, "nightly-order")
run = subprocess.run([f"{BUILD}/bin/pta-harness", "nightly", "--scenarios", ordered, "--out", out, "--jobs", "1"],
                     capture_output=True, text=True, timeout=300)
check(run.returncode == 0, f"the three scenarios pass (exit {run.returncode}) {run.stderr[-300:]}")
started = {}
for name in ("a_short", "b_long", "c_real_time"):
    with open(os.path.join(out, name, "summary.json")) as f:
        summary = json.load(f)
    started[name] = (summary["started_at"], summary["started_at"] + summary["wall_s"])
# One job: a_short waits for b_long's slot, and the real-time run does not wait for either.
check(started["b_long"][1] <= started["a_short"][0], f"the longer lockstep scenario runs first (start, end: {started})")
check(started["c_real_time"][0] < started["a_short"][0],
      "the real-time scenario started beside the lockstep ones with --jobs 1, not after them")
sys.exit(0 if ok else 1)
