#!/usr/bin/python3
"""pta-harness compare A B (issue 36): two runs, two builds on one scenario, two nightlies.

- Two lockstep runs of paper_fig7: nothing worse, exit 0, frames and signals identical.
- pta-controller against pta-controller-wrong-sign: exit 1, the checks the wrong sign fails are the worse testcases
  (and junit.xml's failures), the first differing frame is the one this test finds in the two frames.log itself, and
  Chromium renders the overlaid signals. The other way round those are better, and only checks that passed in both
  can be worse (a larger pressure, nearer its limit).
- Another noise seed: the tolerance decides. Each check's move toward its limit is recomputed here from the two
  summary.json; compare exits 1 with the tolerance just below the largest, 0 just above it.
- Two nightlies, one without a scenario: the missing scenario is worse; the other way round it is new, not worse.
- Bad input exits 2 naming what and where (a summary without testcases too: nothing would be judged); pta.compare gives summary.json as a dict."""
import json
import os
import re
import shutil
import subprocess
import sys

from browser import Browser, check_figures
from rig_processes import BUILD, SOURCE, fail, junit_outcomes

work = os.path.join(sys.argv[1], "compare")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
harness = os.path.join(BUILD, "bin/pta-harness")


def scenario_copy(name, folder, seed=None):
    """scenarios/NAME.yaml in `folder`, its plant and controller named by absolute path, with another seed if given."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(SOURCE, "scenarios", name + ".yaml")) as original:
        text = (original.read().replace("plant: plants/", f"plant: {SOURCE}/scenarios/plants/")
                .replace("controller: controllers/", f"controller: {SOURCE}/scenarios/controllers/"))
    if seed is not None:
        text, count = re.subn(r"(?m)^(\s+seed:) \d+", rf"\1 {seed}", text)
        if count != 1:
            fail(f"{name}: no emulator seed to change")
    path = os.path.join(folder, name + ".yaml")
    with open(path, "w") as copy:
        copy.write(text)
    return path


def harness_run(*args, expect):
    done = subprocess.run([harness, *args], capture_output=True, text=True, timeout=600)
    if done.returncode != expect:
        fail(f"pta-harness {' '.join(args)}: exit {done.returncode}, {expect} expected\n{done.stdout}\n{done.stderr}")
    return done


def compare(a, b, out, *extra, expect):
    done = harness_run("compare", a, b, "--out", out, *extra, expect=expect)
    return done, json.load(open(os.path.join(out, "summary.json")))


def worse_names(summary):
    return sorted(c["name"] for s in summary["scenarios"] for c in s["testcases"] if c["worse"])


def frames_from_start(path):
    """(us from the first frame, ID#DATA) of each frame of a candump log."""
    frames, first = [], None
    for line in open(path):
        stamp, _, frame = line.split()
        seconds, micro = stamp.strip("()").split(".")
        us = int(seconds) * 1000000 + int(micro)
        first = us if first is None else first
        frames.append((us - first, frame))
    return frames


fig7 = os.path.join(SOURCE, "scenarios/paper_fig7.yaml")
run_a, run_a2 = os.path.join(work, "run-a"), os.path.join(work, "run-a2")
for out in (run_a, run_a2):
    harness_run("run", fig7, "--inproc", "--out", out, expect=0)

# Two runs of one lockstep scenario: identical.
_, same = compare(run_a, run_a2, os.path.join(work, "same"), expect=0)
scenario = same["scenarios"][0]
frames = json.load(open(os.path.join(run_a, "summary.json")))["frames"]
if same["verdict"] != "not worse" or not scenario["signals_identical"] or not scenario["frames"]["identical"]:
    fail(f"two runs of paper_fig7 differ: {scenario['frames']}, signals identical {scenario['signals_identical']}")
if scenario["frames"]["note"] != f"identical: {frames} frames":
    fail(f"frames note {scenario['frames']['note']!r}, {frames} frames recorded")
if any(c["verdict"] != "unchanged" for c in scenario["testcases"]):
    fail(f"changed testcases between identical runs: {scenario['testcases']}")

# Two controller builds on one scenario.
builds = os.path.join(work, "builds")
good, wrong = os.path.join(BUILD, "bin/pta-controller"), os.path.join(BUILD, "bin/pta-controller-wrong-sign")
done, by_build = compare(good, wrong, builds, "--scenario", fig7, expect=1)
failed_in_b = sorted(c["name"] for c in json.load(open(os.path.join(builds, "b/summary.json")))["checks"]
                     if not c["passed"])
if not failed_in_b or worse_names(by_build) != failed_in_b:
    fail(f"worse testcases {worse_names(by_build)}, but the wrong sign failed {failed_in_b}")
cases = junit_outcomes(builds)
if sorted(name for name, (status, _) in cases.items() if status == "failure") != failed_in_b:
    fail(f"junit.xml's failures are not the worse testcases: {cases}")
frames_a = frames_from_start(os.path.join(builds, "a/frames.log"))
frames_b = frames_from_start(os.path.join(builds, "b/frames.log"))
first = next(k for k, (fa, fb) in enumerate(zip(frames_a, frames_b)) if fa != fb)
reported = by_build["scenarios"][0]["frames"]
if reported.get("frame") != first + 1 or not reported["a"].endswith(frames_a[first][1]) \
        or not reported["b"].endswith(frames_b[first][1]) or reported["at_a_s"] != frames_a[first][0] / 1e6:
    fail(f"first differing frame reported {reported}, found frame {first + 1}: {frames_a[first]} / {frames_b[first]}")
if "WORSE" not in done.stdout or "move 1: max_tracking_error" not in done.stdout:
    fail(f"the terminal does not show what got worse:\n{done.stdout}")
page = os.path.join(builds, "report.html")
with Browser() as browser:
    problems, charts = check_figures(browser, page)
    text = browser.evaluate("document.body.innerText")
if problems or charts != 4 or "B WORSE" not in text or "z (B)" not in text:
    fail(f"Chromium's page: {charts} charts; {problems}; verdict or legend missing: {'B WORSE' in text}, "
         f"{'z (B)' in text}")
# The other way round, what the wrong sign failed is better; the right sign nears some limits it was far from (a
# larger pressure), which a tolerance the size of those moves lets pass.
_, back = compare(os.path.join(builds, "b"), os.path.join(builds, "a"), os.path.join(work, "back"), expect=1)
back_cases = {c["name"]: c for c in back["scenarios"][0]["testcases"]}
if any(not back_cases[name]["verdict"].startswith("better: failed in A") for name in failed_in_b) or any(
        c["status_a"] != "passed" or c["status_b"] != "passed" for c in back_cases.values() if c["worse"]):
    fail(f"the right sign after the wrong one: {worse_names(back)} worse")
largest = max(c["toward_limit"] for c in back_cases.values() if c["worse"])
compare(os.path.join(builds, "b"), os.path.join(builds, "a"), os.path.join(work, "back-tolerant"), "--tolerance",
        repr(largest * 1.01), expect=0)

# Another noise seed: each check's move toward its limit, recomputed from the two runs' summaries.
seed_run = os.path.join(work, "run-seed")
harness_run("run", scenario_copy("paper_fig7", os.path.join(work, "seed"), seed=8), "--inproc", "--out", seed_run,
            expect=0)


def room(limit, value):
    if "below" in limit:
        return limit["below"] - value, abs(limit["below"])
    if "at_least" in limit and "at_most" in limit:
        return min(value - limit["at_least"], limit["at_most"] - value), limit["at_most"] - limit["at_least"]
    if "at_most" in limit:
        return limit["at_most"] - value, abs(limit["at_most"])
    if "at_least" in limit:
        return value - limit["at_least"], abs(limit["at_least"])
    return None


checks_b = {c["name"]: c for c in json.load(open(os.path.join(seed_run, "summary.json")))["checks"]}
toward = {}
for check in json.load(open(os.path.join(run_a, "summary.json")))["checks"]:
    ra, rb = room(check["limit"], check["value"]), room(check["limit"], checks_b[check["name"]]["value"])
    if ra and rb and ra[1] > 0:
        toward[check["name"]] = (ra[0] - rb[0]) / ra[1]
nearest = max(toward.values())
if nearest <= 0:
    fail(f"the other seed moved no check toward its limit: {toward}")
_, strict = compare(run_a, seed_run, os.path.join(work, "strict"), "--tolerance", repr(nearest * 0.99), expect=1)
for case in strict["scenarios"][0]["testcases"]:
    if case["name"] in toward and abs(case["toward_limit"] - toward[case["name"]]) > 1e-12:
        fail(f"{case['name']}: toward its limit {case['toward_limit']}, {toward[case['name']]} recomputed")
if worse_names(strict) != sorted(n for n, t in toward.items() if t > nearest * 0.99):
    fail(f"worse with tolerance {nearest * 0.99}: {worse_names(strict)}; toward: {toward}")
compare(run_a, seed_run, os.path.join(work, "tolerant"), "--tolerance", repr(nearest * 1.01), expect=0)

# Two nightlies, the second without fault_leak.
both, one = os.path.join(work, "scenarios-both"), os.path.join(work, "scenarios-one")
for name in ("paper_fig7", "fault_leak"):
    scenario_copy(name, both)
scenario_copy("paper_fig7", one)
nights = {}
for folder in (both, one):
    nights[folder] = os.path.join(work, "night-" + os.path.basename(folder))
    harness_run("nightly", "--scenarios", folder, "--out", nights[folder], expect=0)
done, missing = compare(nights[both], nights[one], os.path.join(work, "nights"), expect=1)
by_name = {s["name"]: s for s in missing["scenarios"]}
if sorted(by_name) != ["fault_leak", "paper_fig7"] or by_name["paper_fig7"]["worse"] \
        or not by_name["fault_leak"]["worse"] or by_name["fault_leak"]["folder_b"] != "":
    fail(f"nightlies: {[(s['name'], s['worse'], s['folder_b']) for s in missing['scenarios']]}")
if any(c["status_b"] != "absent" for c in by_name["fault_leak"]["testcases"]):
    fail("fault_leak's testcases are not absent in B")
_, new = compare(nights[one], nights[both], os.path.join(work, "nights-back"), expect=0)
if {c["verdict"] for s in new["scenarios"] if s["name"] == "fault_leak" for c in s["testcases"]} != {"new in B"}:
    fail(f"a scenario new in B: {new['scenarios']}")

# Bad input: exit 2, naming what and where.
empty = os.path.join(work, "empty")
os.makedirs(empty)
broken = os.path.join(work, "broken")
shutil.copytree(run_a, broken)
with open(os.path.join(broken, "summary.json"), "w") as summary:
    summary.write('{"testcases": [')
bare = os.path.join(work, "bare")
shutil.copytree(run_a, bare)
with open(os.path.join(bare, "summary.json"), "w") as summary:
    summary.write('{"scenario": "paper_fig7", "checks": []}')
torn = os.path.join(work, "torn")
shutil.copytree(run_a, torn)
with open(os.path.join(torn, "frames.log"), "a") as log:
    log.write("(1.5) vcan0 100#00\n")
for args, says in [((run_a, nights[one]), "compare two of one kind"),
                   ((run_a, empty), empty + ": neither a run folder"),
                   ((run_a, broken), os.path.join(broken, "summary.json") + ": not a summary.json"),
                   ((run_a, bare), os.path.join(bare, "summary.json") + ": no 'testcases'"),
                   ((run_a, torn), os.path.join(torn, "frames.log") + ":"),
                   ((good, wrong), "--scenario"),
                   ((run_a, run_a2, "--tolerance", "-1"), "--tolerance"),
                   ((run_a, run_a2, "--out", run_a2), "which this command reads")]:
    out = [] if "--out" in args else ["--out", os.path.join(work, "bad")]
    done = subprocess.run([harness, "compare", *args, *out], capture_output=True, text=True, timeout=60)
    if done.returncode != 2 or says not in done.stderr + done.stdout:
        fail(f"compare {args}: exit {done.returncode}, 2 and {says!r} expected\n{done.stdout}\n{done.stderr}")
if not os.path.exists(os.path.join(run_a2, "summary.json")):
    fail("a refused --out lost the run it named")

# Python.
sys.path.insert(0, os.path.join(BUILD, "lib/python3.11/dist-packages"))
import pta  # noqa: E402

result = pta.compare(run_a, seed_run, out=os.path.join(work, "python"), tolerance=nearest * 1.01)
if result["worse"] or result["verdict"] != "not worse" or result["out"] != os.path.join(work, "python"):
    fail(f"pta.compare: {result['verdict']}, {result['out']}")
print("compare: identical runs, two builds, the tolerance, two nightlies, bad input and pta.compare as expected")
