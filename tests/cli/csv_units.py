"""Every CSV the harness writes starts with its header, which names the SI unit of each column (docs/conventions.md,
"CSV columns").

csv_units.py PTA_HARNESS SOURCE FOLDER: a run (signals.csv), its log replayed (replay.csv), a diagnosis (replay.csv,
evidence.csv), a simulation, a sampled grid and a qualification; each header name must end in a unit of the list or
be one of the documented dimensionless names. The grid is then fitted, and the recording read back by diagnose, so
the readers take the names the writers write.
"""
import glob
import os
import re
import subprocess
import sys

harness, source, folder = sys.argv[1:4]
os.makedirs(folder, exist_ok=True)
UNITS = ("s", "m", "Pa", "N", "m3", "kg_per_s", "m_per_s", "Pa_per_s")
DIMENSIONLESS = {"v", "v_recorded", "v_replayed", "v_difference", "saturated", "watchdog", "sensor_counter",
                 "chambers", "geometry"}
PLANT = f"{source}/scenarios/plants/pta200.yaml"


def run(*args):
    result = subprocess.run([harness, *args], capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"FAILED: pta-harness {' '.join(args)} exited {result.returncode}: {result.stderr[-800:]}")


run("run", f"{source}/scenarios/diagnosis/excitation.yaml", "--inproc", "--out", f"{folder}/run")
run("replay", f"{folder}/run/frames.log", "--inproc", "--out", f"{folder}/replay")
run("diagnose", f"{folder}/run/signals.csv", "--plant", PLANT, "--out", f"{folder}/diagnose")
run("simulate", PLANT, "--valve", f"{source}/scenarios/valve/step.csv", "--out", f"{folder}/simulate.csv")
run("sample-map", PLANT, "--z", "0.012,0.05,6", "--p", "15000,80000,5", "--out", f"{folder}/grid.csv")
run("fit-maps", f"{folder}/grid.csv", "--force-degrees", "2,1", "--volume-degrees", "1,1")
run("qualify", f"{source}/scenarios/qualify/geometries.yaml", "--out", f"{folder}/qualify")

files = sorted(glob.glob(f"{folder}/**/*.csv", recursive=True))
expected = {"run/signals.csv", "replay/replay.csv", "diagnose/replay.csv", "diagnose/evidence.csv", "simulate.csv",
            "grid.csv", "qualify/qualification.csv"}
missing = expected - {os.path.relpath(f, folder) for f in files}
if missing:
    sys.exit(f"FAILED: not written: {sorted(missing)}")
failures = []
for path in files:
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")  # the first line, where csv readers and pandas take it
    for name in header:
        if name not in DIMENSIONLESS and not any(re.fullmatch(rf"[A-Za-z0-9_]+_{unit}", name) for unit in UNITS):
            failures.append(f"{os.path.relpath(path, folder)}: column '{name}' names no unit")
    print(f"{os.path.relpath(path, folder)}: {len(header)} columns")
if failures:
    sys.exit("FAILED:\n" + "\n".join(failures))
print("PASSED")
