"""A harness interrupted or killed mid-run against the emulator (real processes) leaves nothing running.

interrupted_run.py CASE FOLDER, CASE one of:
  sigint    paper_fig7 (lockstep): SIGINT at about 1 s. Exit 130; no process of the run survives 1 s; summary.json,
            junit.xml and report.html say "interrupted"; frames.log's last valve command of the controller closes the
            valve, a sensor frame after it has the valve watchdog bit; the safe_state_within check passed.
  sigterm   fault_controller_killed (real time) before its kill at 1.5 s: the same for SIGTERM, in real time.
  sigkill   paper_fig7: SIGKILL of the harness. No process of the run survives 1 s (parent-death signals); no file
            claims to be complete: the recording stays frames.log.partial, there is no frames.log or summary.json.
"""
import json
import os
import signal
import subprocess
import sys
import time

from pta_wire import decode, frame_id

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.environ["PTA_SOURCE"]
SENSOR, VALVE = frame_id("Sensor"), frame_id("ValveCommand")


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def children_of(pid):
    """Pids whose parent is `pid` (from /proc)."""
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as stat:
                    fields = stat.read().rsplit(")", 1)[1].split()
                if int(fields[1]) == pid:
                    found.append(int(entry))
            except OSError:
                pass
    return found


def alive(pid):
    """Running (a zombie has ended: only its parent's wait is missing)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def frames(path):
    """(time, id, data) of every frame of a candump log."""
    out = []
    with open(path) as log:
        for line in log:
            stamp, _, frame = line.split()
            ident, data = frame.split("#")
            out.append((float(stamp.strip("()")), int(ident, 16), bytes.fromhex(data)))
    return out


def main():
    case, folder = sys.argv[1], sys.argv[2]
    scenario = {"sigint": "paper_fig7", "sigterm": "fault_controller_killed", "sigkill": "paper_fig7"}[case]
    sent = {"sigint": signal.SIGINT, "sigterm": signal.SIGTERM, "sigkill": signal.SIGKILL}[case]
    out = os.path.join(folder, "out")
    os.makedirs(folder, exist_ok=True)
    harness = subprocess.Popen([os.path.join(BUILD, "bin/pta-harness"), "run",
                                os.path.join(SOURCE, "scenarios", scenario + ".yaml"), "--out", out],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Mid-run: both children (emulator, controller) are up and the emulator's sensor frames are being recorded.
    deadline = time.monotonic() + 20
    run = []
    while len(run) < 2 and time.monotonic() < deadline:
        run = children_of(harness.pid)
        time.sleep(0.05)
    if len(run) < 2:
        fail(f"the run's processes did not start: {run}")
    if case == "sigterm":
        time.sleep(0.6)  # real time: before the scenario's own kill at 1.5 s
    else:  # lockstep runs 10 s in about 1 s: as soon as the recording shows the run going (flushed every 0.1 s)
        log = os.path.join(out, "frames.log.partial")
        while not (os.path.exists(log) and os.path.getsize(log) > 0) and time.monotonic() < deadline:
            time.sleep(0.01)
    harness.send_signal(sent)
    output, _ = harness.communicate(timeout=30)
    ended = time.monotonic()
    print(output)
    while any(alive(pid) for pid in run) and time.monotonic() < ended + 1.0:
        time.sleep(0.02)
    survivors = [pid for pid in run if alive(pid)]
    if survivors:
        for pid in survivors:
            os.kill(pid, signal.SIGKILL)
        fail(f"processes of the run still running 1 s after the harness ended: {survivors}")
    print(f"{len(run)} processes of the run ended within 1 s of the harness")
    if case == "sigkill":
        if harness.returncode != -signal.SIGKILL:
            fail(f"the harness ended with {harness.returncode}, not by SIGKILL")
        named = sorted(os.listdir(out))
        if "frames.log" in named or "summary.json" in named or "frames.log.partial" not in named:
            fail(f"a killed run's folder: {named}")
        print(f"the killed run's folder: {named}")
        return
    if harness.returncode != 130:
        fail(f"exit code {harness.returncode}; 130 expected for an interrupted run")
    summary = json.load(open(os.path.join(out, "summary.json")))
    if summary["verdict"] != "interrupted":
        fail(f"summary.json verdict {summary['verdict']!r}")
    safe = [c for c in summary["checks"] if c["name"] == "safe_state_within"]
    if not safe or not safe[0]["passed"]:
        fail(f"safe_state_within: {safe}")
    junit = open(os.path.join(out, "junit.xml")).read()
    if "interrupted by" not in junit:
        fail("junit.xml does not say the run was interrupted")
    if "INTERRUPTED" not in open(os.path.join(out, "report.html")).read():
        fail("report.html does not say INTERRUPTED")
    recorded = frames(os.path.join(out, "frames.log"))
    last_command = max(k for k, (_, ident, _) in enumerate(recorded) if ident == VALVE)
    if decode(VALVE, recorded[last_command][2])["SpoolPosition"] != 0:
        fail(f"the controller's last valve command opens the valve: {decode(VALVE, recorded[last_command][2])}")
    tripped = [t for t, ident, data in recorded[last_command:] if ident == SENSOR and decode(SENSOR, data)["ValveWatchdog"]]
    if not tripped:
        fail("frames.log has no sensor frame with the valve watchdog bit after the last valve command")
    print(f"valve closed: last valve command at {recorded[last_command][0]:.3f} s, watchdog bit from {tripped[0]:.3f} s;"
          f" {safe[0]['message']}")


main()
