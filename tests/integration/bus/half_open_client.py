#!/usr/bin/python3
"""A half-open connection (issue 15: pta-bus kept them for ever): a client whose host vanishes without closing, as a
pulled cable or a lost power supply leaves it. Runs as root in a network namespace of its own (`unshare -n`,
tests/integration/CMakeLists.txt): pta-bus listens on one end of a veth pair, the client sits in a second namespace
on the other end, reaches raw mode and goes quiet; then its end of the link goes down. TCP keepalive (5 s idle,
probes 1 s apart; TCP_USER_TIMEOUT's 10 s decides when they have failed) must close the connection: pta-bus logs the
client as timed out within about 10 s (20 s allowed).
"""
import os
import re
import subprocess
import sys
import tempfile
import time

from rig_processes import BUILD, fail

BUS, CLIENT = "10.77.0.1", "10.77.0.2"


def sh(*command):
    subprocess.run(command, check=True)


if os.geteuid() != 0:
    sys.exit("FAILED: needs root (network namespaces); run through unshare -n as root")

folder = tempfile.mkdtemp(prefix="pta-half-open-")
sh("ip", "link", "set", "lo", "up")
sh("ip", "link", "add", "name", "bus0", "type", "veth", "peer", "name", "client0")
sh("ip", "addr", "add", f"{BUS}/24", "dev", "bus0")
sh("ip", "link", "set", "bus0", "up")
# The client's host: a second network namespace, held by a sleeping process.
host = subprocess.Popen(["unshare", "-n", "sleep", "120"])
time.sleep(0.2)
inside = ["nsenter", "-t", str(host.pid), "-n"]
sh("ip", "link", "set", "client0", "netns", str(host.pid))
sh(*inside, "ip", "link", "set", "lo", "up")
sh(*inside, "ip", "addr", "add", f"{CLIENT}/24", "dev", "client0")
sh(*inside, "ip", "link", "set", "client0", "up")

port_file = os.path.join(folder, "bus.port")
log = open(os.path.join(folder, "bus.log"), "w")
bus = subprocess.Popen([f"{BUILD}/bin/pta-bus", "--bind", BUS, "--port", "0", "--port-file", port_file], stdout=log,
                       stderr=subprocess.STDOUT)
try:
    for _ in range(100):
        if os.path.exists(port_file):
            break
        time.sleep(0.05)
    port = int(open(port_file).read())
    client_code = (f"import socket, time\ns = socket.create_connection(('{BUS}', {port}))\n"
                   "s.sendall(b'< open vcan0 >< rawmode >')\nprint(s.recv(64), flush=True)\ntime.sleep(60)\n")
    client = subprocess.Popen([*inside, "/usr/bin/python3", "-c", client_code], stdout=subprocess.PIPE, text=True)
    greeting = client.stdout.readline()
    if "hi" not in greeting:
        fail(f"the client did not reach the bus: {greeting!r}")
    time.sleep(0.5)
    sh(*inside, "ip", "link", "set", "client0", "down")  # the client's host is gone, without a FIN or RST
    cut = time.monotonic()
    closed_after = None
    while time.monotonic() - cut < 20:
        time.sleep(0.25)
        if re.search(r"\b1 clients timed out", open(log.name).read()):
            closed_after = time.monotonic() - cut
            break
    client.kill()
finally:
    bus.terminate()
    bus.wait(5)
    host.kill()
text = open(log.name).read()
print(f"half-open client closed by the bus after {closed_after:.1f} s" if closed_after is not None else
      "half-open client still connected after 20 s")
if closed_after is None:
    fail("pta-bus kept the half-open connection: " + text[-400:])
print("PASSED")
