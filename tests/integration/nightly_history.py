#!/usr/bin/python3
"""pta-harness nightly --history DIR over three nights: each night's summaries kept in DIR, every check plotted over
the nights in the index, and a metric that moves beyond its own spread while it still passes flagged as drift.

The library here is two scenarios in process: paper_fig7, and fault_leak whose leak grows on the third night (2e-10
-> 2.6e-10 m^3/(s Pa)): its integrator_mean moves from 31 to about 40 Pa, still inside its range [15, 60] Pa. Lockstep
runs repeat exactly, so every other check stays on its spread of zero and must not be flagged."""
import os
import re
import subprocess
import sys
import tempfile

from rig_processes import BUILD, SOURCE, fail

HARNESS = os.path.join(BUILD, "bin", "pta-harness")
work = tempfile.mkdtemp(prefix="pta-history-")
library, history = os.path.join(work, "scenarios"), os.path.join(work, "history")
os.makedirs(library)


def write_library(leak):
    for name, edit in (("paper_fig7", lambda text: text),
                       ("fault_leak", lambda text: text.replace("leak_conductance: 2.0e-10", f"leak_conductance: {leak}"))):
        text = open(os.path.join(SOURCE, "scenarios", name + ".yaml")).read()
        text = re.sub(r"^(plant|controller): ", lambda m: f"{m[1]}: {SOURCE}/scenarios/", text, flags=re.M)
        text = re.sub(r"^target: .*\n", "", text, flags=re.M) + "target: inproc\n"
        open(os.path.join(library, name + ".yaml"), "w").write(edit(text))


for night, leak in enumerate(["2.0e-10", "2.0e-10", "2.6e-10"], start=1):
    write_library(leak)
    run = subprocess.run([HARNESS, "nightly", "--scenarios", library, "--out", os.path.join(work, f"night{night}"),
                          "--history", history], capture_output=True, text=True, timeout=120)
    if run.returncode != 0:
        fail(f"night {night}: exit {run.returncode}: {run.stderr[-800:]}")
nights = sorted(os.listdir(history))
if len(nights) != 3 or any(sorted(os.listdir(os.path.join(history, n))) != ["fault_leak.json", "paper_fig7.json"]
                           for n in nights):
    fail(f"the history keeps {nights}: {[os.listdir(os.path.join(history, n)) for n in nights]}")
drifts = [line.split("] ")[-1] for line in run.stderr.splitlines() if "drift:" in line]
print("\n".join(drifts))
if len(drifts) != 1 or "fault_leak: move 1: integrator_mean: drift:" not in drifts[0]:
    fail(f"the third night flags {drifts}, not fault_leak's integrator_mean alone")
index = open(os.path.join(work, "night3", "index.html")).read()
plotted = re.findall(r'data-title="([^"]*)"', index.split("<h2>History")[-1])
if "History: 1 of" not in index or "move 1: integrator_mean" not in plotted or "move 4: overshoot" not in plotted:
    fail(f"the index does not plot the checks over the nights with the drift flagged: {plotted[:6]}")
first = subprocess.run([HARNESS, "nightly", "--scenarios", library, "--out", os.path.join(work, "night0"),
                        "--history", os.path.join(work, "fresh")], capture_output=True, text=True, timeout=120)
if "drift:" in first.stderr:
    fail("a first night, with no spread to judge by, flagged a drift")
print(f"PASSED: {len(plotted)} checks plotted over 3 nights, one drift flagged")
