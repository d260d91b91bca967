#!/usr/bin/python3
"""The logs rigs are recorded with give what frames.log gives: a run's frames.log (a leak hidden) converted to Vector
ASC by can-utils' log2asc and by python-can's ASCWriter, to PEAK TRC by python-can's TRCWriter, to candump lines
with a trailing direction by python-can's CanutilsLogWriter, and to BLF by python-can's BLFWriter then back to ASC
with `python3 -m can.logconvert`. `pta-harness diagnose` of each names the same cause with the same value, and
`pta-harness replay --inproc` of each matches the build; the run's signals.csv names it too, within the stated
uncertainty. A BLF file itself is refused by name (exit 2).

The same run with --compress writes frames.log.gz and signals.csv.gz: gzip -t accepts them, python's gzip module and
python-can's LogReader read the plain run's frames and signals from them, the report links them, `pta-harness compare`
finds both runs' frames and signals identical, and diagnose and replay read them as they read frames.log (a log2asc
file gzipped by python's gzip too); signals.csv.gz gives signals.csv's diagnosis exactly. A compressed log cut off or
with a wrong check sum is refused, exit 2, saying which.

A log as a rig writes it: frames.log with error frames (CAN_ERR_FLAG ids), remote requests and CAN FD lines added
gives the same cause and counts each kind skipped (terminal and diagnosis.json); with the rig's Sensor frames also
on a second interface it is refused naming both, and read with --interface, the other interface's frames counted.

usage: log_formats.py WORK_DIR"""
import gzip
import json
import os
import re
import subprocess
import sys

import can

from browser import Browser, check_figures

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

# The same run, compressed.
packed = os.path.join(folder, "run-compressed")
run = harness("run", "--inproc", "--compress", os.path.join(folder, "hidden_leak.yaml"), "--out", packed)
gz_log, gz_csv = os.path.join(packed, "frames.log.gz"), os.path.join(packed, "signals.csv.gz")
check(run.returncode == 0 and os.path.exists(gz_log) and os.path.exists(gz_csv) and
      not any(os.path.exists(os.path.join(packed, name)) for name in ("frames.log", "signals.csv")),
      f"--compress writes frames.log.gz and signals.csv.gz only: exit {run.returncode}")
if not os.path.exists(gz_log) or not os.path.exists(gz_csv):
    sys.exit(f"FAILED: no compressed run to read: {run.stderr[-800:]}")
plain_bytes = sum(os.path.getsize(os.path.join(folder, "run", n)) for n in ("frames.log", "signals.csv"))
packed_bytes = os.path.getsize(gz_log) + os.path.getsize(gz_csv)
print(f"frames.log + signals.csv: {plain_bytes} bytes plain, {packed_bytes} compressed")
check(subprocess.run(["gzip", "-t", gz_log, gz_csv]).returncode == 0, "gzip -t accepts both")
with gzip.open(gz_csv, "rt") as packed_csv:
    check(packed_csv.read() == open(os.path.join(folder, "run", "signals.csv")).read(),
          "python's gzip reads signals.csv.gz as the plain run's signals.csv")
relative = lambda ms: [(round(m.timestamp - ms[0].timestamp, 6), m.arbitration_id, bytes(m.data)) for m in ms]
check(relative(list(can.LogReader(gz_log))) == relative(messages),
      "python-can's LogReader reads frames.log.gz as the plain run's frames.log")
report = open(os.path.join(packed, "report.html")).read()
check('href="frames.log.gz"' in report and 'href="signals.csv.gz"' in report, "the report links the compressed files")
compared = harness("compare", os.path.join(folder, "run"), packed, "--out", os.path.join(folder, "compare"))
summary = json.load(open(os.path.join(folder, "compare", "summary.json"))) if compared.returncode == 0 else {}
same = [(s["frames"]["identical"], s["signals_identical"]) for s in summary.get("scenarios", [])]
check(compared.returncode == 0 and same == [(True, True)],
      f"compare of the plain and the compressed run: identical frames and signals: exit {compared.returncode}, {same}")
logs["frames.log.gz (--compress)"] = gz_log
with open(logs["log2asc ASC"], "rb") as asc, gzip.open(os.path.join(folder, "log2asc.asc.gz"), "wb") as out:
    out.write(asc.read())
logs["log2asc ASC, gzip"] = os.path.join(folder, "log2asc.asc.gz")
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
    named = re.findall(r"^cause: (\w+) = (\S+) \+- (\S+)", diagnosis.stdout, re.M)
    causes[label] = named
    check(diagnosis.returncode in (0, 1) and bool(named), f"diagnose of {label}: exit {diagnosis.returncode}, {named} "
                                                    f"{diagnosis.stderr.strip().splitlines()[-1:] if not named else ''}")
    replay = harness("replay", path, "--inproc", "--controller", CONTROLLER, "--out", os.path.join(folder, "replay-" + slug))
    verdict = replay.stdout.strip().splitlines()[-1:] if replay.stdout.strip() else replay.stderr[-300:]
    check(replay.returncode == 0 and "no difference in 30000 valve commands" in replay.stdout,
          f"replay of {label}: exit {replay.returncode}: {verdict}")
reference = causes["frames.log"]
check(bool(reference) and reference[0][0] == "leak_conductance", f"frames.log names the leak: {reference}")
# The frame logs hold the same frames and stamps in whole microseconds: the same values to 0.1 %.
for label, named in causes.items():
    same = [n for n, *_ in named] == [n for n, *_ in reference] and all(
        abs(float(a) - float(b)) <= 1e-3 * abs(float(b)) for (_, a, _), (_, b, _) in zip(named, reference))
    check(same, f"{label} gives the causes of frames.log: {named}")
# The run's signals.csv: the same samples, the same values within the uncertainty either states.
csv = harness("diagnose", os.path.join(folder, "run", "signals.csv"), "--plant", PLANT, "--out",
              os.path.join(folder, "diagnose-csv"))
from_csv = re.findall(r"^cause: (\w+) = (\S+) \+- (\S+)", csv.stdout, re.M)
check([n for n, *_ in from_csv] == [n for n, *_ in reference] and all(
    abs(float(a) - float(b)) <= max(float(u), float(w)) for (_, a, u), (_, b, w) in zip(from_csv, reference)),
    f"signals.csv gives the causes of frames.log within their uncertainty: {from_csv} against {reference}")
packed = harness("diagnose", gz_csv, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-csv-gz"))
check(re.findall(r"^cause: (\w+) = (\S+) \+- (\S+)", packed.stdout, re.M) == from_csv,
      f"signals.csv.gz gives signals.csv's diagnosis: exit {packed.returncode}")
gz_bytes = open(gz_log, "rb").read()
for label, name, data, says in (
        ("cut off", "cut.log.gz", gz_bytes[:len(gz_bytes) // 2], "the compressed data ends early"),
        ("with a wrong check sum", "damaged.log.gz", gz_bytes[:-8] + bytes(b ^ 0xFF for b in gz_bytes[-8:-4]) +
         gz_bytes[-4:], "the compressed data is damaged: incorrect data check")):
    open(os.path.join(folder, name), "wb").write(data)
    refused = harness("diagnose", os.path.join(folder, name), "--plant", PLANT, "--out",
                      os.path.join(folder, "diagnose-" + name))
    check(refused.returncode == 2 and f"{name}: {says}" in refused.stderr,
          f"a compressed log {label} is refused saying so: exit {refused.returncode}: {refused.stderr.strip()[-300:]}")
check(re.search(r"period 0.001 s", open(os.path.join(folder, "diagnose-frames-log", "report.html")).read()) is not None,
      "frames.log of a 1 kHz run is read at a period of exactly 0.001 s")
with Browser() as browser:
    problems, charts = check_figures(browser, os.path.join(folder, "diagnose-frames-log", "report.html"))
check(not problems and charts == 7, f"the diagnosis page in Chromium: {charts} charts, {problems}")

# A rig's log: other kinds of frames among the rig's, on its interface.
lines = open(frames_log).read().splitlines(keepends=True)
stamp = lambda line: line[:line.index(")") + 1]
rig = []
for k, line in enumerate(lines):
    rig.append(line)
    if k in (1000, 2000, 3000):
        rig.append(f"{stamp(line)} vcan0 20000080#0000000000000000\n")  # an error frame: controller problem
    if k in (1500, 2500):
        rig.append(f"{stamp(line)} vcan0 100##1DEADBEEF\n")  # CAN FD on the rig's id
    if k in (1700, 2700):
        rig.append(f"{stamp(line)} vcan0 100#R\n")  # a remote request
rig_log = os.path.join(folder, "rig.log")
open(rig_log, "w").writelines(rig)
diagnosis = harness("diagnose", rig_log, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-rig"))
named = re.findall(r"^cause: (\w+) = (\S+)", diagnosis.stdout, re.M)
check(diagnosis.returncode == 0 and [n for n, _ in named] == [n for n, *_ in reference],
      f"a log with error, remote and CAN FD frames is diagnosed alike: exit {diagnosis.returncode}, {named} "
      f"{diagnosis.stderr.strip()[-300:]}")
check("frame log (candump log): interface vcan0; skipped 3 error, 2 remote, 2 CAN FD frames and 0 of other "
      "interfaces" in diagnosis.stdout, "the terminal counts the frames skipped")
if diagnosis.returncode == 0:
    skipped = json.load(open(os.path.join(folder, "diagnose-rig", "diagnosis.json")))["frame_log"]["skipped"]
    check(skipped == {"error_frames": 3, "remote_frames": 2, "fd_frames": 2, "other_interface_frames": 0},
          f"diagnosis.json counts them: {skipped}")
# The same frames on a second interface too (a rig with two buses logged by one candump).
two = []
for line in rig:
    two.append(line)
    if " 100#" in line or " 110#" in line:
        two.append(line.replace(" vcan0 ", " vcan1 "))
two_log = os.path.join(folder, "two-interfaces.log")
open(two_log, "w").writelines(two)
refused = harness("diagnose", two_log, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-two"))
check(refused.returncode == 2 and re.search(r"two-interfaces.log:\d+: the rig's frames .* are on interfaces 'vcan0' and "
                                             r"'vcan1': choose one with --interface", refused.stderr) is not None,
      f"the rig's frames on two interfaces are refused naming both: exit {refused.returncode}: "
      f"{refused.stderr.strip()[-300:]}")
chosen = harness("diagnose", two_log, "--interface", "vcan0", "--plant", PLANT, "--out",
                 os.path.join(folder, "diagnose-vcan0"))
named = re.findall(r"^cause: (\w+) = (\S+)", chosen.stdout, re.M)
others = sum(1 for line in two if " vcan1 " in line)
check(chosen.returncode == 0 and [n for n, _ in named] == [n for n, *_ in reference] and
      f"and {others} of other interfaces" in chosen.stdout,
      f"--interface vcan0 reads the one, counting the {others} frames of the other: exit {chosen.returncode}, {named}")
missing = harness("diagnose", two_log, "--interface", "can7", "--plant", PLANT, "--out",
                  os.path.join(folder, "diagnose-can7"))
check(missing.returncode == 2 and "no Sensor frame on interface 'can7' (--interface)" in missing.stderr,
      f"an interface without the rig's frames is refused: exit {missing.returncode}")

refused = harness("diagnose", blf, "--plant", PLANT, "--out", os.path.join(folder, "diagnose-blf"))
check(refused.returncode == 2 and "Vector BLF" in refused.stderr and "can.logconvert" in refused.stderr,
      f"a BLF file is refused by name, with the conversion: exit {refused.returncode}: {refused.stderr.strip()[-300:]}")
replayed = harness("replay", blf, "--inproc", "--controller", CONTROLLER, "--out", os.path.join(folder, "replay-blf"))
check(replayed.returncode == 2 and "Vector BLF" in replayed.stderr, f"replay refuses it too: exit {replayed.returncode}")
sys.exit(0 if ok else 1)
