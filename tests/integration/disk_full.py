#!/usr/bin/python3
"""A full disk (issue 15: frames.log was cut short without a word, only "signals.csv: writing failed"). Runs as root in
a mount namespace of its own (`unshare -m`, tests/integration/CMakeLists.txt) with small tmpfs output folders:
- one too small for the run: refused before anything starts (exit 2, the folder and the room it needs named);
- one the disk fills during the run: the run stops, the error names frames.log and the reason, what was recorded
  until then stays in it, exit 2, and no process of the run is left.
"""
import os
import re
import subprocess
import sys
import tempfile
import threading
import time

from rig_processes import BUILD, SOURCE, fail

HARNESS = os.path.join(BUILD, "bin", "pta-harness")
SCENARIO = os.path.join(SOURCE, "scenarios", "paper_fig7.yaml")


def small_folder(size):
    folder = tempfile.mkdtemp(prefix="pta-disk-")
    subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "none", folder], check=True)
    return folder


def run(out):
    return subprocess.run([HARNESS, "run", SCENARIO, "--out", os.path.join(out, "run")], capture_output=True,
                          text=True, timeout=120)


def run_processes(out):
    """Pids of the run's processes still alive: their command line names its folder or its bus's port (other tests
    run their own pta-bus, emulator and controller meanwhile)."""
    port_file = os.path.join(out, "run", "bus.port")
    port = open(port_file).read().strip() if os.path.exists(port_file) else None
    found = []
    for entry in os.listdir("/proc"):
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                command = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if "/bin/pta-" in command and (out in command or (port and f":{port}/" in command)):
            found.append(entry)
    return found


if os.geteuid() != 0:
    sys.exit("FAILED: needs root (to mount the small output folders); run through unshare -m as root")

# Too small: refused before the run.
tiny = small_folder("2m")
refused = run(tiny)
print(f"2 MB folder: exit {refused.returncode}: {refused.stderr.strip().splitlines()[-1] if refused.stderr else ''}")
if refused.returncode != 2 or "MB free, the run needs about" not in refused.stderr:
    fail("a folder without room for the run was not refused before it: " + refused.stderr[-500:])
if any(os.path.exists(os.path.join(tiny, "run", name)) for name in ("frames.log", "frames.log.partial")):
    fail("the run started in a folder without room for it")

# Room for the run, then filled while it records.
folder = small_folder("12m")
# A recording is FILE.partial until it is complete; one the disk cut short stays so, with what it holds.
frames = os.path.join(folder, "run", "frames.log.partial")
filled = threading.Event()


def fill():
    deadline = time.monotonic() + 30
    while not os.path.exists(frames) or os.path.getsize(frames) == 0:
        if time.monotonic() > deadline:
            return
        time.sleep(0.005)
    with open(os.path.join(folder, "filler"), "wb") as filler:
        try:
            while True:
                filler.write(b"\0" * 65536)
                filler.flush()
        except OSError:
            filled.set()


threading.Thread(target=fill, daemon=True).start()
full = run(folder)
time.sleep(1.0)
left = run_processes(folder)
size = os.path.getsize(frames) if os.path.exists(frames) else 0
print(f"disk filled during the run: exit {full.returncode}; frames.log.partial kept {size} bytes; processes left {left}")
print("\n".join(full.stderr.strip().splitlines()[-4:]))
if not filled.is_set():
    fail("the test did not fill the disk")
if full.returncode != 2:
    fail(f"exit {full.returncode}, not 2: {full.stderr[-800:]}")
# frames.log and signals.csv are both written as the run goes: whichever the disk refuses first is named.
if not re.search(r"(frames\.log|signals\.csv): writing failed: No space left on device", full.stderr):
    fail("the error does not name the file and the full disk: " + full.stderr[-800:])
if size == 0:
    fail("nothing recorded before the disk filled was kept")
if os.path.exists(os.path.join(folder, "run", "frames.log")):
    fail("a frames.log cut short by the full disk is named as if complete")
if left:
    fail(f"processes of the run left after it: {left}")
print("PASSED")
