#!/usr/bin/python3
"""can-utils' log2asc reads frames.log as a candump log (issue 16): one run of paper_fig7 in lockstep, converted to a
Vector ASC file. Time stamps that are not absolute epoch times (the run's start time plus the emulated time, as
candump -l writes them) made log2asc start a new header block on every frame and shift the times by a second."""
import os
import re
import subprocess
import sys

from rig_processes import BUILD, SOURCE, fail

out = os.path.join(sys.argv[1], "log2asc")
run = subprocess.run([os.path.join(BUILD, "bin/pta-harness"), "run", os.path.join(SOURCE, "scenarios/paper_fig7.yaml"),
                      "--out", out], capture_output=True, text=True, timeout=120)
if run.returncode != 0:
    fail(f"pta-harness run exited with {run.returncode}:\n{run.stderr}")
log = os.path.join(out, "frames.log")
asc = os.path.join(out, "frames.asc")
converted = subprocess.run(["log2asc", "-I", log, "-O", asc, "vcan0"], capture_output=True, text=True, timeout=60)
if converted.returncode != 0:
    fail(f"log2asc exited with {converted.returncode}: {converted.stderr}")
frames = sum(1 for _ in open(log))
text = open(asc).read()
headers = text.count("\ndate ") + text.startswith("date ")
times = [float(m[1]) for m in re.finditer(r"^\s+(\d+\.\d+) 1\s", text, re.M)]
print(f"log2asc: {len(times)} of {frames} frames, {headers} header, times {times[0]:.6f} to {times[-1]:.6f} s")
if headers != 1:
    fail(f"log2asc wrote {headers} headers (one expected)")
if len(times) != frames:
    fail(f"log2asc converted {len(times)} of {frames} frames")
if times[0] != 0.0 or abs(times[-1] - 9.999) > 1e-6:
    fail(f"times run from {times[0]} to {times[-1]} s; 0 to 9.999 s expected (10 s at 1 kHz, from the first frame)")
