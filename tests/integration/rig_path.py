#!/usr/bin/python3
"""The rig path end to end (issue 16): a stand-in rig, pta-emulator without --test-mode serving its own socketcand bus
on a port of its own as a remote rig would, and `pta-harness run --rig` of the paper's slow moves (moves 1 and 2 of
Fig. 7, T = 2 s) against it in real time. A python-can client on the rig's bus sees every frame: not one test frame
(TestControl 0x7E0, TestInject 0x7E1) may reach a rig, and the rig counts none refused. The harness starts the
controller build without --test-mode and starts no emulator or bus of its own. The run's outputs are those of a run
against the emulator: the same files, valid JUnit, the same check testcases and summary.json keys as the same
scenario run against the emulator.

usage: rig_path.py WORK_DIR
"""
import json
import os
import subprocess
import sys
import threading

from rig_processes import BUILD, MOTION, SOURCE, TEST_CONTROL, TEST_INJECT, Rig, fail, junit_outcomes, quiet_python_can

work = os.path.join(sys.argv[1], "rig-path")
os.makedirs(work, exist_ok=True)
harness = os.path.join(BUILD, "bin/pta-harness")
SLOW_MOVES = """name: rig_slow_moves
description: the paper's slow moves (Fig. 7, moves 1 and 2) on a rig
plant: {source}/scenarios/plants/pta200.yaml
controller: {source}/scenarios/controllers/paper.yaml
target: {target}
duration: 6.5
moves:
  - {{at: 0.5, target: 0.026, duration: 2.0}}
  - {{at: 3.5, target: 0.018, duration: 2.0}}
checks:
  - {{check: max_tracking_error, move: 1, below: 0.0002}}
  - {{check: max_tracking_error, move: 2, below: 0.0002}}
  - {{check: saturated, move: 1, expected: false}}
  - {{check: saturated, move: 2, expected: false}}
  - {{check: travel_within, range: [0.005, 0.065]}}
  - {{check: pressure_below, below: 90000}}
"""


def scenario(name, target, extra=""):
    path = os.path.join(work, name + ".yaml")
    with open(path, "w") as f:
        f.write(SLOW_MOVES.format(source=SOURCE, target=target) + extra)
    return path


def outputs(out):
    """The files of a run's folder, its junit testcases by name and outcome, and summary.json."""
    cases = {name: kind for name, (kind, _) in junit_outcomes(out).items()}
    return set(os.listdir(out)), cases, json.load(open(os.path.join(out, "summary.json")))


with quiet_python_can(), Rig() as rig:
    stats = os.path.join(work, "rig-stats.json")
    stand_in = rig.served_bus("--stats", stats)  # real time, no test mode, until stopped: a rig
    sniffer = rig.client()
    seen, stop = [], threading.Event()

    def sniff():
        while not stop.is_set():
            message = sniffer.recv(0.2)
            if message is not None:
                seen.append(message)

    listening = threading.Thread(target=sniff, daemon=True)
    listening.start()
    rig_yaml = scenario("rig", "rig", f"rig_transport: {rig.transport()}\n")
    out = os.path.join(work, "rig-run")
    run = subprocess.run([harness, "-v", "run", rig_yaml, "--rig", "--out", out], capture_output=True, text=True,
                         timeout=120)
    stop.set()
    listening.join()
    sniffer.shutdown()
    stand_in.terminate()
    stand_in.wait(10)
    rig_log = rig.log("emulator")

print(run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr[-800:])
if run.returncode != 0:
    fail(f"pta-harness run --rig exited {run.returncode}:\n{run.stdout}\n{run.stderr[-2000:]}")
ids = {}
for message in seen:
    ids[message.arbitration_id] = ids.get(message.arbitration_id, 0) + 1
print("frames on the rig's bus by id:", {hex(k): v for k, v in sorted(ids.items())})
test_frames = ids.get(TEST_CONTROL, 0) + ids.get(TEST_INJECT, 0)
if test_frames:
    fail(f"{test_frames} test frames reached the rig")
if ids.get(MOTION, 0) != 2:
    fail(f"the sniffer saw {ids.get(MOTION, 0)} motion commands, 2 expected: it did not see the run")
if "test frame outside test mode" in rig_log or json.load(open(stats))["bad_frames"] != 0:
    fail("the rig refused frames: " + rig_log[-800:])
started = [line for line in run.stderr.splitlines() if "starting" in line or "started" in line]
controller_lines = [line for line in started if "pta-controller" in line]
if not controller_lines or any("--test-mode" in line for line in controller_lines):
    fail(f"the controller build's command line, from -v: {controller_lines}")
if any("pta-emulator" in line or "pta-bus" in line for line in started):
    fail(f"the harness started an emulator or a bus of its own against a rig: {started}")
print("controller started as:", controller_lines[0].split("] ")[-1])

# The same scenario against the emulator (lockstep, as the nightly runs it): the same kind of report.
emulator_out = os.path.join(work, "emulator-run")
against_emulator = subprocess.run([harness, "run", scenario("emulator", "emulator"), "--out", emulator_out],
                                  capture_output=True, text=True, timeout=120)
if against_emulator.returncode != 0:
    fail(f"the scenario against the emulator exited {against_emulator.returncode}: {against_emulator.stderr[-800:]}")
rig_files, rig_cases, rig_summary = outputs(out)
emulator_files, emulator_cases, emulator_summary = outputs(emulator_out)
process_logs = {"bus.log", "bus.port", "emulator.log", "emulator.json"}  # the emulator's processes, not a rig's
if rig_files != emulator_files - process_logs:
    fail(f"files differ: rig {sorted(rig_files)}, emulator {sorted(emulator_files)}")
SENDERS = "frames from their own senders"
checks = lambda cases: {name: kind for name, kind in cases.items() if not name.startswith("process ") and name != SENDERS}
# A rig runs in real time, so it also gets the default rig_responsive check, which a lockstep run has no use for; on
# the rig's bus no frame can be attributed to its sender, on the bus the harness serves every one is.
if (rig_cases.get("rig_responsive") != "passed" or "rig_responsive" in emulator_cases
        or rig_cases.get(SENDERS) != "skipped" or emulator_cases.get(SENDERS) != "passed"
        or {**checks(emulator_cases), "rig_responsive": "passed"} != checks(rig_cases)
        or set(checks(rig_cases).values()) != {"passed"}):
    fail(f"testcases differ or fail: rig {rig_cases}, emulator {emulator_cases}")
if rig_summary.keys() != emulator_summary.keys() or rig_summary["target"] != "rig":
    fail(f"summary.json keys differ: rig {sorted(rig_summary)}, emulator {sorted(emulator_summary)}")
errors = {c["name"]: c["value"] for c in rig_summary["checks"] if c["name"].endswith("max_tracking_error")}
print(f"rig run: {len(rig_cases)} testcases passed, files {sorted(rig_files)}; max tracking error "
      + ", ".join(f"{name} {value * 1e3:.3f} mm" for name, value in errors.items()))
print("PASSED")
