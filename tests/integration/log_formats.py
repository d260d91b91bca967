#!/usr/bin/python3
"""The logs rigs are recorded with give what frames.log gives: a run's frames.log (a leak hidden) converted to Vector
ASC by can-utils' log2asc and by python-can's ASCWriter, to PEAK TRC by python-can's TRCWriter, to candump lines
with a trailing direction by python-can's CanutilsLogWriter, and to BLF by python-can's BLFWriter then back to ASC
with `python3 -m can.logconvert`. `pta-harness diagnose` of each names the same cause with the same value, and
`pta-harness replay --inproc` of each matches the build. A BLF file itself is refused by name (exit 2).

usage: log_formats.py WORK_DIR"""
import os
import re
import subprocess
import sys

import can

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
HARNESS = f"{BUILD}/bin/pta-harness"
PLANT = f"{SOURCE}/scenarios/plants/pta200.yaml"
CONTROLLER = f"{SOURCE}/scenarios/controllers/paper-antiwindup.yaml"  # the excitation scenario's
folder = os.path.join(WORK, "log_formats")
os.makedirs(folder, exist_ok=True)
ok = True


def check(condition, message):
    global ok
    print(("ok   " if condition else "FAIL ") + message)
    ok &= condition


def harness(*args):
    return subprocess.run([HARNESS, *args], capture_output=True, text=True, timeout=300)


# A run of the excitation moves with a leak hidden (3x the finds_leak test's size, so that it is named plainly).
scenario = open(f"{SOURCE}/scenarios/diagnosis/excitation.yaml").read()
scenario = scenario.replace("plant: ../plants/", f"plant: {SOURCE}/scenarios/plants/")
scenario = scenario.replace("controller: ../controllers/", f"controller: {SOURCE}/scenarios/controllers/")
scenario = re.sub(r"(?m)^emulator:\n", "emulator:\n  effects: {leak_conductance: 3.0e-10}\n", scenario, count=1)
with open(os.path.join(folder, "hidden_leak.yaml"), "w") as f:
    f.write(scenario)
run = harness("run", "--inproc", os.path.join(folder, "hidden_leak.yaml"), "--out", os.path.join(folder, "run"))
if not os.path.exists(os.path.join(folder, "run", "frames.log")):
    sys.exit(f"FAILED: the run wrote no frames.log: {run.stderr[-800:]}")
frames_log = os.path.join(folder, "run", "frames.log")

logs = {"frames.log": frames_log}
subprocess.run(["log2asc", "-I", frames_log, "-O", os.path.join(folder, "log2asc.asc"), "vcan0"], check=True)
logs["log2asc ASC"] = os.path.join(folder, "log2asc.asc")
messages = list(can.LogReader(frames_log))
for label, name, writer in (("python-can ASC", "python-can.asc", can.ASCWriter),
                            ("python-can TRC", "python-can.trc", can.TRCWriter),
                            ("python-can candump", "python-can.log", can.CanutilsLogWriter),
                            ("python-can BLF", "python-can.blf", can.BLFWriter)):
    with writer(os.path.join(folder, name)) as out:
        for message in messages:
            out.on_message_received(message)
    logs[label] = os.path.join(folder, name)
blf = logs.pop("python-can BLF")
subprocess.run([sys.executable, "-m", "can.logconvert", blf, os.path.join(folder, "from-blf.asc")], check=True,
               capture_output=True)
logs["BLF -> can.logconvert ASC"] = os.path.join(folder, "from-blf.asc")
print("formats:", ", ".join(f"{label} ({open(path, 'rb').read(40)!r})" for label, path in logs.items()))

causes = {}
for label, path in logs.items():
    slug = re.sub(r"[^a-z0-9]+", "-", label.lower())
    diagnosis = harness("diagnose", path, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-" + slug))
    named = re.findall(r"^cause: (\w+) = (\S+)", diagnosis.stdout, re.M)
    causes[label] = named
    check(diagnosis.returncode in (0, 1) and bool(named), f"diagnose of {label}: exit {diagnosis.returncode}, {named} "
                                                    f"{diagnosis.stderr.strip().splitlines()[-1:] if not named else ''}")
    replay = harness("replay", path, "--inproc", "--controller", CONTROLLER, "--out", os.path.join(folder, "replay-" + slug))
    verdict = replay.stdout.strip().splitlines()[-1:] if replay.stdout.strip() else replay.stderr[-300:]
    check(replay.returncode == 0 and "no difference in 30000 valve commands" in replay.stdout,
          f"replay of {label}: exit {replay.returncode}: {verdict}")
reference = causes["frames.log"]
check(bool(reference) and reference[0][0] == "leak_conductance", f"frames.log names the leak: {reference}")
for label, named in causes.items():
    same = [n for n, _ in named] == [n for n, _ in reference] and all(
        abs(float(a) - float(b)) <= 1e-3 * abs(float(b)) for (_, a), (_, b) in zip(named, reference))
    check(same, f"{label} gives the causes of frames.log: {named}")

refused = harness("diagnose", blf, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-blf"))
check(refused.returncode == 2 and "Vector BLF" in refused.stderr and "can.logconvert" in refused.stderr,
      f"a BLF file is refused by name, with the conversion: exit {refused.returncode}: {refused.stderr.strip()[-300:]}")
replayed = harness("replay", blf, "--inproc", "--controller", CONTROLLER, "--out", os.path.join(folder, "replay-blf"))
check(replayed.returncode == 2 and "Vector BLF" in replayed.stderr, f"replay refuses it too: exit {replayed.returncode}")
sys.exit(0 if ok else 1)
