#!/usr/bin/python3
"""Checks what happened on vcan0 inside qemu (console of tests/vcan/run-in-qemu): in real time the sensor frames
answered by valve commands, every sensor counter echoed, the malformed frames counted by the emulator, the candump log
replayed whole by canplayer; in lockstep the paper's Fig. 7 scenario passing every check of pta-harness, its tracking
among them; against a stand-in rig (pta-emulator without --test-mode) `pta-harness run --rig` sending no test frame.
Tracking in real time is reported, not judged: under qemu without KVM the emulated CPU misses deadlines by
milliseconds (see the latency line), which measures the host, not the code."""
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "integration"))
from pta_wire import decode, frame_id  # noqa: E402 (the integration tests' view of pta.dbc)

SENSOR, VALVE, MOTION, STATUS_A = (frame_id(m) for m in ("Sensor", "ValveCommand", "MotionCommand", "ControllerStatusA"))

text = open(sys.argv[1]).read()
log = text.split("PTA-VCAN log begin\n")[1].split("PTA-VCAN log end")[0].splitlines()
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


frames = [re.match(r"\((\d+\.\d{6})\) vcan0 ([0-9A-F]{3})#([0-9A-F]*)$", line) for line in log]
check(all(frames), f"{len(log)} lines in candump -L format")
frames = [(float(m[1]), int(m[2], 16), bytes.fromhex(m[3])) for m in frames if m]
sensors = [f for f in frames if f[1] == SENSOR]
valves = [f for f in frames if f[1] == VALVE and len(f[2]) == 8]
check(len(sensors) > 4500, f"{len(sensors)} sensor frames in 5 s")
# Under qemu without KVM frames are lost between processes on vcan0 (one run: candump recorded 4948 of the 5000 sensor
# frames the emulator sent, the emulator received 4837 valve commands for the controller's 5001 steps, and candump
# 4743; on a busier host 4325 of 4972): the real-time exchange is judged on half of them answered (a controller that
# stops answering, or answers on a wrong id, fails it); every frame answered is the lockstep half's check.
check(len(valves) >= 0.5 * len(sensors), f"{len(valves)} valve commands answer them")
echoes = {decode(VALVE, v[2])["SensorCounterEcho"] for v in valves}
check(len(echoes) == 256, "valve commands echo every sensor counter")

reference, worst, last_z = None, 0.0, None
move = next(t for t, i, d in frames if i == MOTION)
for t, can_id, data in frames:
    if can_id == STATUS_A:
        reference = decode(STATUS_A, data)["ReferencePosition"]
    elif can_id == SENSOR and reference is not None and t > move:
        last_z = decode(SENSOR, data)["Position"]
        worst = max(worst, abs(last_z - reference))
print(f"     real-time move under qemu: max |e| {worst * 1e3:.3f} mm, last position "
      f"{last_z * 1e3 if last_z is not None else float('nan'):.3f} mm (target 26 mm; one run arrived within 0.015 mm, "
      "one on a busier host stopped at 32.3 mm)")
check(last_z is not None, "sensor frames followed the move")

emulator = text.split("PTA-VCAN emulator\n")[1].split("PTA-VCAN controller")[0]
for reason in ("wrong length", "unknown id", "test frame outside test mode"):
    check(reason in emulator, f"emulator counted '{reason}'")
latency = re.search(r"wake-up latency (.*)", emulator)
print("     emulator under qemu: " + (latency[1] if latency else "no latency line"))
summary = re.search(r"steps (\d+), saturated \d+, missed sensor frames (\d+)", text.split("PTA-VCAN controller\n")[1])
received = re.search(r"valve commands (\d+);", emulator)
print("     under qemu: " + (f"controller steps {summary[1]}, missed sensor frames {summary[2]}" if summary else
                             "no controller summary") + f"; emulator received {received[1] if received else '?'} valve commands")
replayed = re.search(r"PTA-VCAN replayed (\d+) of (\d+)", text)
check(replayed is not None and replayed[1] == replayed[2], "canplayer replayed the whole log: " +
      (f"{replayed[1]} of {replayed[2]}" if replayed else "no result"))
ours = re.search(r"PTA-VCAN ours replayed (\d+) of (\d+)", text)
check(ours is not None and ours[1] == ours[2] and int(ours[2]) > 0,
      "canplayer replayed the log our writer wrote: " + (f"{ours[1]} of {ours[2]}" if ours else "no result"))
# frames.log (absolute time stamps, as candump -l writes them) through canplayer: every frame, the gaps kept.
recorded = re.search(r"PTA-VCAN frames.log replayed (\d+) of (\d+), first stamp \((\d+)\.", text)
check(recorded is not None and recorded[1] == recorded[2] and int(recorded[2]) > 0 and int(recorded[3]) > 1.7e9,
      "canplayer replayed the harness's frames.log, its stamps epoch times: " +
      (f"{recorded[1]} of {recorded[2]}, first stamp {recorded[3]} s" if recorded else "no result"))
harness = re.search(r"PTA-VCAN harness exit (\d+)\n(.*?)PTA-VCAN harness recorded (\d+)", text, re.S)
check(harness is not None and harness[1] == "0" and "paper_fig7: PASS" in harness[2],
      "pta-harness ran paper_fig7 on vcan0 in lockstep and every check passed")
if harness is not None and (harness[1] != "0" or "paper_fig7: PASS" not in harness[2]):
    print(harness[2])
check(harness is not None and int(harness[3]) == 10000,
      f"the harness recorded {harness[3] if harness else 'no'} sensor frames (10 s at 1 kHz: 10000)")
# The rig path: `pta-harness run --rig` against pta-emulator without --test-mode on vcan0.
rig = re.search(r"PTA-VCAN rig harness exit (\d+)\n(.*?)PTA-VCAN rig emulator\n(.*?)PTA-VCAN rig frames (\d+), test frames "
                r"(\d+), motion commands (\d+)\nPTA-VCAN rig outputs ([^\n]*)", text, re.S)
check(rig is not None, "the rig run's markers are on the console")
if rig is not None:
    exit_code, harness_log, rig_log, frames, test_frames, motions, outputs = rig.groups()
    verdict = re.search(r"rig_slow_moves: (PASS|FAIL)[^\n]*", harness_log)
    check(exit_code == "0" and verdict is not None and verdict[1] == "PASS",
          f"pta-harness run --rig on vcan0: exit {exit_code}, " + (verdict[0] if verdict else "no verdict line"))
    if exit_code != "0":
        print(harness_log[-2000:])
    for message in dict.fromkeys(re.findall(r'"message": "([^"]+)"', harness_log)):  # checks and testcases alike
        print("     rig run under qemu: " + message)
    check(int(test_frames) == 0 and int(motions) == 2 and int(frames) > 5000,
          f"on the rig's bus {frames} frames, {motions} motion commands, {test_frames} test frames")
    check("test frame outside test mode" not in rig_log, "the stand-in rig refused no test frame")
    started = [line for line in harness_log.splitlines() if "started " in line]
    check(len(started) == 1 and "pta-controller" in started[0] and "--test-mode" not in started[0],
          "the harness started the controller alone, without --test-mode: " + "; ".join(
              line.split("] ")[-1] for line in started))
    check(all(name in outputs.split() for name in ("report.html", "junit.xml", "summary.json", "signals.csv",
                                                    "frames.log")), f"the rig run's outputs: {outputs}")
sys.exit(0 if ok else 1)
