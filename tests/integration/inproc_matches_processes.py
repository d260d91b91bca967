#!/usr/bin/python3
"""The inproc target (rig and controller node linked into pta-harness, in-process bus) and the process target
(pta-bus, pta-emulator, pta-controller) run the same rig from the same scenario: for every lockstep scenario of the
library, same seed, the two write byte-identical signals.csv and the same check values to the last digit. Real-time
scenarios cannot run in process and are listed as such. And signals.csv writes the measured position and pressure
exactly as the sensor frames of frames.log carry them.

usage: inproc_matches_processes.py WORK_DIR"""
import glob
import json
import os
import subprocess
import sys

from pta_wire import decode, frame_id

SENSOR = frame_id("Sensor")

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def run(path, inproc):
    name = os.path.splitext(os.path.basename(path))[0]
    out = os.path.join(WORK, f"inproc-{name}-{'inproc' if inproc else 'processes'}")
    command = [f"{BUILD}/bin/pta-harness", "run", path, "--out", out]
    result = subprocess.run(command + (["--inproc"] if inproc else []), capture_output=True, text=True, timeout=300)
    print(result.stdout.strip())
    summary = json.load(open(os.path.join(out, "summary.json")))
    signals = open(os.path.join(out, "signals.csv")).read().splitlines()
    return result.returncode, summary, signals, out


def sensor_readings(out):
    """Position (um) and pressure (Pa) of each sensor frame in frames.log, decoded through pta.dbc."""
    for line in open(os.path.join(out, "frames.log")):
        identifier, data = line.split()[2].split("#")
        if int(identifier, 16) == SENSOR:
            sensor = decode(SENSOR, bytes.fromhex(data))
            yield round(sensor["Position"] * 1e6), round(sensor["Pressure"])


compared = []
for path in sorted(glob.glob(f"{SOURCE}/scenarios/*.yaml")):
    name = os.path.splitext(os.path.basename(path))[0]
    if "clock: real_time" in open(path).read():
        print(f"--   {name}: real time, cannot run in process")
        continue
    compared.append(name)
    code_p, summary_p, signals_p, _ = run(path, False)
    code_i, summary_i, signals_i, out_i = run(path, True)
    if name == "paper_fig7":
        # Steps of 1 um and 1 Pa: six decimals and none, each value the frame's to the digit.
        header = signals_i[0].split(",")
        z, p = header.index("z_m"), header.index("p_rel_Pa")
        texts = [(row.split(",")[z], row.split(",")[p]) for row in signals_i[1:]]
        frames = [(f"{position / 1e6:.6f}", str(pressure)) for position, pressure in sensor_readings(out_i)]
        differing = [(a, b) for a, b in zip(texts, frames) if a != b]
        first = f", the first {differing[0][0]} against {differing[0][1]}" if differing else ""
        check(len(texts) == len(frames) and not differing,
              f"{name}: signals.csv's z and p_rel are the sensor frames' to the digit ({len(frames)} frames, "
              f"{len(differing)} rows differ{first})")
    check(code_p == code_i, f"{name}: the same exit code ({code_p} in processes, {code_i} inproc)")
    differing = [k for k, (a, b) in enumerate(zip(signals_p, signals_i)) if a != b]
    first = f"; first at line {differing[0] + 1}: {signals_p[differing[0]]} | {signals_i[differing[0]]}" if differing else ""
    check(len(signals_p) == len(signals_i) and not differing,
          f"{name}: signals.csv identical ({len(signals_p)} and {len(signals_i)} lines, {len(differing)} differ{first})")
    values_p = [(c["name"], c["passed"], c["value"]) for c in summary_p["checks"]]
    values_i = [(c["name"], c["passed"], c["value"]) for c in summary_i["checks"]]
    check(values_p == values_i, f"{name}: the same {len(values_i)} check values to the last digit")
check(len(compared) >= 7, f"{len(compared)} lockstep scenarios compared: {', '.join(compared)}")
sys.exit(0 if ok else 1)
