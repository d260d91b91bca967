"""Values the wire cannot carry, or that make no physical sense, stop a scenario before anything starts.

range_discipline.py PTA_HARNESS SOURCE FOLDER: each case changes one field of a valid scenario (or of a copy of the
reference plant), runs `pta-harness run --inproc`, and expects a refusal naming the file and the field, with no crash
and no output folder written. Before the cases, the unchanged scenario must run (so that each refusal is the change's).
"""
import os
import re
import shutil
import subprocess
import sys

harness, source, folder = sys.argv[1:4]
os.makedirs(folder, exist_ok=True)
PLANTS = os.path.join(source, "scenarios/plants")
CONTROLLERS = os.path.join(source, "scenarios/controllers")

BASE = f"""name: range_case
description: one field changed per case (tests/cli/range_discipline.py)
plant: {PLANTS}/pta200.yaml
controller: {CONTROLLERS}/paper.yaml
target: inproc
duration: 1.0
moves:
  - {{at: 0.1, target: 0.020, duration: 0.5}}
injections:
  - {{at: 0.2, kind: coulomb_friction, value: 10}}
checks:
  - {{check: travel_within, range: [0.005, 0.065]}}
"""

CASES = [
    # (what, old text, new text, the message's pattern)
    ("an injection the wire's float cannot carry", "value: 10", "value: 1e39",
     r"injections\[0\]\.value: coulomb_friction must lie in \[0, 5000\] N \(got 1e\+39\)"),
    ("an injection that would break the physics", "kind: coulomb_friction, value: 10",
     "kind: stiffness_error, value: -3e38", r"injections\[0\]\.value: stiffness_error must lie in \[-0\.9, 10\]"),
    ("a move shorter than the wire's 1 ms", "duration: 0.5}", "duration: 0.0004}",
     r"moves\[0\]\.duration: goes on the wire as MotionCommand\.TransitionTime, whose range is \[0\.001, "),
    ("a move target beyond the wire's range", "target: 0.020", "target: 0.25",
     r"moves\[0\]\.target: goes on the wire as MotionCommand\.TargetPosition, whose range is \[-0\.01, 0\.2\] m"),
    ("a move target outside the controller model's maps", "target: 0.020", "target: 0.19",
     r"moves\[0\]\.target: 0\.19 m: the controller's model .* rests there at no pressure of its maps' range"),
    ("a duration that cannot be held in memory", "duration: 1.0\n", "duration: 1e308\n",
     r"duration: the run would last 1e\+308 s; at most 3600 s"),
    ("a duration of a million seconds", "duration: 1.0\n", "duration: 1e6\n",
     r"duration: the run would last 1e\+06 s; at most 3600 s"),
    ("a name that climbs out of the output folder", "name: range_case", "name: ../../../x",
     r"name: must be letters, digits"),
    ("an effect out of range in the scenario", "injections:", "emulator:\n  effects: {force_gain: -1}\ninjections:",
     r"emulator\.effects\.force_gain: must lie in \[0\.1, 10\] \(got -1\)"),
    ("a scenario with an empty list of checks", "checks:\n  - {check: travel_within, range: [0.005, 0.065]}\n",
     "checks: []\n", r"checks: none: a scenario without a check would pass having judged nothing"),
    ("an expected failure without its cause", "checks:\n", "expect_failure: \"move 1: max_tracking_error\"\nchecks:\n",
     r"expect_failure: must be \{testcase: NAME, cause: check_failed or controller_killed\}"),
    ("a rig on a transport no process shares", "target: inproc", "target: rig\nrig_transport: inproc:x",
     r"rig_transport: must be socketcan:IFACE or socketcand://HOST:PORT/CHANNEL \(got 'inproc:x'\)"),
    ("a rig on a transport of no kind", "target: inproc", "target: rig\nrig_transport: can0",
     r"rig_transport: must be socketcan:IFACE or socketcand://HOST:PORT/CHANNEL \(got 'can0'\)"),
    ("an injection under a name it had before it took its quantity's", "kind: coulomb_friction, value: 10",
     "kind: supply_drop, value: 0.3", r"injections\[0\]\.kind: 'supply_drop' is now named 'supply_loss', the name its "
     r"quantity has in plant files and on the wire"),
    ("a scenario without checks", "checks:\n  - {check: travel_within, range: [0.005, 0.065]}\n", "",
     r"checks: none: a scenario without a check would pass having judged nothing"),
]


def run(text, name):
    path = os.path.join(folder, name + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    out = os.path.join(folder, "out-" + name)
    shutil.rmtree(out, ignore_errors=True)
    result = subprocess.run([harness, "run", path, "--inproc", "--out", out], capture_output=True, text=True)
    return path, out, result


failures = 0
path, _, result = run(BASE, "base")
if result.returncode != 0:
    sys.exit(f"FAIL: the unchanged scenario does not run (exit {result.returncode}):\n{result.stderr}")
print("the unchanged scenario runs")
for k, (what, old, new, pattern) in enumerate(CASES):
    assert old in BASE, old
    path, out, result = run(BASE.replace(old, new, 1), f"case{k}")
    message = result.stderr.strip().splitlines()[-1] if result.stderr.strip() else ""
    problems = []
    if result.returncode != 2:
        problems.append(f"exit {result.returncode}, not 2")
    if not re.search(re.escape(path) + ": " + pattern, result.stderr):
        problems.append("message does not match")
    if os.path.exists(os.path.join(out, "signals.csv")):
        problems.append("it ran")
    print(("FAIL" if problems else "ok  ") + f" {what}: {message}" + (f" [{', '.join(problems)}]" if problems else ""))
    failures += bool(problems)

# The plant file's effects: the same ranges, naming the plant file.
plant = os.path.join(folder, "pta200-with-effects.yaml")
with open(os.path.join(PLANTS, "pta200.yaml")) as f:
    text = f.read()
with open(plant, "w") as f:
    f.write(text + "\neffects: {coulomb_friction: -5}\n")
_, _, result = run(BASE.replace(f"{PLANTS}/pta200.yaml", plant, 1), "plant-effects")
ok = result.returncode == 2 and re.search(
    re.escape(plant) + r": effects\.coulomb_friction: must lie in \[0, 5000\] N \(got -5\)", result.stderr)
print(("ok  " if ok else "FAIL") + " an effect out of range in a plant file: " + result.stderr.strip()[-200:])
failures += not ok
sys.exit(1 if failures else 0)
