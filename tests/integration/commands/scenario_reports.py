#!/usr/bin/python3
"""Runs a scenario with pta-harness and checks its reports: the exit code, the JUnit XML's structure (one testcase per
check, classname = scenario, failure counts that add up), the JSON summary, a sweep's verdict (the shortest T before
the first failure, and why the next fails) in the summary, the terminal and the HTML, the plots' data (limits drawn,
failures marked), and the HTML report in headless Chromium: drawn without a script error, zoomed by a drag.

usage: scenario_reports.py SCENARIO OUT [--expect-fail CHECK] [--controller-build PATH]
"""
import argparse
import hashlib
import json

import jsonschema
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import yaml

from browser import Browser, check_figures

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
parser = argparse.ArgumentParser()
parser.add_argument("scenario")
parser.add_argument("out")
parser.add_argument("--expect-fail", help="the check that must fail (the run must exit 1)")
parser.add_argument("--controller-build")
args = parser.parse_args()


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


command = [f"{BUILD}/bin/pta-harness", "run", args.scenario, "--out", args.out]
if args.controller_build:
    command += ["--controller-build", args.controller_build]
run = subprocess.run(command, capture_output=True, text=True, timeout=600)
print(run.stdout.strip())
expected_code = 1 if args.expect_fail else 0
if run.returncode != expected_code:
    fail(f"exit code {run.returncode}, expected {expected_code}\n{run.stderr}")

summary = json.load(open(os.path.join(args.out, "summary.json")))
try:  # the schema dashboards can rely on (pta-harness schema)
    schema = json.loads(subprocess.run([f"{BUILD}/bin/pta-harness", "schema"], capture_output=True, text=True, check=True).stdout)
    jsonschema.validate(summary, schema)
except jsonschema.ValidationError as error:
    fail(f"summary.json does not follow `pta-harness schema`: {error.message} at "
         f"{'/'.join(map(str, error.absolute_path))}")
suite_root = ElementTree.parse(os.path.join(args.out, "junit.xml")).getroot()
if suite_root.tag != "testsuites" or len(suite_root) != 1 or suite_root[0].tag != "testsuite":
    fail("junit.xml: expected <testsuites><testsuite>")
suite = suite_root[0]
cases = suite.findall("testcase")
if int(suite.get("tests")) != len(cases):
    fail("junit.xml: tests attribute does not count the testcases")
failed = [c for c in cases if c.find("failure") is not None]
if int(suite.get("failures")) != len(failed):
    fail("junit.xml: failures attribute does not count the failures")
if any(c.get("classname") != summary["scenario"] for c in cases):
    fail("junit.xml: classname must be the scenario")
names = {c.get("name") for c in cases}
# For dashboards: the suite's properties (the build and the run), and each check's limit as numbers in its unit.
properties = {p.get("name"): p.get("value") for p in suite.findall("properties/property")}
if set(properties) != {"version", "commit", "scenario_file", "scenario_sha256", "target", "clock", "seed"} or \
        properties != summary["properties"] or os.path.abspath(properties["scenario_file"]) != os.path.abspath(args.scenario):
    fail(f"junit.xml's properties {properties} are not the build's and the run's (summary.json: {summary['properties']})")
with open(args.scenario, "rb") as scenario_bytes:
    scenario_sha256 = hashlib.sha256(scenario_bytes.read()).hexdigest()
if properties["scenario_sha256"] != scenario_sha256:
    fail(f"scenario_sha256 {properties['scenario_sha256']} is not hashlib's {scenario_sha256} of {args.scenario}")
# Limits that judge (docs/scenario-file.md, "Limits that judge"): with the project's controller against the emulator,
# every limit the scenario writes lies within 3x of what the run measures, so that a build 5x worse fails. A value
# of 0 counts as the measurement's resolution (the wire's 1 um, the 1 ms period).
RESOLUTION = {"m": 1e-6, "s": 1e-3, "Pa": 1.0, "1": 1.0}
written = {c["check"] for c in yaml.safe_load(open(args.scenario)).get("checks", [])}
if not args.controller_build:
    for check in summary["checks"]:
        if check["probe"] or check["kind"] not in written or check["skipped"]:
            continue
        measured, limit = abs(check["value"]), check["limit"]
        at_least_measured = max(measured, RESOLUTION[check["unit"]]) * (1 + 1e-9)  # 3 um measured is 2.99999e-6 m
        loose = [f"{key} {limit[key]}" for key in ("below", "at_most") if key in limit and limit[key] > 3 * at_least_measured]
        loose += [f"at_least {limit['at_least']}" for _ in [0] if "at_least" in limit and limit["at_least"] * (1 + 1e-9) < measured / 3]
        if loose:
            fail(f"{check['name']}: measured {check['value']} {check['unit']}, limit {', '.join(loose)}: more than 3x "
                 f"away, so a build several times worse would pass")
LIMITS = ({"below"}, {"at_most"}, {"at_least", "at_most"}, {"expected"}, {"at_least"})
for check in summary["checks"]:
    if check["unit"] not in ("m", "Pa", "s", "1") or set(check["limit"]) not in LIMITS or \
            not all(isinstance(v, (int, float, bool)) for v in check["limit"].values()):
        fail(f"summary.json: check {check['name']} has no unit or limit as numbers: {check}")
for check in summary["checks"]:
    if check["probe"] == (check["name"] in names):
        fail(f"junit.xml: check {check['name']} {'is a sweep probe' if check['probe'] else 'has no testcase'}")
for check in summary["checks"]:
    if not check["probe"] and check["name"] not in names:
        fail(f"junit.xml lacks the testcase of check {check['name']}")
if args.expect_fail:
    failing = [c["name"] for c in summary["checks"] if not c["passed"]]
    failing += ["process " + p["name"] for p in summary["processes"] if p["failed"]]
    if args.expect_fail not in failing:
        fail(f"expected {args.expect_fail} to fail; failing: {failing}")
    if args.expect_fail.removeprefix("process ") not in run.stderr:
        fail("the terminal does not name the failing check or process")
    passing_checks_failed = [c["name"] for c in summary["checks"] if not c["passed"] and c["name"] != args.expect_fail]
    if args.expect_fail.startswith("process ") and passing_checks_failed:
        fail(f"besides the process, checks failed: {passing_checks_failed}")
    print(f"rejected as expected: {args.expect_fail}")
elif summary["verdict"] != "pass" or failed:
    fail(f"verdict {summary['verdict']}, failing testcases {[c.get('name') for c in failed]}")

report = os.path.abspath(os.path.join(args.out, "report.html"))
html = open(report).read()
if summary["sweep"]:
    steps = summary["sweep"]
    first_failure = next((k for k, step in enumerate(steps) if not step["passed"]), len(steps))
    if any(bool(step["why"]) == step["passed"] for step in steps):
        fail("sweep: a step's reason does not match its result")
    verdict = next(c for c in summary["checks"] if c["name"].startswith("shortest T"))
    if first_failure == 0 or abs(verdict["value"] - steps[first_failure - 1]["duration_s"]) > 1e-9:
        fail(f"sweep verdict {verdict['value']} is not the T before the first failure")
    if first_failure < len(steps):
        reason = f"T = {steps[first_failure]['duration_s']:.3f} s fails"
        if reason not in verdict["message"] or steps[first_failure]["why"] not in verdict["message"]:
            fail(f"sweep verdict does not say why the next T fails: {verdict['message']}")
    if verdict["message"] not in run.stderr or "<h2>Sweep</h2>" not in html:
        fail("the sweep verdict is missing from the terminal or the HTML report")
    print(f"sweep: {verdict['message']}")
    # Its progress lines count the T run so far (they read "checks so far: 0 of 0 pass": probes were left out).
    progress = [line for line in run.stderr.splitlines() if " s emulated, " in line]
    if not progress or not all(re.search(r"; sweep: \d+ of \d+ T run", line) for line in progress):
        fail(f"the sweep's progress lines do not count its steps: {progress}")
    for line in progress:  # and agree with the verdict: a line past the first failing T names it
        run_so_far = int(re.search(r"; sweep: (\d+) of", line)[1])
        if run_so_far > first_failure and f"T = {steps[first_failure]['duration_s']:.3f} s fails" not in line:
            fail(f"a progress line past the first failing T does not name it: {line}")
    print("last progress line:", progress[-1].split("] ")[-1])
figures = [json.loads(text) for text in
           re.findall(r'<div class="figure"><script type="application/json">(.*?)</script></div>', html)]
if len(figures) != 1:
    fail(f"report.html holds {len(figures)} figures, not the one of the signals")
panels = {p["y_label"]: p for p in figures[0]["panels"]}
# The position panel fitted to the travel and the reference (it started at 0), each move's transition shaded in all
# five panels: one span per panel for each MotionCommand the run sent.
rows = [line.split(",") for line in open(os.path.join(args.out, "signals.csv")).read().splitlines()]
z, y_d = rows[0].index("z_m"), rows[0].index("y_d_m")
positions = [float(r[z]) * 1e3 for r in rows[1:]] + [float(r[y_d]) * 1e3 for r in rows[1:] if float(r[y_d]) != 0]
span = max(positions) - min(positions)
low, high = panels["position [mm]"]["y_range"]
if not (min(positions) - 0.1 * span - 0.6 <= low <= min(positions) <= max(positions) <= high
        <= max(positions) + 0.1 * span + 0.6):
    fail(f"the position axis [{low}, {high}] mm is not fitted to the data ({min(positions):.3f} to "
         f"{max(positions):.3f} mm)")
moves = sum(1 for line in open(os.path.join(args.out, "frames.log")) if " 200#" in line)
shaded = [len(p["moves"]) for p in figures[0]["panels"]]
if moves == 0 or shaded != [moves] * 5:
    fail(f"{shaded} shaded move windows in the plots' panels for {moves} moves in 5 panels")
# Every saturated span of signals.csv shaded red in the position panel, and nothing else: the plot keeps what the
# full rate shows (spans closer than a 4096th of the run are shaded as one).
saturated = [r[rows[0].index("saturated")] == "1" for r in rows[1:]]
times = [float(r[0]) for r in rows[1:]]
starts = [times[k] for k, s in enumerate(saturated) if s and (k == 0 or not saturated[k - 1])]
alerts = panels["position [mm]"]["alerts"]
slice_s = times[-1] / 4096
unshaded = [t for t in starts if not any(a - 1e-4 <= t <= b + 1e-4 for a, b, _ in alerts)]
idle = [(a, b) for a, b, _ in alerts if not any(a - 1e-4 <= t <= b + 1e-4 for t in starts)]
# A saturated period lasts until the next row; the shading's width is theirs.
saturated_s = sum(times[min(k + 1, len(times) - 1)] - times[k] for k, s in enumerate(saturated) if s)
shaded_s = sum(b - a for a, b, _ in alerts)
if unshaded or idle or len(alerts) > len(starts) or \
        not saturated_s - 1e-3 <= shaded_s <= saturated_s + slice_s * len(starts) + 1e-3:
    fail(f"{len(alerts)} saturated spans shaded in the position panel for {len(starts)} in signals.csv, {shaded_s:.4f} s "
         f"for {saturated_s:.4f} s saturated: not shaded at t = {unshaded[:5]} s; shaded without a saturated start at "
         f"{idle[:5]}")
# The tracking error against each check's limit, in the checks' unit (mm), each failure marked when it failed.
error = panels["tracking error y_d - z [mm]"]
for check in summary["checks"]:
    if check["kind"] == "max_tracking_error" and not check["skipped"]:
        bound = check["limit"]["below"] * 1e3
        if not any(abs(value - bound) <= 1e-5 * bound for _, _, value, _ in error["limits"]):
            fail(f"{check['name']}: its limit {bound} mm is not drawn on the tracking error: {error['limits']}")
failures = [c for c in summary["checks"] if not c["passed"] and not c["skipped"] and not c["probe"]]
marked = [label for p in figures[0]["panels"] for _, _, label in p["markers"]]
if sorted(marked) != sorted(f"{c['name']} fails" for c in failures):
    fail(f"the failures marked {marked} are not the checks that failed {[c['name'] for c in failures]}")
for c in failures:
    if c["at_s"] is not None and not re.search(r"at t = [0-9.]+ s, (before the first move|[0-9.]+ s into move \d+)",
                                                c["message"]):
        fail(f"{c['name']} failed at {c['at_s']} s but its message does not say when and in which move: {c['message']}")
if os.path.getsize(report) > 400_000:
    fail(f"report.html is {os.path.getsize(report)} bytes, more than 400 kB")
print(f"plots: position axis {low:.2f} to {high:.2f} mm, {moves} move windows and {len(starts)} saturated spans "
      f"shaded, {len(failures)} failures marked; report {os.path.getsize(report)} bytes")
with Browser() as browser:
    problems, charts = check_figures(browser, report)
if problems:
    fail("in Chromium: " + "; ".join(problems))
print(f"report in Chromium: {charts} charts drawn without a script error, a drag zooms all, a double-click resets")
print("PASSED")
