#!/usr/bin/python3
"""Sender discipline (issue 15, docs/wire-protocol.md "Senders"): CAN frames carry no sender, so each node watches
its own ids. pta-emulator and pta-controller, neither in test mode, on pta-bus in real time; another client sends
Sensor frames (the rig's id), ValveCommand and ControllerStatusA frames (the controller's ids) and TestControl
lockstep_start (which, obeyed, would turn off the controller's wall-clock sensor timeout). The emulator counts and
logs the Sensor frames and the test frame; the controller counts and logs its ids and the test frame, and ignores
them (it never enters lockstep)."""
import re
import time

import can

from rig_processes import CONTROLLER, SENSOR, STATUS_A, TEST_CONTROL, VALVE, Rig, fail, quiet_python_can, sensor_stream, \
    valve_command

LOCKSTEP_START = 1
FAKES = 50

with quiet_python_can(), Rig() as rig:
    rig.bus()
    emulator = rig.emulator("--duration", "3")
    controller = rig.controller(CONTROLLER)
    intruder = rig.client()
    sensor_stream(intruder, 1, within_s=5.0)
    deadline = time.monotonic() + 5.0  # the controller on the bus: its first valve command
    while (message := intruder.recv(0.5)) is None or message.arbitration_id != VALVE:
        if time.monotonic() > deadline:
            fail("the controller sent no valve command:\n" + rig.log("controller"))
    intruder.send(can.Message(arbitration_id=TEST_CONTROL, is_extended_id=False,
                              data=bytes([LOCKSTEP_START, 0, 0, 0, 0, 0, 0, 0])))
    for k in range(FAKES):
        intruder.send(valve_command(0.5, k))
        intruder.send(can.Message(arbitration_id=STATUS_A, is_extended_id=False, data=bytes(8)))
        intruder.send(can.Message(arbitration_id=SENSOR, is_extended_id=False, data=bytes(8)))
        time.sleep(0.002)
    time.sleep(1.2)  # one log interval
    intruder.shutdown()
    emulator.wait(10)
    controller.terminate()
    controller.wait(5)
    emulator_log, controller_log = rig.log("emulator"), rig.log("controller")
    final = [line for line in controller_log.splitlines() if "stopped: valve closed" in line]
    own = re.search(r"frames of the controller's own ids from another sender (\d+)", final[-1] if final else "")
    refused = re.search(r"test frames outside test mode (\d+)", final[-1] if final else "")
    rig_own = re.findall(r"bad frames: \d+ frame of the rig's own ids from another sender \(total (\d+)\)", emulator_log)
    rig_own = int(rig_own[-1]) if rig_own else None
    print(f"controller: {own.group(1) if own else '?'} frames of its own ids from another sender, "
          f"{refused.group(1) if refused else '?'} test frames refused; emulator: "
          f"{rig_own} frames of its own ids from another sender")
    if not own or int(own.group(1)) != 2 * FAKES:
        fail(f"the controller did not count the {2 * FAKES} frames of its ids sent by another:\n{controller_log}")
    if not re.search(r"warning\] frames of the controller's own ids from another sender [1-9]", controller_log):
        fail("the controller did not warn while it ran:\n" + controller_log)
    if not refused or int(refused.group(1)) != 1:
        fail(f"the controller did not refuse the test frame outside test mode:\n{controller_log}")
    if rig_own != FAKES:
        fail(f"the emulator did not count the {FAKES} Sensor frames it did not send:\n{emulator_log}")
    if "test frame outside test mode" not in emulator_log:
        fail("the emulator did not refuse the test frame:\n" + emulator_log)
print("PASSED")
