#!/usr/bin/python3
"""pta-controller against pta-emulator over pta-bus, three processes: the 2 s move of Fig. 7 (18 -> 26 mm) is
tracked with max error under 0.2 mm, and the controller accepts the move without a feasibility warning."""
import time

from pta_wire import decode
from rig_processes import FEEDBACK, SENSOR, STATUS_A, Rig, fail, motion_command, quiet_python_can, sensor_values

with quiet_python_can(), Rig() as rig:
    rig.bus()
    rig.emulator("--duration", "8", "--pressure-noise", "20", "--position-noise", "2e-6")
    rig.controller()
    client = rig.client()
    time.sleep(0.5)
    client.send(motion_command(0.026, 2.0, 1))
    reference, worst, samples, feedback, last_z = None, 0.0, 0, None, None
    start = time.monotonic()
    while time.monotonic() - start < 3.5:
        message = client.recv(0.2)
        if message is None:
            continue
        if message.arbitration_id == STATUS_A:
            reference = decode(STATUS_A, message.data)["ReferencePosition"]
        elif message.arbitration_id == FEEDBACK:
            feedback = decode(FEEDBACK, message.data)
        elif message.arbitration_id == SENSOR and reference is not None:
            last_z, _, _ = sensor_values(message)
            worst = max(worst, abs(last_z - reference))
            samples += 1
    print(f"max |e| {worst * 1e3:.3f} mm over {samples} samples; final z {last_z * 1e3:.3f} mm")
    if feedback is None or feedback["MoveAccepted"] != 1 or feedback["FeasibilityWarning"]:
        fail(f"move not accepted cleanly: feedback {feedback}")
    if samples < 3000:
        fail("too few samples")
    if worst >= 0.2e-3:
        fail("tracking error above 0.2 mm")
    if abs(last_z - 0.026) > 0.05e-3:
        fail("did not arrive at 26 mm")
    client.shutdown()
print("PASSED")
