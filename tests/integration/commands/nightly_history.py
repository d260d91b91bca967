#!/usr/bin/python3
"""pta-harness nightly --history DIR over three nights: each night's summaries kept in DIR, every check plotted over
the nights in the index, and a metric that moves beyond its own spread while it still passes flagged as drift.

The library here is two scenarios in process: paper_fig7, and fault_leak whose leak grows on the third night (2e-10
-> 2.6e-10 m^3/(s Pa)): its integrator_mean moves from 31 to about 40 Pa, still inside its range [15, 60] Pa. Lockstep
runs repeat exactly, so every other check stays on its spread of zero and must not be flagged."""
import json
import os
import re
import subprocess
import sys
import tempfile

from browser import Browser, check_figures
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
history_part = index.split("<h2>History")[-1]
figures = [json.loads(text) for text in
           re.findall(r'<div class="figure"><script type="application/json">(.*?)</script></div>', history_part)]
plotted = [f["panels"][0]["series"][0]["title"] for f in figures]
if "History: 1 of" not in index or "move 1: integrator_mean" not in plotted or "move 4: overshoot" not in plotted:
    fail(f"the index does not plot the checks over the nights with the drift flagged: {plotted[:6]}")
# Dates on the axis (each night's start, s since the epoch), the limit drawn in the values' unit, numbers rounded.
summaries = [json.load(open(os.path.join(history, n, "fault_leak.json"))) for n in nights]
integrator = figures[plotted.index("move 1: integrator_mean")]["panels"][0]
check = next(c for c in summaries[-1]["checks"] if c["name"] == "move 1: integrator_mean")
if not integrator["x_is_date"] or len(integrator["series"][0]["x"]) != len(summaries) or \
        any(abs(x - s["started_at"]) > 1 for x, s in zip(integrator["series"][0]["x"], summaries)):
    fail(f"the integrator's nights are not on a date axis at their start times: {integrator['series'][0]['x']}")
limits = sorted(value for _, _, value, _ in integrator["limits"])
if integrator["y_label"] != "Pa" or limits != [check["limit"]["at_least"], check["limit"]["at_most"]]:
    fail(f"the integrator's limit {check['limit']} Pa is not drawn in its unit: {integrator['y_label']} {limits}")
table = re.sub(r'<div class="figure">.*?</div>', "", history_part)
unrounded = re.findall(r"\d+\.\d{5,}|\d{6,}", table)
if unrounded:
    fail(f"the history table shows unrounded numbers: {unrounded[:5]}")
drift_row = next(row for row in table.split("<tr>") if "move 1: integrator_mean" in row)
if not re.search(r"drift: \d+(\.\d+)? Pa tonight, beyond \d+(\.\d+)? Pa \+- ", drift_row):
    fail(f"the drift is not written in rounded Pa: {drift_row}")
# A fourth night without fault_leak: its checks are marked as not run tonight, not shown with an old "tonight" value.
os.remove(os.path.join(library, "fault_leak.yaml"))
run = subprocess.run([HARNESS, "nightly", "--scenarios", library, "--out", os.path.join(work, "night4"),
                      "--history", history], capture_output=True, text=True, timeout=120)
rows = re.sub(r'<div class="figure">.*?</div>', "", open(os.path.join(work, "night4", "index.html")).read())
rows = rows.split("<h2>History")[-1].split("<tr>")
absent = [r for r in rows if "<td>fault_leak</td>" in r]
present = [r for r in rows if "<td>paper_fig7</td>" in r]
if run.returncode != 0 or not absent or not all("not run tonight (last 20" in r for r in absent) or \
        any("not run tonight" in r for r in present):
    fail(f"night 4 without fault_leak: exit {run.returncode}; {len(absent)} of its rows, marked: "
         f"{['not run tonight' in r for r in absent][:3]}; paper_fig7 marked: {any('not run tonight' in r for r in present)}")
with Browser() as browser:
    problems, charts = check_figures(browser, os.path.join(work, "night4", "index.html"))
if problems:
    fail(f"the history page in Chromium: {problems}")
first = subprocess.run([HARNESS, "nightly", "--scenarios", library, "--out", os.path.join(work, "night0"),
                        "--history", os.path.join(work, "fresh")], capture_output=True, text=True, timeout=120)
if "drift:" in first.stderr:
    fail("a first night, with no spread to judge by, flagged a drift")
print(f"PASSED: {len(plotted)} checks plotted over 3 nights on a date axis, one drift flagged, the limits drawn; "
      f"night 4 marks fault_leak's {len(absent)} checks not run; {charts} charts in Chromium")
