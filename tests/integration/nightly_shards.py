#!/usr/bin/python3
"""pta-harness nightly on a small scenario folder (tests/nightly: one passing, one failing, one failing as it expects,
one that does not load): the verdict and exit code, the merged JUnit XML, the index page's links, and GoogleTest's
sharding (GTEST_TOTAL_SHARDS, GTEST_SHARD_INDEX, GTEST_SHARD_STATUS_FILE): the shards split the scenarios without
overlap or gap, and a bad shard index is refused.

usage: nightly_shards.py WORK_DIR"""
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
SCENARIOS = os.path.join(SOURCE, "tests", "nightly")
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def nightly(out, **shards):
    env = {k: v for k, v in os.environ.items() if not k.startswith("GTEST_")}
    env.update({k: str(v) for k, v in shards.items()})
    run = subprocess.run([f"{BUILD}/bin/pta-harness", "nightly", "--scenarios", SCENARIOS, "--out", out, "--jobs", "2"],
                         capture_output=True, text=True, timeout=300, env=env)
    return run


def suites(out):
    root = ElementTree.parse(os.path.join(out, "junit.xml")).getroot()
    result = {}
    for suite in root.findall("testsuite"):
        cases = suite.findall("testcase")
        failed = [c.get("name") for c in cases if c.find("failure") is not None]
        check(int(suite.get("tests")) == len(cases) and int(suite.get("failures")) == len(failed),
              f"{out}: suite {suite.get('name')} counts its {len(cases)} testcases and {len(failed)} failures")
        check(all(c.get("classname") == suite.get("name") for c in cases), f"{out}: classname = scenario")
        result[suite.get("name")] = failed
    total = sum(len(s.findall("testcase")) for s in root.findall("testsuite"))
    check(int(root.get("tests")) == total, f"{out}: testsuites counts {total} testcases")
    return result


whole = os.path.join(WORK, "nightly-whole")
run = nightly(whole)
print(run.stdout.strip())
check(run.returncode == 1, f"a failing scenario fails the nightly (exit {run.returncode})")
found = suites(whole)
check(set(found) == {"quick_pass", "quick_fail", "quick_expected_failure", "quick_broken"},
      f"one suite per scenario: {sorted(found)}")
check(found.get("quick_pass") == [] and found.get("quick_expected_failure") == [],
      "the passing scenario and the one failing as it expects have no failures")
check(found.get("quick_fail") == ["move 1: max_tracking_error"], f"quick_fail fails its check: {found.get('quick_fail')}")
check(found.get("quick_broken") == ["scenario loads"], "the scenario that does not load is a failure, not a crash")
check("2 of 4 scenarios pass" in run.stdout, "the terminal gives the count")
index = open(os.path.join(whole, "index.html")).read()
links = set(re.findall(r'href="([^"]+)/report.html"', index))
check(links == {"quick_pass", "quick_fail", "quick_expected_failure"}, f"the index links each run's report: {links}")
check(all(os.path.exists(os.path.join(whole, link, "report.html")) for link in links), "the linked reports exist")

seen = []
for index_ in range(3):
    out = os.path.join(WORK, f"nightly-shard-{index_}")
    status = os.path.join(WORK, f"nightly-shard-{index_}.status")
    if os.path.exists(status):
        os.remove(status)
    run = nightly(out, GTEST_TOTAL_SHARDS=3, GTEST_SHARD_INDEX=index_, GTEST_SHARD_STATUS_FILE=status)
    shard = suites(out)
    check(os.path.exists(status), f"shard {index_} touched GTEST_SHARD_STATUS_FILE")
    expected_code = 1 if {"quick_fail", "quick_broken"} & set(shard) else 0
    check(run.returncode == expected_code, f"shard {index_}: {sorted(shard)}, exit {run.returncode}")
    seen += list(shard)
check(sorted(seen) == sorted(found), f"the shards together run every scenario once: {sorted(seen)}")

run = nightly(os.path.join(WORK, "nightly-bad"), GTEST_TOTAL_SHARDS=3, GTEST_SHARD_INDEX=3)
check(run.returncode != 0 and "GTEST_SHARD_INDEX=3 must be below GTEST_TOTAL_SHARDS=3" in run.stderr,
      "a shard index outside the shards is refused, naming both variables")
run = nightly(os.path.join(WORK, "nightly-bad"), GTEST_TOTAL_SHARDS="two")
check(run.returncode != 0 and "GTEST_TOTAL_SHARDS=two: expected a non-negative integer" in run.stderr,
      "a malformed shard count is refused")
sys.exit(0 if ok else 1)
