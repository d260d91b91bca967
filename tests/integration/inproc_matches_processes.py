#!/usr/bin/python3
"""The inproc target (rig and controller node linked into pta-harness, in-process bus) gives the results of the
process target (pta-bus, pta-emulator, pta-controller) within the sensor noise: the same verdict, the same check
values, and the same signals period by period, for the paper's Fig. 7 and for a scenario with random frame loss. And
signals.csv writes the measured position and pressure exactly as the sensor frames of frames.log carry them.

usage: inproc_matches_processes.py WORK_DIR"""
import csv
import json
import os
import subprocess
import sys

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def run(scenario, inproc):
    out = os.path.join(WORK, f"inproc-{scenario}-{'inproc' if inproc else 'processes'}")
    command = [f"{BUILD}/bin/pta-harness", "run", f"{SOURCE}/scenarios/{scenario}.yaml", "--out", out]
    result = subprocess.run(command + (["--inproc"] if inproc else []), capture_output=True, text=True, timeout=300)
    print(result.stdout.strip())
    summary = json.load(open(os.path.join(out, "summary.json")))
    signals = list(csv.DictReader(open(os.path.join(out, "signals.csv"))))
    return result.returncode, summary, signals, out


def sensor_readings(out):
    """Position (um) and pressure (Pa) of each sensor frame in frames.log, decoded by hand from the DBC's layout."""
    for line in open(os.path.join(out, "frames.log")):
        identifier, data = line.split()[2].split("#")
        if identifier == "100":
            payload = bytes.fromhex(data)
            yield (int.from_bytes(payload[0:3], "little", signed=True),
                   int.from_bytes(payload[3:6], "little", signed=True))


for scenario, position_noise, pressure_noise in (("paper_fig7", 1e-6, 20.0), ("fault_frame_loss", 0.0, 20.0)):
    code_p, summary_p, signals_p, _ = run(scenario, False)
    code_i, summary_i, signals_i, out_i = run(scenario, True)
    if scenario == "paper_fig7":
        # Steps of 1 um and 1 Pa: six decimals and none, each value the frame's to the digit.
        texts = [(row["z"], row["p_rel"]) for row in signals_i]
        frames = [(f"{position / 1e6:.6f}", str(pressure)) for position, pressure in sensor_readings(out_i)]
        differing = [(a, b) for a, b in zip(texts, frames) if a != b]
        first = f", the first {differing[0][0]} against {differing[0][1]}" if differing else ""
        check(len(texts) == len(frames) and not differing,
              f"{scenario}: signals.csv's z and p_rel are the sensor frames' to the digit ({len(frames)} frames, "
              f"{len(differing)} rows differ{first})")
    check(code_p == code_i == 0, f"{scenario}: both pass (exit {code_p}, {code_i})")
    check(len(signals_p) == len(signals_i), f"{scenario}: {len(signals_i)} periods inproc, {len(signals_p)} in processes")
    # Within the sensor noise: three standard deviations, and never less than the sensors' resolution.
    z_limit, p_limit = max(3 * position_noise, 1e-6), max(3 * pressure_noise, 1.0)
    dz = max(abs(float(a["z"]) - float(b["z"])) for a, b in zip(signals_p, signals_i))
    dp = max(abs(float(a["p_rel"]) - float(b["p_rel"])) for a, b in zip(signals_p, signals_i))
    check(dz <= z_limit, f"{scenario}: position differs by at most {dz * 1e6:.2f} um (limit {z_limit * 1e6:.1f} um)")
    check(dp <= p_limit, f"{scenario}: pressure differs by at most {dp:.1f} Pa (limit {p_limit:.0f} Pa)")
    values_p = {c["name"]: (c["passed"], c["value"]) for c in summary_p["checks"]}
    values_i = {c["name"]: (c["passed"], c["value"]) for c in summary_i["checks"]}
    check(values_p.keys() == values_i.keys(), f"{scenario}: the same {len(values_i)} checks")
    for name in values_p.keys() & values_i.keys():
        (passed_p, value_p), (passed_i, value_i) = values_p[name], values_i[name]
        limit = p_limit if "pressure" in name else z_limit
        check(passed_p == passed_i and abs(value_p - value_i) <= limit,
              f"{scenario}: {name}: {value_i:.6g} inproc, {value_p:.6g} in processes")
sys.exit(0 if ok else 1)
