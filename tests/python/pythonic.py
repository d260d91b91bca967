#!/usr/bin/python3
"""`import pta` as a Python user expects it (issue 36): path-like arguments, FileNotFoundError for a missing file and
ValueError for a bad one, log levels checked, a repr, package metadata, compress=True giving the plain run's signals,
and Ctrl-C stopping a run in order: the run's folder ends as an interrupted run's does (summary.json: verdict
"interrupted", before the scenario's end) and the caller gets KeyboardInterrupt."""
import importlib.metadata
import json
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time

import pta

BUILD, SOURCE = pathlib.Path(os.environ["PTA_BUILD"]), pathlib.Path(os.environ["PTA_SOURCE"])
work = pathlib.Path(tempfile.mkdtemp(prefix="pta-pythonic-"))


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


def raises(kind, call, says):
    try:
        call()
    except kind as error:
        if says not in str(error):
            fail(f"{kind.__name__} without {says!r}: {error}")
        return
    except Exception as error:  # noqa: BLE001: the wrong kind is the failure reported
        fail(f"{type(error).__name__} ({error}), {kind.__name__} expected")
    fail(f"no {kind.__name__}")


fig7 = SOURCE / "scenarios/paper_fig7.yaml"
plant = pta.load_plant(SOURCE / "scenarios/plants/pta200.yaml")
if not re.fullmatch(r"<pta\.Plant mass 10 kg, .* maps z \[0\.012, 0\.05\] m x p_rel \[15000, 80000\] Pa>",
                    repr(plant)):
    fail(f"repr: {plant!r}")
if pta.load_controller(SOURCE / "scenarios/controllers/paper.yaml")["control_period_s"] != 0.001:
    fail("load_controller of a pathlib.Path")
if pta.load_scenario(fig7)["name"] != "paper_fig7":
    fail("load_scenario of a pathlib.Path")
run_a = pta.run(fig7, inproc=True, out=work / "a")
run_b = pta.run(str(fig7), inproc=True, out=str(work / "b"), compress=True)
if run_a["verdict"] != "pass" or pta.compare(work / "a", work / "b", out=work / "compare")["worse"]:
    fail("run and compare on pathlib.Path arguments")
if not (work / "b/signals.csv.gz").exists() or any((run_a["signals"][k] != run_b["signals"][k]).any()
                                                    for k in run_a["signals"]):
    fail("pta.run(compress=True): no signals.csv.gz, or its signals differ from the plain run's")

missing = work / "no-such.yaml"
for call in (lambda: pta.load_plant(missing), lambda: pta.load_scenario(missing), lambda: pta.run(missing),
             lambda: pta.diagnose(missing, plant=SOURCE / "scenarios/plants/pta200.yaml"),
             lambda: pta.compare(missing, work / "a")):
    raises(FileNotFoundError, call, str(missing))
raises(ValueError, lambda: pta.load_plant(SOURCE / "tests/cli/bad-plant.yaml"), "load.mass: must lie in")
raises(ValueError, lambda: pta.set_log_level("loud"), "'loud' is not a level")
pta.set_log_level("warn")

if importlib.metadata.version("pta") != pta.__version__:
    fail(f"importlib.metadata says {importlib.metadata.version('pta')}, pta.__version__ {pta.__version__}")

# Ctrl-C during a run of 300 s of emulated time (processes, lockstep: about 30 s of wall time), sent once it records.
long_fig7 = work / "paper_fig7_300s.yaml"
long_fig7.write_text(re.sub(r"(?m)^duration: .*$", "duration: 300.0", fig7.read_text())
                     .replace("plant: plants/", f"plant: {SOURCE}/scenarios/plants/")
                     .replace("controller: controllers/", f"controller: {SOURCE}/scenarios/controllers/"))
out = work / "interrupted"
child = subprocess.Popen([sys.executable, "-c", f"""
import pta, sys
try:
    pta.run({str(long_fig7)!r}, out={str(out)!r})
except KeyboardInterrupt as e:
    print("KeyboardInterrupt:", e)
    sys.exit(3)
print("the run ended without an interrupt")
"""], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=dict(os.environ, PTA_BIN_DIR=str(BUILD / "bin")))
while not (out / "frames.log.partial").exists() and child.poll() is None:
    time.sleep(0.05)
child.send_signal(signal.SIGINT)
stdout, stderr = child.communicate(timeout=120)
if child.returncode != 3 or f"the run so far is in {out}" not in stdout:
    fail(f"Ctrl-C during pta.run: exit {child.returncode}\n{stdout}\n{stderr[-2000:]}")
summary = json.load(open(out / "summary.json"))
if summary["verdict"] != "interrupted" or not summary["emulated_s"] < 300:
    fail(f"the interrupted run's folder: verdict {summary['verdict']}, {summary['emulated_s']} s emulated")
print(f"pythonic: path-likes, errors, levels, repr, metadata; Ctrl-C stopped the run at {summary['emulated_s']} s")
