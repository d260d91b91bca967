#!/usr/bin/python3
"""pta-harness compensate on the library's compensation scenarios: each run, diagnosed, run again compensating
what the diagnosis found, at least halves the RMS tracking error over the paper's four moves or brings it within 1.5
times the clean run's, and raises no move's max error beyond the noise; the gain table is on the terminal, in
summary.json and in report.html. The refused_* scenarios' diagnoses are unexplained or ambiguous: nothing is
compensated and each cause is refused, naming why. Each scenario's `compensation` expectation is a passing testcase of
its summary.json and junit.xml. With the wrong sign forced (--reverse) the loop's check fails (exit 1). The nightly runs
a scenario that names its expectation through the loop: a gain scenario with its hidden effect removed fails there.

usage: compensation_loop.py WORK_DIR"""
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
SCENARIOS = f"{SOURCE}/scenarios/compensation"


def compensate(name, *extra):
    out = os.path.join(WORK, "compensation", name + "".join(extra).replace("-", "_"))
    run = subprocess.run([f"{BUILD}/bin/pta-harness", "compensate", f"{SCENARIOS}/{name}.yaml", "--out", out, *extra],
                         capture_output=True, text=True, timeout=300)
    print(run.stdout.strip())
    summary = json.load(open(os.path.join(out, "summary.json"))) if os.path.exists(os.path.join(out, "summary.json")) else {}
    return run, summary, out


failures = []
# In process: the same figures as through the processes (a lockstep run is deterministic) at a seventh of the time;
# --reverse and the nightly below take the processes' path.
for name in sorted(f[:-5] for f in os.listdir(SCENARIOS) if f.endswith(".yaml")):
    run, summary, out = compensate(name, "--inproc")
    if run.returncode != 0 or not summary:
        failures.append(f"{name}: exit {run.returncode}\n{run.stderr[-2000:]}")
        continue
    expected = "refused" if name.startswith("refused_") else "gain"
    cases = {c["name"]: c["status"] for c in summary["testcases"]}
    junit = ElementTree.parse(os.path.join(out, "junit.xml")).getroot()
    if summary["compensation_expected"] != expected or cases.get(f"compensation expected: {expected}") != "passed" \
            or junit.find(f".//testcase[@name='compensation expected: {expected}']") is None:
        failures.append(f"{name}: expected {expected}: summary {summary['compensation_expected']}, testcases {cases}")
    if name.startswith("refused_"):
        why = "unexplained" if "unexplained" in name else "ambiguous"
        if summary["compensated"] or not summary["refused"] or any(why not in r["why"] for r in summary["refused"]) \
                or os.path.exists(os.path.join(out, "after")) or "nothing compensated" not in run.stdout:
            failures.append(f"{name}: compensated {summary['compensated']}, refused {summary['refused']}")
        continue
    rms = summary["rms_error_m"]
    if not summary["gained"] or not (rms["after"] <= 0.5 * rms["before"] or rms["after"] <= 1.5 * rms["clean"]):
        failures.append(f"{name}: RMS {rms}: neither halved nor within 1.5 times the clean run's")
    for move in summary["moves"]:
        if move["after"]["max_error_m"] > move["before"]["max_error_m"] + max(0.2 * move["before"]["max_error_m"], 2e-6):
            failures.append(f"{name}: move {move['move']}: max error raised, {move['before']} -> {move['after']}")
    check = summary["checks"][0]
    if not summary["compensated"] or check["name"] != "compensation_gain" or check["passed"] is not True \
            or check["value"] != rms["after"] or cases.get("compensation_gain") != "passed":
        failures.append(f"{name}: compensated {summary['compensated']}, check {check}, testcases {cases}")
    html = open(os.path.join(out, "report.html")).read()
    if "Gain per move" not in html or f"<td>{summary['compensated'][0]['effect']}</td>" not in html:
        failures.append(f"{name}: report.html lacks the gain table or the compensated effect")
    if "move 4: max |e|" not in run.stdout:
        failures.append(f"{name}: no gain table on the terminal")
    names = [c["effect"] for c in summary["compensated"]]
    if f"compensate: [{', '.join(names)}]" not in open(os.path.join(out, "controller.yaml")).read():
        failures.append(f"{name}: controller.yaml does not compensate {names}")

# The diagnosis of the loop takes --cut-breakaways: friction_coulomb's stick-slip is cut out of its segments and the
# loop still gains.
run, summary, out = compensate("friction_coulomb", "--inproc", "--cut-breakaways")
cut = json.load(open(os.path.join(out, "diagnosis", "diagnosis.json")))["breakaways"] if summary else {}
if run.returncode != 0 or not summary.get("gained") or not cut.get("cut") or not cut.get("count"):
    failures.append(f"friction_coulomb --cut-breakaways: exit {run.returncode}, gained {summary.get('gained')}, "
                    f"breakaways {cut}")

# The wrong sign forced: the loop's check must say so.
run, summary, _ = compensate("load_mass", "--reverse")
if run.returncode != 1 or "compensation made tracking worse" not in run.stdout or summary["checks"][0]["passed"]:
    failures.append(f"load_mass --reverse: exit {run.returncode}, checks {summary.get('checks')}")

# The nightly runs a scenario naming its expectation through the loop, and judges it by it: load_mass and a refused
# one pass; load_mass with its hidden effect removed has nothing to compensate, so its expected gain fails.
library = os.path.join(WORK, "compensation", "nightly-scenarios")
os.makedirs(library, exist_ok=True)
for name, new_name, effects in (("load_mass", "load_mass", None), ("refused_unexplained_mixture", None, None),
                                ("load_mass", "load_mass_without_its_effect", "")):
    text = open(f"{SCENARIOS}/{name}.yaml").read().replace("../", f"{SOURCE}/scenarios/")
    if new_name:
        text = text.replace(f"name: {name}", f"name: {new_name}")
    if effects is not None:
        text = text.replace("  effects: {mass_error: 0.4}\n", effects)
    open(os.path.join(library, f"{new_name or name}.yaml"), "w").write(text)
nightly_out = os.path.join(WORK, "compensation", "nightly")
run = subprocess.run([f"{BUILD}/bin/pta-harness", "nightly", "--scenarios", library, "--out", nightly_out, "--jobs", "2"],
                     capture_output=True, text=True, timeout=600)
print(run.stdout.strip())
suites = {s.get("name"): s for s in ElementTree.parse(os.path.join(nightly_out, "junit.xml")).getroot()} \
    if os.path.exists(os.path.join(nightly_out, "junit.xml")) else {}
status = {name: {c.get("name"): ("failed" if c.find("failure") is not None else "skipped" if c.find("skipped")
                                 is not None else "passed") for c in suite.iter("testcase")} for name, suite in suites.items()}
if run.returncode != 1 or "2 of 3 scenarios pass" not in run.stdout \
        or status.get("load_mass", {}).get("compensation expected: gain") != "passed" \
        or status.get("refused_unexplained_mixture", {}).get("compensation expected: refused") != "passed" \
        or status.get("load_mass_without_its_effect", {}).get("compensation expected: gain") != "failed":
    failures.append(f"nightly of compensation scenarios: exit {run.returncode}, {run.stdout[-300:]}, {status}")

# Nothing to compensate: paper_fig7 with a controller compensating `all` of a model without effects is the paper's
# run, frame for frame.
controller = os.path.join(WORK, "compensation", "compensate-all.yaml")
with open(f"{SOURCE}/scenarios/controllers/paper.yaml") as paper, open(controller, "w") as out:
    out.write(paper.read().replace("model: ../plants/pta200.yaml", f"model: {SOURCE}/scenarios/plants/pta200.yaml")
              + "compensate: all\n")
signals = []
for extra in ([], ["--controller", controller]):
    out = os.path.join(WORK, "compensation", "fig7" + ("_compensating" if extra else ""))
    run = subprocess.run([f"{BUILD}/bin/pta-harness", "run", f"{SOURCE}/scenarios/paper_fig7.yaml", "--inproc", "--out", out,
                          *extra], capture_output=True, text=True, timeout=300)
    signals.append(open(os.path.join(out, "signals.csv")).read() if run.returncode == 0 else f"exit {run.returncode}")
if signals[0] != signals[1] or signals[0].startswith("exit"):
    failures.append(f"paper_fig7 compensating nothing differs from the paper's run ({signals[0][:20]}, {signals[1][:20]})")

print("PASSED" if not failures else "FAILED:\n" + "\n".join(failures))
sys.exit(0 if not failures else 1)
