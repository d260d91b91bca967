#!/usr/bin/python3
"""A client forging ValveCommand frames after the controller build died (issue 15: it kept the rig's watchdog from
tripping, and the pressure climbed). No node can tell a forged frame from the controller's (docs/wire-protocol.md,
"Senders"), so the run must: fault_controller_killed's `safe_state_within` check fails when the watchdog's trip never
comes. A python-can client joins the run's own pta-bus and, once the controller is killed at 1.5 s, sends a valve
command every millisecond until the run ends. The served bus attributes each frame to its client: the run's testcase
"frames from their own senders" fails, naming the forger's client and its count."""
import json
import re
import os
import subprocess
import tempfile
import time

import can

from rig_processes import BUILD, SOURCE, VALVE, fail, quiet_python_can, valve_command

out = tempfile.mkdtemp(prefix="pta-forged-")
harness = subprocess.Popen([os.path.join(BUILD, "bin", "pta-harness"), "run",
                            os.path.join(SOURCE, "scenarios", "fault_controller_killed.yaml"), "--out", out],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
port_file = os.path.join(out, "bus.port")
deadline = time.monotonic() + 10
while not (os.path.exists(port_file) and open(port_file).read().strip()):
    if time.monotonic() > deadline or harness.poll() is not None:
        fail("the run's bus did not start: " + (harness.stdout.read() if harness.poll() is not None else ""))
    time.sleep(0.01)
forged = 0
with quiet_python_can():
    client = can.Bus(interface="socketcand", host="127.0.0.1", port=int(open(port_file).read()), channel="vcan0")
    last_valve = None
    while harness.poll() is None:  # the controller's valve commands until it is killed
        message = client.recv(0.05)
        if message is not None and message.arbitration_id == VALVE:
            last_valve = time.monotonic()
        elif last_valve is not None and time.monotonic() - last_valve > 0.01:
            break
    while harness.poll() is None:
        try:
            client.send(valve_command(0.3, forged))
        except (can.CanError, OSError):  # the run ended and closed its bus
            break
        forged += 1
        time.sleep(0.001)
    client.shutdown()
output = harness.communicate(timeout=30)[0]
summary = json.load(open(os.path.join(out, "summary.json")))
safe = [c for c in summary["checks"] if c["name"].startswith("safe_state_within")]
print(f"forged {forged} valve commands after the controller stopped; safe_state_within: "
      f"{safe[0]['passed'] if safe else 'missing'} ({safe[0]['message'] if safe else ''})")
if forged < 100:
    fail(f"only {forged} forged commands: the test did not forge: {output[-600:]}")
if not safe or safe[0]["passed"]:
    fail("the run did not fail its safe_state_within check with forged valve commands: " + json.dumps(safe))
# The bus knows who sent what: the forger is named, with its count, beside the controller's own client.
senders = [c for c in summary["testcases"] if c["name"] == "frames from their own senders"]
print(f"frames from their own senders: {senders}")
if not senders or senders[0]["status"] != "failed" or "Controller frames from 2 clients" not in senders[0]["message"] \
        or not re.search(r"sent [0-9]+ ValveCommand", senders[0]["message"]):
    fail("the forged frames were not attributed to their client: " + json.dumps(senders))
print("PASSED")
