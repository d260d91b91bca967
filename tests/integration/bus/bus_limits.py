"""pta-bus's client limits (issue 15): beyond --max-clients a client is told `< error too many clients >` and closed,
and a slot freed is taken again; out of file descriptors (EMFILE) the bus logs it, keeps the waiting clients in the
backlog and accepts them once descriptors are free again, where it used to stop accepting for good; a client that
never completes the handshake is closed after 5 s; 64 clients in raw mode that stay silent on a quiet bus (the default
limit) keep no one out for longer than 5 s: the next client gets the slot of the one idle longest.
"""
import os
import re
import socket
import time

from rig_processes import BUILD, Rig, fail

HANDSHAKE = b"< open vcan0 >< rawmode >"


def connect(port, handshake=True):
    client = socket.create_connection(("127.0.0.1", port))
    if handshake:
        client.sendall(HANDSHAKE)
    return client


def first_answer(client, within_s=1.0):
    """What the bus said first: 'hi', 'refused', 'closed' or 'none' (nothing within `within_s`)."""
    client.settimeout(within_s)
    try:
        data = client.recv(64)
    except socket.timeout:
        return "none"
    except OSError:
        return "closed"
    return "hi" if data.startswith(b"< hi >") else "refused" if b"too many clients" in data else "closed"


def is_closed(client):
    """Whether the bus closed `client` (what it sent before is read and dropped)."""
    client.settimeout(0.1)
    try:
        while client.recv(4096):
            pass
        return True
    except socket.timeout:
        return False
    except OSError:
        return True


def serve(rig, *command):
    """pta-bus started by `command` (with --port 0 and a port file added), once it listens; its process."""
    port_file = os.path.join(rig.folder, "bus.port")
    rig.start("bus", *command, "--port", "0", "--port-file", port_file)
    rig._serving("bus", port_file)
    return rig.processes[-1][1]


def stop(bus):
    bus.terminate()
    bus.wait(5)


with Rig() as rig:
    bus = serve(rig, f"{BUILD}/bin/pta-bus", "--max-clients", "3")
    three = [connect(rig.port) for _ in range(3)]
    answers = [first_answer(c) for c in three]
    fourth = connect(rig.port)
    refusal = first_answer(fourth)
    three[0].close()
    time.sleep(0.2)
    again = connect(rig.port)
    retaken = first_answer(again)
    print(f"--max-clients 3: the first three {answers}, the fourth {refusal}; after one left, a new one: {retaken}")
    if answers != ["hi"] * 3 or refusal != "refused" or retaken != "hi":
        fail("the client limit does not hold")
    stop(bus)
    if not re.search(r"\b1 clients refused \(too many\)", rig.log("bus")):
        fail("pta-bus does not log the refused client: " + rig.log("bus")[-300:])

with Rig() as rig:
    # Few descriptors: pta-bus itself needs about ten, so only a few clients fit.
    bus = serve(rig, "prlimit", "--nofile=16", f"{BUILD}/bin/pta-bus")
    clients = [connect(rig.port) for _ in range(12)]
    answers = [first_answer(c, 0.5) for c in clients]
    accepted = [c for c, a in zip(clients, answers) if a == "hi"]
    waiting = [c for c, a in zip(clients, answers) if a == "none"]
    time.sleep(1.2)  # at least one report of the bus
    log_while_full = rig.log("bus")
    for c in accepted:
        c.close()
    later = [first_answer(c, 2.0) for c in waiting]
    fresh = first_answer(connect(rig.port), 2.0)
    print(f"RLIMIT_NOFILE 16: {len(accepted)} of 12 accepted, {len(waiting)} waiting; once those left, the waiting "
          f"ones: {later}; a new client: {fresh}")
    if not accepted or not waiting:
        fail(f"the test did not run the bus out of descriptors: {answers}")
    if not re.search(r"failed accepts, retried \(last: Too many open files\)", log_while_full):
        fail("pta-bus does not log running out of descriptors: " + log_while_full[-400:])
    if later != ["hi"] * len(waiting) or fresh != "hi":
        fail("pta-bus did not accept again once descriptors were free")

    # A client that says nothing holds a slot for 5 s at most.
    start = time.monotonic()
    silent = connect(rig.port, handshake=False)
    if first_answer(silent) != "hi":
        fail("the silent client was not accepted")
    silent.settimeout(8.0)
    try:
        while silent.recv(64):
            pass
    except OSError:
        pass
    closed_after = time.monotonic() - start
    print(f"a client that never completes the handshake: closed after {closed_after:.1f} s")
    if not 4.5 <= closed_after <= 6.5:
        fail(f"the silent client was closed after {closed_after:.1f} s, expected 5 s")
    stop(bus)
    if not re.search(r"\b1 clients timed out", rig.log("bus")):
        fail("pta-bus does not count the client that timed out: " + rig.log("bus")[-300:])
with Rig() as rig:
    bus = serve(rig, f"{BUILD}/bin/pta-bus")
    idle = [connect(rig.port) for _ in range(64)]
    answers = [first_answer(c) for c in idle]
    at_once = connect(rig.port)
    turned_away = first_answer(at_once)
    time.sleep(5.5)
    newcomer = connect(rig.port)
    # Its whole handshake (hi, then the answers to open and rawmode), however the bus's writes coalesced in TCP: on a
    # busy host all three arrive in one read, and a second read waited for nothing.
    newcomer.settimeout(5.0)
    handshake = b""
    while handshake.count(b"< ok >") < 2 and b"too many clients" not in handshake:
        chunk = newcomer.recv(64)
        if not chunk:
            break
        handshake += chunk
    admitted = "hi" if handshake.startswith(b"< hi >") and handshake.count(b"< ok >") == 2 else repr(handshake)
    closed = sum(1 for c in idle if is_closed(c))
    print(f"64 idle clients: {answers.count('hi')} accepted; one more at once: {turned_away}; after 5.5 s of "
          f"silence a newcomer: {admitted}, {closed} idle client closed for it")
    if answers != ["hi"] * 64 or turned_away != "refused" or admitted != "hi" or closed != 1:
        fail("silent clients lock the bus")
    stop(bus)
    if not re.search(r"\b1 idle clients closed for a new one", rig.log("bus")):
        fail("pta-bus does not count the idle client it closed: " + rig.log("bus")[-300:])
print("PASSED")
