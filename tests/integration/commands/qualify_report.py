#!/usr/bin/python3
"""pta-harness qualify on the library's geometry file: a table row per geometry on the terminal, in
qualification.csv and in the HTML report, the plots inline with their data in envelope.csv (each geometry's travel
samples in order, the first its peak force), and the report rendered by headless Chromium.

usage: qualify_report.py WORK_DIR"""
import csv
import os
import subprocess
import sys

from browser import Browser, check_figures

BUILD, SOURCE, WORK = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"], sys.argv[1]
out = os.path.join(WORK, "qualify")
run = subprocess.run([f"{BUILD}/bin/pta-harness", "qualify", f"{SOURCE}/scenarios/qualify/geometries.yaml", "--out", out],
                     capture_output=True, text=True, timeout=120)
print(run.stdout.strip())
ok = run.returncode == 0
names = ["200x200", "300x200", "200x400", "2x200x200"]
rows = list(csv.DictReader(open(os.path.join(out, "qualification.csv")))) if ok else []
ok &= [r["geometry"] for r in rows] == names
ok &= all(float(r["shortest_inflation_s"]) > 0 and float(r["shortest_deflation_s"]) > 0 for r in rows)
envelope_csv = os.path.join(out, "envelope.csv")
envelope = list(csv.DictReader(open(envelope_csv))) if ok and os.path.exists(envelope_csv) else []
for r in rows:
    points = [p for p in envelope if p["geometry"] == r["geometry"]]
    travel = [float(p["z_m"]) for p in points]
    ok &= len(points) == 41 and travel == sorted(travel) and travel[-1] <= float(r["travel_limit_m"])
    ok &= bool(points) and float(points[0]["F_N"]) == float(r["peak_force_N"])
ok &= len(envelope) == 41 * len(rows)
html = open(os.path.join(out, "report.html")).read() if ok else ""
ok &= all(f"<tr><td>{name}</td>" in html for name in names) and '<div class="figure">' in html
ok &= all(name in run.stdout for name in names)
problems = ["not run"]
if ok:
    with Browser() as browser:
        problems, _ = check_figures(browser, os.path.join(out, "report.html"))
ok &= not problems
print("PASSED" if ok else f"FAILED: exit {run.returncode}\n{run.stderr}\nin Chromium: {problems}")
sys.exit(0 if ok else 1)
