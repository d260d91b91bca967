#!/usr/bin/python3
"""python3-can 4.1.0 as a real client of pta-bus: it receives the emulator's sensor frames at 1 kHz, and a valve
command it sends raises the emulated pressure."""
import time

from rig_processes import (Rig, SENSOR, check_sensor_stream, sensor_counter, fail, quiet_python_can, sensor_stream, sensor_values,
                           valve_command)

with quiet_python_can(), Rig() as rig:
    rig.bus()
    rig.emulator("--duration", "6")
    client = rig.client()
    sensor_stream(client, 1, within_s=5.0)  # the emulator is on the bus
    frames = sensor_stream(client, 2000)
    check_sensor_stream(frames, "python-can client")
    if len({sensor_counter(frame) for frame in frames}) != 256:
        fail("the rolling counter does not cover 0..255")
    _, p_before, _ = sensor_values(frames[-1])
    for k in range(60):  # v = 0.5 for 0.6 s, inside the 50 ms watchdog
        client.send(valve_command(0.5, k))
        time.sleep(0.01)
    p_after = None  # the highest pressure read in the next second (frames queued while sending come first)
    deadline = time.monotonic() + 1.0
    while time.monotonic() < deadline:
        message = client.recv(0.2)
        if message is not None and message.arbitration_id == SENSOR:
            p_after = max(p_after or p_before, sensor_values(message)[1])
    print(f"pressure before {p_before} Pa, after the valve command {p_after} Pa")
    if p_after is None or p_after < p_before + 10000:
        fail("the valve command did not raise the pressure by 10 kPa")
    client.shutdown()
print("PASSED")
