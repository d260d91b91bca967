"""Load on pta-bus (issue 15): 10 clients at 1 kHz each for 30 s, every one reading the other nine, while one client
floods frames as fast as the bus takes them and one opens raw mode and never reads. No frame of the 10 may be lost
or reordered, pta-bus's memory stays flat, the flooder is slowed to the bus's rate limit rather than served, the
never-reader is disconnected; the latency from send to receipt is reported (tests/protocol/bus_load.cpp measures).
Usage: bus_load.py WORK_DIR [SECONDS]
"""
import json
import os
import re
import subprocess
import sys
import threading
import time

from rig_processes import BUILD, Rig, fail, rss_mb

SECONDS = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
CLIENTS, RATE = 10, 1000
# The bus and its clients before whatever else the host runs (CFS weight 9.3 to 1 at nice -10): the test judges the
# bus's delivery, not how much of two cores other programs leave it. Root, as ci/test runs.
NICE = ["nice", "-n", "-10"]
# What the bus may hold by design: each client's queue (16384 messages of about 60 bytes) full. Clients descheduled
# by a loaded host fill theirs for a while (5.05 MB seen under stress-ng); a leak grows past it (2.5 GB in 4 s once).
QUEUES_MB = (CLIENTS + 2) * 16384 * 64 / 1e6


with Rig() as rig:
    port_file = os.path.join(rig.folder, "bus.port")
    bus = rig.start("bus", *NICE, f"{BUILD}/bin/pta-bus", "--port", "0", "--port-file", port_file)
    rig._serving("bus", port_file)
    samples = []  # (s since start, MB)
    done = threading.Event()

    def sample():
        start = time.monotonic()
        while not done.wait(1.0):
            samples.append((time.monotonic() - start, rss_mb(bus.pid)))

    threading.Thread(target=sample, daemon=True).start()
    load = subprocess.run([*NICE, os.path.join(BUILD, "bin", "bus_load"), str(rig.port), str(CLIENTS), str(RATE), str(SECONDS)],
                          capture_output=True, text=True, timeout=SECONDS + 60)
    done.set()
    if load.returncode != 0:
        fail(f"bus_load exited with {load.returncode}: {load.stderr}")
    result = json.loads(load.stdout)
    bus.terminate()
    bus.wait(5)
    log = rig.log("bus")
    settled = [mb for t, mb in samples if t >= 10.0]
    growth = max(settled) - settled[0] if settled else float("nan")
    sent = sum(c["sent"] for c in result["clients"])
    received = sum(c["received"] for c in result["clients"])
    print(f"{CLIENTS} clients at {RATE} Hz for {SECONDS:.0f} s: {sent} frames sent, {received} received, "
          f"{result['lost']} lost, {sum(c['out_of_order'] for c in result['clients'])} out of order; latency p50 "
          f"{result['latency_p50_s'] * 1e6:.0f} us, p99 {result['latency_p99_s'] * 1e6:.0f} us, max "
          f"{result['latency_max_s'] * 1e6:.0f} us; flooder sent {result['flood_sent']} frames, each client got "
          f"{min(c['flood_received'] for c in result['clients'])}-{max(c['flood_received'] for c in result['clients'])}"
          f" of them; pta-bus RSS {settled[0] if settled else 0:.1f} MB at 10 s, growth after {growth:.2f} MB")
    print("pta-bus:", log.strip().splitlines()[-1])
    if any(c["sent"] != int(RATE * SECONDS) for c in result["clients"]):
        fail("a client could not send all its frames: " + json.dumps(result["clients"]))
    if result["lost"] or any(c["out_of_order"] for c in result["clients"]):
        fail(f"frames lost or out of order between the {CLIENTS} clients: " + json.dumps(result["clients"]))
    if received != sent * (CLIENTS - 1):
        fail(f"{received} frames received, {sent * (CLIENTS - 1)} sent to the clients")
    if not settled or growth > QUEUES_MB:
        fail(f"pta-bus's memory grew by {growth:.2f} MB between 10 s and the end: {samples}")
    if min(c["flood_received"] for c in result["clients"]) == 0:
        fail("the flood never reached the clients: the test floods nothing")
    if not re.search(r"\d+ pauses for clients sending too fast", log):
        fail("the flooder was not slowed down: " + log[-400:])
    if not re.search(r"\b1 clients (disconnected for not reading|timed out)", log):
        fail("the client that never reads was not disconnected: " + log[-400:])
print("PASSED")
