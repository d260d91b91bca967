"""A client that floods pta-bus with `< echo >` and never reads cannot grow the bus without bound (issue 15: 6.7 GB
after 60 s): its queue is bounded, the drops are counted, and it is disconnected, while a well-behaved pair of
clients on the same bus goes on exchanging frames with none lost.
"""
import re
import socket
import sys
import threading
import time

import can

from rig_processes import Rig, rss_mb


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


with Rig() as rig:
    rig.bus()
    bus = rig.processes[-1][1]
    flooder = socket.create_connection(("127.0.0.1", rig.port))
    flooder.sendall(b"< open vcan0 >< rawmode >")
    disconnected = threading.Event()
    sent = [0]

    def flood():
        chunk = b"< echo >" * 512
        try:
            while not disconnected.is_set():
                flooder.sendall(chunk)
                sent[0] += 512
        except OSError:
            disconnected.set()

    threading.Thread(target=flood, daemon=True).start()
    sender, receiver = rig.client(), rig.client()
    time.sleep(0.2)
    peak, lost, delivered = 0.0, 0, 0
    start = time.monotonic()
    for k in range(3000):  # about 3 s of frames from one well-behaved client to another while the flood runs
        sender.send(can.Message(arbitration_id=0x123, is_extended_id=False, data=k.to_bytes(2, "little")))
        message = receiver.recv(1.0)
        if message is None or int.from_bytes(message.data[:2], "little") != k:
            lost += 1
        else:
            delivered += 1
        if k % 100 == 0:
            peak = max(peak, rss_mb(bus.pid))
        time.sleep(0.001)
    waited = time.monotonic() - start
    deadline = time.monotonic() + 10
    while not disconnected.is_set() and time.monotonic() < deadline:
        time.sleep(0.1)
    peak = max(peak, rss_mb(bus.pid))
    sender.shutdown()
    receiver.shutdown()
    print(f"flooder sent {sent[0]} echo requests and was {'disconnected' if disconnected.is_set() else 'NOT disconnected'}"
          f"; pta-bus peak RSS {peak:.1f} MB; well-behaved pair: {delivered} delivered, {lost} lost in {waited:.1f} s")
    if not disconnected.is_set():
        fail("the client that never reads was not disconnected")
    if peak > 100:
        fail(f"pta-bus grew to {peak:.1f} MB")
    if lost:
        fail(f"{lost} frames lost between the well-behaved clients")
    bus.terminate()
    bus.wait(5)
    # Closed by the bus (its queue stayed full for 2 s) or by TCP (10 s without taking data, TCP_USER_TIMEOUT).
    if not re.search(r"\b1 clients (disconnected for not reading|timed out)", rig.log("bus")):
        fail("pta-bus does not report the disconnected client: " + rig.log("bus")[-400:])
