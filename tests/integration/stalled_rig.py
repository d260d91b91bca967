#!/usr/bin/python3
"""A real-time run whose emulator stops for 2 s (SIGSTOP, then SIGCONT) fails, naming the stall: frames.log's stamps
count sensor periods and show no gap, so only the wall time between sensor frames reaching the harness tells
(the default rig_responsive check of a real-time run). Stopped during a move, that move's checks are skipped naming
the stall rather than failed against the controller. The same scenario undisturbed passes.

usage: stalled_rig.py WORK_DIR"""
import json
import os
import signal
import subprocess
import sys
import time

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.environ["PTA_SOURCE"]
WORK = os.path.join(sys.argv[1], "stalled_rig")
SCENARIO = f"{SOURCE}/scenarios/fault_sensor_dropout.yaml"


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


def emulator_of(out):
    """The pid of the pta-emulator writing into `out` (from /proc)."""
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                command = open(f"/proc/{entry}/cmdline", "rb").read().split(b"\0")
            except OSError:
                continue
            if command and command[0].endswith(b"pta-emulator") and any(out.encode() in c for c in command):
                return int(entry)
    return None


def responsive(out):
    summary = json.load(open(os.path.join(out, "summary.json")))
    return next((c for c in summary["checks"] if c["name"] == "rig_responsive"), None)


quiet = os.path.join(WORK, "quiet")
run = subprocess.run([f"{BUILD}/bin/pta-harness", "run", SCENARIO, "--out", quiet], capture_output=True, text=True,
                     timeout=120)
check = responsive(quiet)
if run.returncode != 0 or check is None or not check["passed"]:
    fail(f"undisturbed: exit {run.returncode}, rig_responsive {check}")
print(f"undisturbed: PASS, {check['message']}")

stalled = os.path.join(WORK, "stalled")
harness = subprocess.Popen([f"{BUILD}/bin/pta-harness", "run", SCENARIO, "--out", stalled], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
deadline = time.time() + 30
while time.time() < deadline and not os.path.exists(os.path.join(stalled, "frames.log.partial")):
    time.sleep(0.05)
time.sleep(1.0)  # into move 1 (0.5 to 2.5 s)
emulator = emulator_of(stalled)
if emulator is None:
    fail("no pta-emulator of the run found")
os.kill(emulator, signal.SIGSTOP)
time.sleep(2.0)
os.kill(emulator, signal.SIGCONT)
out, err = harness.communicate(timeout=120)
check = responsive(stalled)
if harness.returncode != 1 or check is None or check["passed"]:
    fail(f"stalled 2 s: exit {harness.returncode}, rig_responsive {check}\n{out}\n{err[-2000:]}")
if not 1.9 <= check["value"] <= 3.0 or "the rig stalled: no sensor frame for" not in err:
    fail(f"the stall's length or the terminal's words: {check['value']} s, {check['message']}")
summary = json.load(open(os.path.join(stalled, "summary.json")))
move_checks = [c for c in summary["checks"] if c["move"] == 1]
if not move_checks or any("the rig stalled during the span" not in c["skipped"] for c in move_checks):
    fail(f"move 1's checks are not skipped naming the stall: {[(c['name'], c['skipped']) for c in move_checks]}")
failed = [c["name"] for c in summary["testcases"] if c["status"] == "failed"]
if failed != ["rig_responsive"]:
    fail(f"the stall should fail once, as rig_responsive: failed testcases {failed}")
print(f"stalled 2 s: exit 1, {check['message']}; {len(move_checks)} checks of move 1 skipped")
print("PASSED")
