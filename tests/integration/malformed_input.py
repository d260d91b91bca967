#!/usr/bin/python3
"""Malformed input on the virtual bus: garbage bytes, half messages, oversized messages, wrong DLC, unknown ids and
wrong-length frames from a raw TCP client, on pta-bus and on the bus the emulator serves itself. Nothing crashes, the
bad input is counted, and a python-can client on the same bus still receives every sensor frame, at 1 kHz."""
import re
import socket

from rig_processes import Rig, check_sensor_stream, fail, quiet_python_can, sensor_stream


def raw_client(port):
    s = socket.create_connection(("127.0.0.1", port))
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    assert s.recv(64) == b"< hi >"
    s.sendall(b"< open vcan0 >")
    assert s.recv(64) == b"< ok >"
    s.sendall(b"< rawmode >")
    assert s.recv(64) == b"< ok >"
    return s


BAD_INPUT = [
    b"garbage outside any message\n\x00\xff",
    b"< send 110 8 01 02",                    # half a message ...
    b" 03 >",                                 # ... completed: a frame with too few bytes for its DLC
    b"< " + b"x" * 5000 + b" >",               # oversized
    b"< send 110 4 01 02 >",                  # DLC does not match the bytes: ignored by the bus
    b"< send 110 2 01 02 >",                  # valid socketcand, wrong length for ValveCommand
    b"< send 555 8 00 00 00 00 00 00 00 00 >",  # an id the DBC does not know
    b"< send 110 8 00 80 00 00 00 00 00 00 >",  # spool position -1.00003: out of range
    b"< send 7E1 8 01 01 00 00 00 00 80 3F >",  # a test frame, refused outside test mode
    b"< send ZZZ 1 00 >", b"< frame >", b"<<<>>>", b"< send 123456789 0 >",
]

def attack(served):
    with quiet_python_can(), Rig() as rig:
        if served:
            emulator = rig.served_bus("--duration", "5")
        else:
            rig.bus()
            emulator = rig.emulator("--duration", "5")
        client = rig.client()
        attacker = raw_client(rig.port)
        # The attack counts only once the emulator is on the bus: its first sensor frame says so (a fixed 0.3 s was
        # too short for an emulator started on a loaded machine, which then counted nothing).
        sensor_stream(client, 1, within_s=5.0)
        for _ in range(20):
            for chunk in BAD_INPUT:
                attacker.sendall(chunk)
        attacker.close()
        check_sensor_stream(sensor_stream(client, 1500), f"{'served bus' if served else 'pta-bus'} after the attack")
        client.shutdown()
        emulator.wait(10)
        if emulator.returncode != 0:
            fail(f"emulator exited with {emulator.returncode}")
        log = rig.log("emulator")
        for reason in ("wrong length", "unknown id", "value out of range", "test frame outside test mode"):
            if reason not in log:
                fail(f"emulator did not count '{reason}':\n{log}")
        if served:
            malformed = re.search(r"malformed transport input (\d+)", log)
            if not malformed or int(malformed.group(1)) == 0:
                fail(f"the served bus did not count the malformed input:\n{log}")
        elif rig.processes[0][1].poll() is not None:
            fail("pta-bus died")


for served in (False, True):
    attack(served)
print("PASSED")
