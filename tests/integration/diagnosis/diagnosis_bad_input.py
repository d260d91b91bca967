#!/usr/bin/python3
"""`pta-harness diagnose` refuses what it cannot use, with a message naming the file, the sample or line and the
rule, a non-zero exit and no crash: a missing column, a value that is not a number, time not increasing, a gap of more
than 50 periods or gaps of more than 5 % of the samples, under 2 s, a recording outside the plant's maps, a candidate the recording does not excite, an unknown candidate, a plant
file whose effects section names no effect; values the plant cannot have (one z sample of 1e200, a spike of 0.199 m
inside the travel allowance, a pressure step of 20 kPa in one period, a pressure below vacuum or above the supply), time in milliseconds, a valve command that
never moves while the travel does (in a CSV, and a candump log without ValveCommand frames), a candump log missing
exactly 256 sensor frames (the 8-bit counter wraps over the gap); a scenario, plant or controller file given as the
recording (named as such, with what to run instead). Each bad file is derived from one good recording.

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
Z, P = columns.index("z_m"), columns.index("p_rel_Pa")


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
    ("a gap of 51 periods", write("gap", header, rows[:3000] + rows[3051:]), [],
     r"gap.csv: sample 3001 \(t = 3.052 s\): a step of 0.052 s where the recording's period is 0.001 s: 51 samples "
     r"are missing, a gap longer than the 50 periods"),
    ("gaps of more than 5 % in all", write("gaps", header, [r for k, r in enumerate(rows) if not 100 <= k % 500 < 145]),
     [], r"gaps.csv: 720 of 8000 samples are missing in gaps, more than the 5 % a recording may drop"),
    ("under 2 s", write("short", header, rows[:1500]), [], r"short.csv: 1.499 s recorded; the analysis needs at least 2 s"),
    ("outside the maps", write("outside", header, [edit(r, columns.index("p_rel_Pa"), "5000") for r in rows]), [],
     r"outside.csv: sample 1 \(t = 0.001 s\): 8000 of 8000 samples lie outside the plant's maps"),
    ("not excited", write("never-filling", header, [edit(r, V, str(min(float(r.split(",")[V]), 0.0))) for r in rows]),
     ["--candidates", "supply_droop"], r"never-filling.csv: supply_droop is not excited: .* it needs filling at large"),
    ("unknown candidate", f"{out}/run/signals.csv", ["--candidates", "coulomb_friction,stiction"],
     r"--candidates: unknown effect 'stiction' \(known: coulomb_friction, stribeck_friction, "),
]
cases += [
    ("one z sample of 1e200", write("huge-z", header, rows[:4000] + [edit(rows[4000], Z, "1e200")] + rows[4001:]), [],
     r"huge-z.csv: sample 4001 \(t = 4.001 s\): z = 1e\+200 m lies further outside the maps' travel"),
    ("a spike of 0.199 m", write("spike", header, rows[:4000] + [edit(rows[4000], Z, "0.199")] + rows[4001:]), [],
     r"spike.csv: sample 4001 \(t = 4.001 s\): z = 0.199 m lies further outside the maps' travel"),
    ("a spike inside the travel allowance", write("jump", header, rows[:4000] + [edit(rows[4000], Z, "0.06")] + rows[4001:]),
     [], r"jump.csv: sample 4001 \(t = 4.001 s\): z jumps by 0.03\d* m in one period: .* m/s, beyond the 2 m/s"),
    ("a pressure spike inside the supply's range", write("p-jump", header, rows[:4000] +
     [edit(rows[4000], P, repr(float(rows[4000].split(",")[P]) + 2e4))] + rows[4001:]), [],
     r"p-jump.csv: sample 4001 \(t = 4.001 s\): p_rel jumps by \d+ Pa in one period, beyond the [\d.]+ Pa that 4 times"),
    ("a pressure below vacuum", write("vacuum", header, rows[:10] + [edit(rows[10], P, "-2e5")] + rows[11:]), [],
     r"vacuum.csv: sample 11 \(t = 0.011 s\): p_rel = -200000 Pa lies below vacuum"),
    ("a pressure above the supply", write("above", header, rows[:10] + [edit(rows[10], P, "5e6")] + rows[11:]), [],
     r"above.csv: sample 11 \(t = 0.011 s\): p_rel = 5e\+06 Pa lies above what the supply"),
    ("time in milliseconds", write("ms", header, [edit(r, T, repr(float(r.split(",")[T]) * 1000)) for r in rows]), [],
     r"ms.csv: sample 2 \(t = 2 s\): the time column's period is 1 s, not plausibly seconds"),
    ("a valve command that never moves", write("still-valve", header, [edit(r, V, "0") for r in rows]), [],
     r"still-valve.csv: sample \d+ .*: the valve command is 0 in every sample while z moves by [0-9.]+ mm"),
]
log = open(f"{out}/run/frames.log").read().splitlines(keepends=True)
open(f"{out}/no-valve.log", "w").writelines(line for line in log if " 110#" not in line)
cases.append(("a candump log without ValveCommand frames", f"{out}/no-valve.log", [],
              r"no-valve.log: sample \d+ .*: the valve command is 0 in every sample while z moves"))
sensor_lines = [k for k, line in enumerate(log) if " 100#" in line]
open(f"{out}/wrapped.log", "w").writelines(log[:sensor_lines[3000]] + log[sensor_lines[3256]:])
cases.append(("a candump log missing 256 sensor frames", f"{out}/wrapped.log", [],
              r"wrapped.log:\d+: the Sensor frames' time stamps step by 0.257 s where the period is 0.00(1|09999) s: about 256 "
              r"frames are missing"))
bad_plant = f"{out}/bad-effects.yaml"
open(bad_plant, "w").write(open(PLANT).read() + "effects:\n  drop_probability: 0.1\n")
cases.append(("a fault in a plant file", f"{out}/run/signals.csv", ["--plant", bad_plant],
              r"bad-effects.yaml: effects.drop_probability: is a test-mode fault, not a property of the rig"))
# The project's own YAML files given as the recording: which file it is and what to do instead.
cases += [
    ("a scenario file", f"{SOURCE}/scenarios/paper_fig7.yaml", [],
     r"paper_fig7.yaml: this is a scenario file, not a recording: run it first \(pta-harness run "),
    ("a plant file", PLANT, [], r"pta200.yaml: this is a plant file, not a recording: give it as --plant"),
    ("a controller file", f"{SOURCE}/scenarios/controllers/paper.yaml", [],
     r"paper.yaml: this is a controller file, not a recording: run a scenario with it"),
]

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
