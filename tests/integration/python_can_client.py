#!/usr/bin/python3
"""python3-can 4.1.0 as a real client of pta-bus: it receives the emulator's sensor frames at 1 kHz, and a valve
command it sends raises the emulated pressure."""
import time

from rig_processes import Rig, SENSOR, fail, quiet_python_can, sensor_values, valve_command

with quiet_python_can(), Rig() as rig:
    rig.bus()
    rig.emulator("--duration", "6")
    client = rig.client()
    first = None
    while first is None:  # wait for the emulator's first frame
        message = client.recv(5.0)
        if message is None:
            fail("no frame within 5 s")
        if message.arbitration_id == SENSOR:
            first = message
    start, count, counters = time.monotonic(), 0, set()
    while time.monotonic() - start < 2.0:
        message = client.recv(0.5)
        if message is not None and message.arbitration_id == SENSOR:
            count += 1
            counters.add(message.data[6])
    rate = count / (time.monotonic() - start)
    print(f"sensor frames: {rate:.1f} per second, {len(counters)} distinct counters")
    if not 950 <= rate <= 1050:
        fail(f"sensor rate {rate:.1f} Hz, expected 1000 Hz within 5 %")
    if len(counters) != 256:
        fail("the rolling counter does not cover 0..255")
    _, p_before, _ = sensor_values(message)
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
