#!/usr/bin/python3
"""pta-emulator serving the bus itself (--serve-bus), in lockstep with pta-controller, both busy-polling: every
period is answered, and python3-can on the same bus sees the emulator's sensor frames and the controller's status
frames (relayed by the emulator from one client to another), none missing."""
import re

import can

from rig_processes import CONTROLLER, SENSOR, STATUS_A, VALVE, Rig, counter_gaps, fail, quiet_python_can

with quiet_python_can(), Rig() as rig:
    emulator = rig.served_bus("--test-mode", "--lockstep", "--duration", "1", "--busy-poll", "5e-5")
    client = rig.client()
    rig.controller(CONTROLLER, "--test-mode", "--busy-poll", "5e-5")
    counts = {SENSOR: 0, STATUS_A: 0, VALVE: 0}
    sensors = []
    while True:
        try:
            message = client.recv(2.0)
        except can.CanError:
            break  # the emulator ended and closed its bus
        if message is None:
            break
        if message.arbitration_id in counts:
            counts[message.arbitration_id] += 1
        if message.arbitration_id == SENSOR:
            sensors.append(message)
    emulator.wait(10)
    log = rig.log("emulator")
    print(f"frames seen by python-can: sensor {counts[SENSOR]}, valve {counts[VALVE]}, status {counts[STATUS_A]}")
    if emulator.returncode != 0:
        fail(f"pta-emulator exited with {emulator.returncode}: {log}")
    ran = re.search(r"ran ([0-9.]+) s emulated; valve commands (\d+)", log)
    if not ran or float(ran.group(1)) != 1.0 or int(ran.group(2)) < 1000:
        fail(f"the lockstep run did not answer every period: {log}")
    if counts[SENSOR] != 1000:
        fail(f"{counts[SENSOR]} sensor frames reached python-can, expected 1000")
    if counts[VALVE] < 1000 or counts[STATUS_A] < 500:  # status at 500 Hz
        fail("the controller's frames were not relayed to the other client")
    gaps = counter_gaps(sensors)
    if gaps:
        fail(f"{gaps} gaps in the sensor counter")
    if "bus served on 127.0.0.1" not in log:
        fail("the emulator does not say where it serves the bus")
print("PASSED")
