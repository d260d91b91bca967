#!/usr/bin/python3
"""`pta-harness diagnose` refuses what it cannot use, with a message naming the file, the sample or line and the
rule, a non-zero exit and no crash: a missing column, a value that is not a number, time not increasing, a gap, under
2 s, a recording outside the plant's maps, a candidate the recording does not excite, an unknown candidate, a plant
file whose effects section names no effect. Each bad file is derived from one good recording.

usage: diagnosis_bad_input.py OUT"""
import os
import re
import subprocess
import sys

BUILD, SOURCE = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"]
HARNESS = f"{BUILD}/bin/pta-harness"
PLANT = f"{SOURCE}/scenarios/plants/pta200.yaml"
out = sys.argv[1]
os.makedirs(out, exist_ok=True)

scenario = open(f"{SOURCE}/scenarios/diagnosis/excitation.yaml").read()
scenario = scenario.replace("../", f"{SOURCE}/scenarios/").replace("duration: 30.0", "duration: 8.0")
open(f"{out}/scenario.yaml", "w").write(re.sub(r"  - \{at: ([89]|1[0-9]|2[0-9])\..*\n", "", scenario))
subprocess.run([HARNESS, "run", "--inproc", f"{out}/scenario.yaml", "--out", f"{out}/run"], check=True,
               capture_output=True)
header, *rows = open(f"{out}/run/signals.csv").read().splitlines()
columns = header.split(",")
T, V = columns.index("t_s"), columns.index("v")


def write(name, header_line, body):
    path = f"{out}/{name}.csv"
    open(path, "w").write("\n".join([header_line] + body) + "\n")
    return path


def edit(row, column, text):
    cells = row.split(",")
    cells[column] = text
    return ",".join(cells)


cases = [
    ("missing column", write("no-v", header.replace(",v,", ",valve,"), rows), [],
     r"no-v.csv: no column 'v'"),
    ("not a number", write("nan", header, rows[:100] + [edit(rows[100], V, "nan")] + rows[101:]), [],
     r"nan.csv:102: column 'v': 'nan' is not a finite number"),
    ("time not increasing", write("backwards", header, rows[:500] + [edit(rows[500], T, "0.2")] + rows[501:]), [],
     r"backwards.csv: sample 501 \(t = 0.2 s\): t does not increase"),
    ("a gap", write("gap", header, rows[:3000] + rows[3050:]), [],
     r"gap.csv: sample 3001 \(t = 3.051 s\): a step of 0.051 s where the recording's period is 0.001 s"),
    ("under 2 s", write("short", header, rows[:1500]), [], r"short.csv: 1.499 s recorded; the analysis needs at least 2 s"),
    ("outside the maps", write("outside", header, [edit(r, columns.index("p_rel_Pa"), "5000") for r in rows]), [],
     r"outside.csv: sample 1 \(t = 0.001 s\): 8000 of 8000 samples lie outside the plant's maps"),
    ("not excited", write("never-filling", header, [edit(r, V, str(min(float(r.split(",")[V]), 0.0))) for r in rows]),
     ["--candidates", "supply_droop"], r"never-filling.csv: supply_droop is not excited: .* it needs filling at large"),
    ("unknown candidate", f"{out}/run/signals.csv", ["--candidates", "coulomb_friction,stiction"],
     r"--candidates: unknown effect 'stiction' \(known: heat_time_constant, coulomb_friction, "),
]
bad_plant = f"{out}/bad-effects.yaml"
open(bad_plant, "w").write(open(PLANT).read() + "effects:\n  drop_probability: 0.1\n")
cases.append(("a fault in a plant file", f"{out}/run/signals.csv", ["--plant", bad_plant],
              r"bad-effects.yaml: effects.drop_probability: is a test-mode fault, not a property of the rig"))

failures = 0
for what, recording, extra, pattern in cases:
    plant = [] if "--plant" in extra else ["--plant", PLANT]
    run = subprocess.run([HARNESS, "diagnose", recording, *plant, *extra, "--out", f"{out}/diagnosis"],
                         capture_output=True, text=True, timeout=300)
    ok = run.returncode == 2 and re.search(pattern, run.stderr)
    print(f"{what}: exit {run.returncode}: {run.stderr.strip().splitlines()[-1] if run.stderr.strip() else ''}")
    if not ok:
        failures += 1
        print(f"FAILED: expected exit 2 and stderr matching {pattern!r}")
sys.exit(1 if failures else 0)
