#!/usr/bin/python3
"""The bus pta-emulator serves (--serve-bus) keeps its 1 kHz sensor frames while 1000 clients connect at once and
another floods it with requests (issue 15: 1000 idle clients took it from 997 to 14 sensor frames a second, a flood stopped its
loop for 10 s). The server runs in its own thread; beyond 64 clients a client is refused with
`< error too many clients >`; one that connects and never completes the handshake is closed after 5 s; the flooder
is slowed to the per-client rate limit. A python-can client counts the sensor frames throughout. The loop's overruns
are judged against those of cyclictest in the same 14 s: on two shared cores the host itself stalls for milliseconds.
"""
import json
import os
import re
import socket
import threading
import time

from rig_processes import SENSOR, HostJitter, Rig, check_sensor_stream, fail, quiet_python_can, sensor_stream

CROWD = 1000
HANDSHAKE = b"< open vcan0 >< rawmode >"

with quiet_python_can(), Rig() as rig:
    stats_path = os.path.join(rig.folder, "stats.json")
    emulator = rig.served_bus("--duration", "14", "--stats", stats_path)  # real time, as against a rig
    host = HostJitter(rig, 14)
    reader = rig.client()
    check_sensor_stream(sensor_stream(reader, 1000), "before the load")

    flooder = socket.create_connection(("127.0.0.1", rig.port))
    flooder.sendall(HANDSHAKE)
    stop = threading.Event()
    flood_sent = [0]

    def flood():
        # `< echo >`, answered to the flooder alone: a frame flood would reach the python-can reader too, which
        # cannot parse 40,000 frames a second (integration.bus_load floods frames, with C++ clients).
        chunk = b"< echo >" * 256
        try:
            while not stop.is_set():
                flooder.sendall(chunk)
                flood_sent[0] += 256
        except OSError:
            pass

    def drain():  # the flooder reads what it is sent: not reading is another test's client
        try:
            while not stop.is_set() and flooder.recv(1 << 16):
                pass
        except OSError:
            pass

    threading.Thread(target=flood, daemon=True).start()
    threading.Thread(target=drain, daemon=True).start()

    # 1000 clients at once: every other one opens raw mode and then never reads, the rest never say a word.
    crowd = []
    for k in range(CROWD):
        client = socket.create_connection(("127.0.0.1", rig.port))
        if k % 2 == 0:
            client.sendall(HANDSHAKE)
        crowd.append(client)
    during = sensor_stream(reader, 3000, within_s=6.0)
    answers = {"hi": 0, "refused": 0, "none": 0}
    silent_accepted = 0
    for k, client in enumerate(crowd):
        client.settimeout(0.01)
        try:
            first = client.recv(64)
        except OSError:
            first = b""
        answer = "hi" if first.startswith(b"< hi >") else "refused" if b"too many clients" in first else "none"
        answers[answer] += 1
        silent_accepted += answer == "hi" and k % 2 == 1
    check_sensor_stream(during, f"{CROWD} clients connecting and a flood")
    # The silent ones time out after 5 s; the reader goes on reading meanwhile.
    check_sensor_stream(sensor_stream(reader, 4000, within_s=8.0), "after the handshake timeout")
    stop.set()
    emulator.wait(20)
    for client in crowd:
        client.close()
    log = rig.log("emulator")
    stats = json.load(open(stats_path))
    host_missed = host.missed_periods()
    print(f"crowd of {CROWD}: {answers['hi']} accepted ({silent_accepted} of them silent), {answers['refused']} "
          f"refused, {answers['none']} without an answer; flooder sent {flood_sent[0]} requests; emulator overruns "
          f"{stats['overruns']}, wake-up latency p99 {stats['latency_p99_s'] * 1e6:.0f} us; cyclictest beside it missed "
          f"{host_missed} periods")
    print("emulator:", [line for line in log.splitlines() if "served bus" in line])
    if emulator.returncode != 0:
        fail(f"pta-emulator exited with {emulator.returncode}: {log[-600:]}")
    if answers["hi"] + 2 > 64 or answers["refused"] < CROWD - 64:
        fail(f"the bus took more than 64 clients or refused too few: {answers}")
    refused = re.search(r"(\d+) clients refused \(too many\)", log)
    if not refused or int(refused.group(1)) != answers["refused"]:
        fail(f"the emulator does not count the {answers['refused']} refused clients: {log[-600:]}")
    timed_out = re.search(r"(\d+) clients timed out", log)
    if silent_accepted == 0 or not timed_out or int(timed_out.group(1)) < silent_accepted:
        fail(f"{silent_accepted} silent clients were accepted and not all timed out: {log[-600:]}")
    if not re.search(r"\d+ pauses for clients sending too fast", log):
        fail("the flooder was not slowed down: " + log[-600:])
    # 0.1 % of the 14,000 periods beyond twice what the host took from a thread that only sleeps (the loop also
    # works in each period, so a stall of the host hits it in a wider window); a host that stalls alone is not the
    # emulator's fault, a served bus that holds the loop is.
    if stats["overruns"] > 14 + 2 * host_missed:
        fail(f"{stats['overruns']} overruns in the emulator's loop, cyclictest missed {host_missed} periods beside it")
print("PASSED")
