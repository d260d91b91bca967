#!/usr/bin/python3
"""Runs a scenario with pta-harness and checks its reports: the exit code, the JUnit XML's structure (one testcase per
check, classname = scenario, failure counts that add up), the JSON summary, a sweep's verdict (the shortest T before
the first failure, and why the next fails) in the summary, the terminal and the HTML, and the HTML report rendered by
headless Chromium to a screenshot.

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

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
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
try:  # the schema dashboards can rely on (tests/junit/summary.schema.json)
    jsonschema.validate(summary, json.load(open(os.path.join(SOURCE, "tests", "junit", "summary.schema.json"))))
except jsonschema.ValidationError as error:
    fail(f"summary.json does not follow tests/junit/summary.schema.json: {error.message} at "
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
if "<svg" not in html:
    fail("report.html has no inline plot")
# The position panel fitted to the travel and the reference (it started at 0), each move's transition shaded in all
# four panels: one shaded polygon per panel for each MotionCommand the run sent.
rows = [line.split(",") for line in open(os.path.join(args.out, "signals.csv")).read().splitlines()]
z, y_d = rows[0].index("z_m"), rows[0].index("y_d_m")
positions = [float(r[z]) * 1e3 for r in rows[1:]] + [float(r[y_d]) * 1e3 for r in rows[1:] if float(r[y_d]) != 0]
panels = re.findall(r'<g class="panel" data-x-from="[^"]*" data-x-to="[^"]*" data-y-from="([^"]*)" '
                    r'data-y-to="([^"]*)" data-y-label="([^"]*)">(.*?)</g>', html)
position_axis = [(float(low), float(high)) for low, high, label, _ in panels if label == "position [mm]"]
span = max(positions) - min(positions)
if len(position_axis) != 1 or not (min(positions) - 0.1 * span - 0.6 <= position_axis[0][0] <= min(positions)
                                   <= max(positions) <= position_axis[0][1] <= max(positions) + 0.1 * span + 0.6):
    fail(f"the position axis is not fitted to the data ({min(positions):.3f} to {max(positions):.3f} mm): "
         f"{position_axis or 'no position panel'}")
moves = sum(1 for line in open(os.path.join(args.out, "frames.log")) if " 200#" in line)
shaded = [body.count('<rect class="move"') for _, _, _, body in panels]
if moves == 0 or len(panels) != 4 or shaded != [moves] * 4:
    fail(f"{shaded} shaded move windows in the plots' panels for {moves} moves in 4 panels")
# Every saturated span of signals.csv shaded red in the position panel, and nothing else: the plot keeps what the
# full rate shows (spans closer than a fraction of a pixel are shaded as one).
saturated = [r[rows[0].index("saturated")] == "1" for r in rows[1:]]
times = [float(r[0]) for r in rows[1:]]
starts = [times[k] for k, s in enumerate(saturated) if s and (k == 0 or not saturated[k - 1])]
runs = len(starts)
x_from, x_to = [(float(a), float(b)) for a, b, label in re.findall(
    r'<g class="panel" data-x-from="([^"]*)" data-x-to="([^"]*)" data-y-from="[^"]*" data-y-to="[^"]*" '
    r'data-y-label="([^"]*)">', html) if label == "position [mm]"][0]
body = [body for _, _, label, body in panels if label == "position [mm]"][0]
alerts = [(float(x), float(x) + float(w)) for x, w in re.findall(r'<rect class="alert" x="([^"]*)" y="[^"]*" '
                                                                    r'width="([^"]*)"', body)]
left, width = 72.0, 1000.0 - 72.0 - 16.0  # harness/svg_plot.cpp's margins of a 1000 px figure


def pixel(t):
    return left + (t - x_from) / (x_to - x_from) * width


unshaded = [t for t in starts if not any(a - 0.1 <= pixel(t) <= b + 0.1 for a, b in alerts)]
idle = [(a, b) for a, b in alerts if not any(a - 0.1 <= pixel(t) <= b + 0.1 for t in starts)]
# A saturated period lasts until the next row; the shading's width is theirs (a rect is at least 0.5 px wide).
saturated_px = sum(pixel(times[min(k + 1, len(times) - 1)]) - pixel(times[k]) for k, s in enumerate(saturated) if s)
shaded_px = sum(b - a for a, b in alerts)
if unshaded or idle or len(alerts) > runs or not saturated_px - 0.1 <= shaded_px <= saturated_px + 0.6 * runs:
    fail(f"{len(alerts)} saturated spans shaded in the position panel for {runs} in signals.csv, {shaded_px:.1f} px "
         f"wide for {saturated_px:.1f} px saturated: not shaded at t = {unshaded[:5]} s; shaded without a saturated "
         f"start at {idle[:5]} px")
if os.path.getsize(report) > 400_000:
    fail(f"report.html is {os.path.getsize(report)} bytes, more than 400 kB")
print(f"plots: position axis {position_axis[0][0]:.2f} to {position_axis[0][1]:.2f} mm, {moves} move windows and "
      f"{runs} saturated spans shaded; report {os.path.getsize(report)} bytes")
screenshot = os.path.join(args.out, "report.png")
chromium = subprocess.run(["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                           "--window-size=1200,2400", f"--screenshot={screenshot}", "file://" + report],
                          capture_output=True, text=True, timeout=120)
if chromium.returncode != 0 or not os.path.exists(screenshot) or os.path.getsize(screenshot) < 20000:
    fail(f"chromium could not render the report: {chromium.returncode}\n{chromium.stderr[-2000:]}")
print(f"report rendered: {screenshot} ({os.path.getsize(screenshot)} bytes)")
print("PASSED")
