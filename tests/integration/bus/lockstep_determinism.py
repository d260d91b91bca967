#!/usr/bin/python3
"""Lockstep: pta-emulator steps only when pta-controller and this harness have answered each sensor frame. Two runs
with the same inputs (a move sent at the same emulated time, sensor noise with the same seed) give identical candump
logs, timestamps in emulated time, even when the harness stalls in the second run for longer than the controller's
sensor timeout: in lockstep a pause of the bus is the run waiting, not a lost sensor. And an emulator that joins the
bus after the controller has announced itself and gone quiet for the started run still starts it (its roll call)."""
import filecmp
import os
import sys
import time

from pta_wire import encode, frame_id
from rig_processes import CONTROLLER, SENSOR, TEST_CONTROL, Rig, fail, motion_command, quiet_python_can, \
    sensor_counter

import can

STEPS = 1500  # emulated ms
STALL_AT, STALL = 800, 0.1  # sensor frame, s (the controller's sensor_timeout is 0.02 s)


def test_control(command, argument=0):
    data = encode("TestControl", TestCommand=command, TestArgument=argument)
    return can.Message(arbitration_id=TEST_CONTROL, is_extended_id=False, data=data)


LOCKSTEP_ANSWER, LOCKSTEP_START = 2, 3
HEARTBEAT_CONTROLLER = frame_id("HeartbeatController")


def line(time_s, message):
    return f"({time_s:.6f}) vcan0 {message.arbitration_id:03X}#{bytes(message.data).hex().upper()}\n"


def run(log_path, stall):
    with Rig() as rig:
        rig.bus()
        rig.emulator("--test-mode", "--lockstep", "--lockstep-harness", "--duration", str(STEPS / 1000),
                     "--pressure-noise", "30", "--position-noise", "3e-6", "--seed", "5")
        rig.controller(CONTROLLER, "--test-mode")
        client = rig.client()
        sensors = 0
        with open(log_path, "w") as log:
            message = None
            while message is None or message.arbitration_id != SENSOR:  # start until the first sensor frame
                client.send(test_control(LOCKSTEP_START))
                message = client.recv(0.1)
            while sensors < STEPS:
                if message is None:
                    message = client.recv(10.0)
                if message is None:
                    fail(f"lockstep stalled after {sensors} sensor frames:\n" + rig.log("emulator"))
                if message.arbitration_id != SENSOR:
                    log.write(line(sensors * 1e-3, message))
                    message = None
                    continue
                sensors += 1  # sensor frame k carries the state at k ms
                log.write(line(sensors * 1e-3, message))
                if sensors == 300:
                    command = motion_command(0.026, 0.5, 7)
                    client.send(command)
                    log.write(line(sensors * 1e-3, command))
                if stall and sensors == STALL_AT:
                    time.sleep(STALL)
                reply = test_control(LOCKSTEP_ANSWER, sensor_counter(message))
                client.send(reply)
                log.write(line(sensors * 1e-3, reply))
                message = None
        client.shutdown()


def late_emulator():
    """The controller announces itself and sees the start before the emulator is there; the emulator must still
    begin, and no controller heartbeat may follow the first sensor frame (it would depend on wall time)."""
    with Rig() as rig:
        rig.bus()
        rig.controller(CONTROLLER, "--test-mode")
        client = rig.client()
        heard = set()
        quiet_since = time.monotonic()
        while time.monotonic() - quiet_since < 0.3:  # until the controller has said nothing for 0.3 s
            client.send(test_control(LOCKSTEP_START))
            message = client.recv(0.05)
            if message is not None:
                heard.add(message.arbitration_id)
                quiet_since = time.monotonic()
        if HEARTBEAT_CONTROLLER not in heard:
            fail("the controller never announced itself:\n" + rig.log("controller"))
        rig.emulator("--test-mode", "--lockstep", "--lockstep-harness", "--duration", "0.2")
        started = time.monotonic()
        message = None
        while message is None or message.arbitration_id != SENSOR:
            if time.monotonic() - started > 5.0:
                fail("an emulator that joined late never started:\n" + rig.log("emulator"))
            client.send(test_control(LOCKSTEP_START))
            message = client.recv(0.1)
        for sensors in range(1, 50):
            client.send(test_control(LOCKSTEP_ANSWER, sensor_counter(message)))
            while True:
                message = client.recv(10.0)
                if message is None:
                    fail(f"lockstep stalled after {sensors} sensor frames:\n" + rig.log("emulator"))
                if message.arbitration_id == HEARTBEAT_CONTROLLER:
                    fail(f"a controller heartbeat after sensor frame {sensors}")
                if message.arbitration_id == SENSOR:
                    break
        client.shutdown()
    print("ok   an emulator that joined late started the run, and no heartbeat followed its first sensor frame")


with quiet_python_can():
    late_emulator()
    folder = sys.argv[1] if len(sys.argv) > 1 else "."
    first, second = os.path.join(folder, "lockstep-1.log"), os.path.join(folder, "lockstep-2.log")
    run(first, stall=False)
    run(second, stall=True)
    lines = sum(1 for _ in open(first))
    print(f"{lines} frames per run")
    if lines < 3 * STEPS:
        fail("too few frames: sensor, valve and status each period expected")
    if not filecmp.cmp(first, second, shallow=False):
        fail(f"the runs differ: diff {first} {second}")
print("PASSED")
