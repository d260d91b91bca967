#!/usr/bin/python3
"""pta-harness replay (issue 16): paper_fig7's frames.log fed back in lockstep. The same controller build reports no
difference in any of the 10000 valve commands (as a process and in process); pta-controller-wrong-sign reports the
first divergence (time, sensor frame, both commands), exit 1, with a report and replay.csv; a file that is not a
candump log is refused, exit 2, naming the line; a log covering part of its run (half of it, or 1 of its valve
commands) and a tolerance of nan are refused, exit 2."""
import csv
import os
import re
import subprocess
import sys

from browser import Browser, check_figures
from rig_processes import BUILD, SOURCE, fail

work = os.path.join(sys.argv[1], "log-replay")
harness = os.path.join(BUILD, "bin/pta-harness")
run = subprocess.run([harness, "run", os.path.join(SOURCE, "scenarios/paper_fig7.yaml"), "--out", work],
                     capture_output=True, text=True, timeout=120)
if run.returncode != 0:
    fail(f"paper_fig7 exited with {run.returncode}:\n{run.stderr}")
log = os.path.join(work, "frames.log")


def replay(*args, expect):
    result = subprocess.run([harness, "replay", log, *args], capture_output=True, text=True, timeout=120)
    if result.returncode != expect:
        fail(f"replay {' '.join(args)}: exit {result.returncode}, {expect} expected:\n{result.stdout}{result.stderr}")
    print(result.stdout.strip())
    return result.stdout


for args in ([], ["--inproc", "--out", os.path.join(work, "replay-inproc")]):
    same = replay(*args, expect=0)
    if "no difference in 10000 valve commands (of 10000 sensor frames)" not in same:
        fail(f"the same controller: {same}")
wrong = replay("--controller-build", os.path.join(BUILD, "bin/pta-controller-wrong-sign"), "--out",
               os.path.join(work, "replay-wrong"), expect=1)
first = re.search(r"first divergence at t = ([0-9.]+) s \(sensor frame (\d+), counter (\d+)\): recorded v = (\S+), "
                  r"replayed v = (\S+); (\d+) of (\d+) valve commands differ", wrong)
if first is None:
    fail(f"no first divergence reported: {wrong}")
rows = list(csv.DictReader(open(os.path.join(work, "replay-wrong", "replay.csv"))))
if len(rows) != 10000:
    fail(f"replay.csv has {len(rows)} rows, 10000 expected")
row = rows[int(first[2]) - 1]
if float(row["v_recorded"]) == float(row["v_replayed"]) or abs(float(row["v_recorded"]) - float(first[4])) > 1e-6:
    fail(f"replay.csv's row of the first divergence disagrees: {row}")
if any(float(r["v_recorded"]) != float(r["v_replayed"]) for r in rows[:int(first[2]) - 1]):
    fail("a difference before the reported first divergence")
html = open(os.path.join(work, "replay-wrong", "report.html")).read()
if "First differences" not in html or '<div class="figure">' not in html:
    fail("the replay report has no table of differences or no plot")
with Browser() as browser:
    problems, _ = check_figures(browser, os.path.join(work, "replay-wrong", "report.html"))
if problems:
    fail(f"the replay report in Chromium: {problems}")

bad = os.path.join(work, "not-a-log.txt")
with open(bad, "w") as out:
    out.write("(0.001000) vcan0 100#5146009246000108\nthis is not a frame\n")
result = subprocess.run([harness, "replay", bad, "--controller", os.path.join(SOURCE, "scenarios/controllers/paper.yaml")],
                        capture_output=True, text=True, timeout=60)
if result.returncode != 2 or "not-a-log.txt:2: not a candump log line" not in result.stderr:
    fail(f"a malformed log: exit {result.returncode}: {result.stderr}")
print("a malformed log is refused naming its line, exit 2")

# A replay judges the whole run or nothing: a log cut to its first half, or one holding 1 of its 10000 valve
# commands, is refused beside the run's summary.json (exit 2, naming what it lacks); so is a tolerance of nan.
lines = open(log).read().splitlines(keepends=True)
for name, kept, pattern in [
        ("half", lines[:len(lines) // 2], r"sensor frames, 50 % of the 10000 periods its run recorded"),
        ("one-command", [line for k, line in enumerate(lines) if " 110#" not in line or k < 20],
         r"valve commands answer [0-9] of the 10000 sensor frames the controller was there for"),
]:
    folder = os.path.join(work, "cut-" + name)
    os.makedirs(folder, exist_ok=True)
    open(os.path.join(folder, "frames.log"), "w").writelines(kept)
    open(os.path.join(folder, "summary.json"), "w").write(open(os.path.join(work, "summary.json")).read())
    result = subprocess.run([harness, "replay", os.path.join(folder, "frames.log"), "--inproc"], capture_output=True,
                            text=True, timeout=60)
    if result.returncode != 2 or not re.search(pattern, result.stderr):
        fail(f"a replay of {name} of its run: exit {result.returncode}: {result.stderr[-400:]}")
    print(f"a log holding {name} of its run is refused: {result.stderr.strip().splitlines()[-1][-160:]}")
result = subprocess.run([harness, "replay", log, "--inproc", "--tolerance", "nan", "--out", os.path.join(work, "nan")],
                        capture_output=True, text=True, timeout=60)
if result.returncode != 2 or "'nan' is not a finite number" not in result.stderr:
    fail(f"--tolerance nan: exit {result.returncode}: {result.stderr[-300:]}")
print("--tolerance nan is refused, exit 2")
