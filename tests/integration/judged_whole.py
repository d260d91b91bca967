#!/usr/bin/python3
"""A run judges its whole duration or fails, and an expected failure is the one the scenario names (issue 33):

- the emulator ended by SIGTERM mid-run (it exits 0) on the real-time clock: exit 1, the error names pta-emulator,
  the time and how much of the scenario was judged;
- the controller stopped (SIGSTOP) for 0.5 s in real time: controller_responsive fails, naming the stall;
- the controller stopped for 7 s in lockstep: the run fails naming the controller build, not the emulator;
- fault_controller_killed in a nightly with a build that crashes on its own before the scenario's kill: the
  scenario fails (its expected testcase failed for another cause).

usage: judged_whole.py WORK_DIR"""
import json
import os
import signal
import stat
import subprocess
import time

import can

from case_list import BUILD, HARNESS, SOURCE, check, finish, work_folder
from rig_processes import motion_command, quiet_python_can, valve_command

WORK = work_folder("judged_whole")

def child_named(parent, name):
    """The pid of `parent`'s child whose command is `name`, or None."""
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as f:
                    command, fields = f.read().split("(", 1)[1].rsplit(")", 1)
                if int(fields.split()[1]) == parent and command.startswith(name[:15]):
                    return int(entry)
            except (OSError, ValueError):
                pass
    return None


def scenario(name, clock, duration, moves):
    path = os.path.join(WORK, name + ".yaml")
    with open(path, "w") as f:
        f.write(f"""name: {name}
plant: {SOURCE}/scenarios/plants/pta200.yaml
controller: {SOURCE}/scenarios/controllers/paper.yaml
clock: {clock}
duration: {duration}
moves:
{moves}
checks:
  - {{check: travel_within, range: [0.005, 0.065]}}
""")
    return path


def start(path, out):
    harness = subprocess.Popen([HARNESS, "run", path, "--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    deadline = time.monotonic() + 20
    recording = [os.path.join(out, name) for name in ("frames.log.partial", "frames.log")]
    while not any(os.path.exists(path) for path in recording) and time.monotonic() < deadline:
        time.sleep(0.01)
    return harness


def children(harness):
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        emulator, controller = child_named(harness.pid, "pta-emulator"), child_named(harness.pid, "pta-controller")
        if emulator and controller:
            return emulator, controller
        time.sleep(0.02)
    return None, None


real_time = scenario("real_time_3s", "real_time", 3.0, "  - {at: 0.5, target: 0.024, duration: 1.5}")

# --- the emulator ends early, with exit 0 ---------------------------------------------------------------------------
out = os.path.join(WORK, "emulator-ended")
harness = start(real_time, out)
emulator, _ = children(harness)
time.sleep(1.2)
os.kill(emulator, signal.SIGTERM)
stdout, stderr = harness.communicate(timeout=60)
summary = json.load(open(os.path.join(out, "summary.json")))
check(harness.returncode == 1 and summary["verdict"] == "fail" and "pta-emulator" in summary["error"]
      and "% of the scenario judged" in summary["error"] and "FAIL" in stdout,
      f"an emulator ended by SIGTERM mid-run fails the run: exit {harness.returncode}, {summary['error']!r}")

# --- frames from a client that is not their sender -----------------------------------------------------------------
out = os.path.join(WORK, "forged")
harness = start(real_time, out)
port = None
while port is None and harness.poll() is None:
    text = open(os.path.join(out, "bus.port")).read().strip() if os.path.exists(os.path.join(out, "bus.port")) else ""
    port = int(text) if text else None
with quiet_python_can():
    client = can.Bus(interface="socketcand", host="127.0.0.1", port=port, channel="vcan0")
    sent = 0
    while harness.poll() is None and sent < 500:
        try:
            client.send(valve_command(0.0, 0) if sent % 2 == 0 else motion_command(0.02, 1.0, 9))
        except (can.CanError, OSError):
            break
        sent += 1
        time.sleep(0.002)
    client.shutdown()
stdout, stderr = harness.communicate(timeout=60)
summary = json.load(open(os.path.join(out, "summary.json")))
senders = [c for c in summary["testcases"] if c["name"] == "frames from their own senders"]
check(harness.returncode == 1 and senders and senders[0]["status"] == "failed"
      and "Harness frames from 1 client:" in senders[0]["message"]
      and "Controller frames from 2 clients" in senders[0]["message"],
      f"valve and motion commands from a second client fail the run, naming it: exit {harness.returncode}, {senders}")

# --- a real-time controller stall ----------------------------------------------------------------------------------
out = os.path.join(WORK, "controller-stopped")
harness = start(real_time, out)
_, controller = children(harness)
time.sleep(1.0)
os.kill(controller, signal.SIGSTOP)
time.sleep(0.5)
os.kill(controller, signal.SIGCONT)
stdout, stderr = harness.communicate(timeout=60)
summary = json.load(open(os.path.join(out, "summary.json")))
responsive = [c for c in summary["checks"] if c["name"] == "controller_responsive"]
check(harness.returncode == 1 and responsive and not responsive[0]["passed"]
      and "the controller stalled" in responsive[0]["message"] and responsive[0]["value"] > 0.4,
      f"a controller stopped for 0.5 s in real time fails controller_responsive: exit {harness.returncode}, "
      f"{responsive}")

# --- a lockstep controller frozen ----------------------------------------------------------------------------------
lockstep = scenario("lockstep_30s", "lockstep", 30.0, "  - {at: 0.5, target: 0.024, duration: 1.5}")
out = os.path.join(WORK, "controller-frozen")
harness = start(lockstep, out)
_, controller = children(harness)
time.sleep(0.3)  # the run is going: lockstep waits for the controller's every answer
os.kill(controller, signal.SIGSTOP)
stdout, stderr = harness.communicate(timeout=120)
summary = json.load(open(os.path.join(out, "summary.json")))
check(harness.returncode == 1 and summary["error"].startswith("controller build sent no valve command")
      and "pta-emulator exited" not in summary["error"],
      f"a controller frozen in lockstep is named: exit {harness.returncode}, {summary['error']!r}")

# --- an expected failure for another cause --------------------------------------------------------------------------
crashing = os.path.join(WORK, "crashing-controller")
with open(crashing, "w") as f:  # the project's controller, ended by its own crash (exit 124) at 0.8 s of wall time
    f.write(f"#!/bin/sh\nexec timeout -s KILL 0.8 {BUILD}/bin/pta-controller \"$@\"\n")
os.chmod(crashing, os.stat(crashing).st_mode | stat.S_IXUSR)
folder = os.path.join(WORK, "night-scenarios")
os.makedirs(folder)
text = open(f"{SOURCE}/scenarios/fault_controller_killed.yaml").read().replace(
    "plant: ", f"plant: {SOURCE}/scenarios/").replace("controller: ", f"controller: {SOURCE}/scenarios/")
open(os.path.join(folder, "fault_controller_killed.yaml"), "w").write(text + f"controller_build: {crashing}\n")
night = subprocess.run([HARNESS, "nightly", "--scenarios", folder, "--out", os.path.join(WORK, "night")],
                       capture_output=True, text=True, timeout=120)
junit = open(os.path.join(WORK, "night", "junit.xml")).read()
check(night.returncode == 1 and "not for the cause the scenario expects (controller_killed)" in junit,
      f"a build crashing before the scenario's kill fails fault_controller_killed: exit {night.returncode}")

finish()
