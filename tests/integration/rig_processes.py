"""Starts pta-bus, pta-emulator and pta-controller as real processes for the integration tests, and stops them.

Every test gets its own bus on a free port. Frames are read with Debian's python3-can (socketcand interface).
"""
import contextlib
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ElementTree

import can

from pta_wire import decode, encode, frame_id

BUILD = os.environ.get("PTA_BUILD", "build/ci")
SOURCE = os.environ.get("PTA_SOURCE", ".")
PLANT = os.path.join(SOURCE, "scenarios/plants/pta200.yaml")
CONTROLLER = os.path.join(SOURCE, "scenarios/controllers/paper.yaml")

SENSOR, VALVE, MOTION, FEEDBACK = (frame_id(m) for m in ("Sensor", "ValveCommand", "MotionCommand", "MoveFeedback"))
STATUS_A, STATUS_B = frame_id("ControllerStatusA"), frame_id("ControllerStatusB")
EMULATOR_STATUS = frame_id("EmulatorStatus")
TEST_CONTROL, TEST_INJECT = frame_id("TestControl"), frame_id("TestInject")


def sensor_values(message):
    """(position in m, pressure in Pa, counter) of a Sensor frame."""
    sensor = decode(SENSOR, message.data)
    return sensor["Position"], sensor["Pressure"], int(sensor["SensorCounter"])


def sensor_counter(message):
    return int(decode(SENSOR, message.data)["SensorCounter"])


def motion_command(target_m, transition_s, move_id):
    data = encode("MotionCommand", TargetPosition=target_m, TransitionTime=transition_s, MoveId=move_id)
    return can.Message(arbitration_id=MOTION, is_extended_id=False, data=data)


def valve_command(v, counter, echo=0):
    data = encode("ValveCommand", SpoolPosition=v, ValveCounter=counter % 256, SensorCounterEcho=echo % 256)
    return can.Message(arbitration_id=VALVE, is_extended_id=False, data=data)


class Rig:
    """The processes of one run; use as a context manager so that no child outlives the test."""

    def __init__(self):
        self.processes = []
        self.folder = tempfile.mkdtemp(prefix="pta-it-")
        self.port = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for name, process, log in reversed(self.processes):
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
                try:
                    process.wait(5)
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
            log.close()

    def start(self, name, *args):
        log = open(os.path.join(self.folder, name + ".log"), "w")
        process = subprocess.Popen(list(args), stdout=log, stderr=subprocess.STDOUT)
        self.processes.append((name, process, log))
        return process

    def log(self, name):
        with open(os.path.join(self.folder, name + ".log")) as f:
            return f.read()

    def _serving(self, name, port_file):
        """Waits until process `name` has written the port it serves the bus on."""
        for _ in range(100):
            if os.path.exists(port_file):
                self.port = int(open(port_file).read())
                return
            time.sleep(0.05)
        sys.exit(f"{name} did not serve its bus: " + self.log(name))

    def bus(self):
        port_file = os.path.join(self.folder, "bus.port")
        self.start("bus", f"{BUILD}/bin/pta-bus", "--port", "0", "--port-file", port_file)
        self._serving("bus", port_file)
        return self.transport()

    def served_bus(self, *extra):
        """pta-emulator serving the bus itself (--serve-bus) instead of joining a pta-bus."""
        port_file = os.path.join(self.folder, "served.port")
        emulator = self.start("emulator", f"{BUILD}/bin/pta-emulator", PLANT, "--serve-bus", "127.0.0.1:0",
                              "--port-file", port_file, *extra)
        self._serving("emulator", port_file)
        return emulator

    def transport(self):
        return f"socketcand://127.0.0.1:{self.port}/vcan0"

    def emulator(self, *extra):
        return self.start("emulator", f"{BUILD}/bin/pta-emulator", PLANT, "--transport", self.transport(), *extra)

    def controller(self, controller_file=CONTROLLER, *extra):
        return self.start("controller", f"{BUILD}/bin/pta-controller", controller_file, "--transport",
                          self.transport(), *extra)

    def client(self):
        return can.Bus(interface="socketcand", host="127.0.0.1", port=self.port, channel="vcan0")


class HostJitter:
    """cyclictest (rt-tests) beside a real-time process, one priority above the emulator's loop (80) when the host
    grants real-time priorities, so that the loop cannot delay it: the periods a thread that only sleeps misses in the
    same window are the host's share of the misses."""

    def __init__(self, rig, duration_s, period_s=1e-3):
        self.period_us = round(period_s * 1e6)
        self.output = os.path.join(rig.folder, "cyclictest.txt")
        priority = ["-p", "81"] if subprocess.run(["chrt", "-f", "81", "true"]).returncode == 0 else []
        self.process = subprocess.Popen(["cyclictest", "-q", "-m", *priority, "-i", str(self.period_us), "-h", "100000",
                                         "-D", str(duration_s)], stdout=open(self.output, "w"), stderr=subprocess.STDOUT)

    def missed_periods(self):
        """Periods missed as the emulator counts them: each wake-up late by k whole periods misses k."""
        if self.process.wait(30) != 0:
            fail("cyclictest failed: " + open(self.output).read()[-600:])
        missed, text = 0, open(self.output).read()
        for line in text.splitlines():
            bucket = re.match(r"(\d+) (\d+)$", line)
            if bucket:
                missed += int(bucket[2]) * (int(bucket[1]) // self.period_us)
        overflows = re.search(r"# Histogram Overflows: (\d+)", text)
        if not overflows or int(overflows[1]):
            fail("cyclictest's histogram overflowed (a wake-up more than 0.1 s late) or did not print: " + text[-600:])
        return missed


def rss_mb(pid):
    """The resident memory of process `pid` in MB."""
    with open(f"/proc/{pid}/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return 0.0


class SensorStream(list):
    """Sensor frames in order, and the periods the emulator's loop missed itself meanwhile: the change of its
    EmulatorStatus Overruns (16 bits from byte 4, every 100 periods) between the first and the last it sent."""
    missed_periods = 0


def sensor_stream(client, count, within_s=10.0):
    """The next `count` Sensor frames `client` receives; fails if they take longer than `within_s`."""
    frames, deadline, overruns = SensorStream(), time.monotonic() + within_s, []
    while len(frames) < count:
        if time.monotonic() > deadline:
            fail(f"{len(frames)} of {count} sensor frames within {within_s} s")
        message = client.recv(0.5)
        if message is not None and message.arbitration_id == SENSOR:
            frames.append(message)
        elif message is not None and message.arbitration_id == EMULATOR_STATUS:
            overruns.append(decode(EMULATOR_STATUS, message.data)["Overruns"])
    frames.missed_periods = overruns[-1] - overruns[0] if overruns else 0
    return frames


def counter_gaps(frames):
    """Places where the Sensor frames' rolling counter does not step by one: frames lost between them."""
    return sum(1 for a, b in zip(frames, frames[1:]) if (sensor_counter(b) - sensor_counter(a)) % 256 != 1)


def check_sensor_stream(frames, label):
    """Every frame the emulator sent reached the client (its counter steps by one), at 1 kHz within 5 % in the bus's
    time stamps: a client that reads late on a loaded machine still sees the rate the bus passed the frames on. The
    periods the emulator's loop missed itself (the host stalled it; it skips them and keeps its sampling grid) are not
    the bus's doing: their time is taken off the span. Whether the loop missed too many is judged against cyclictest
    (HostJitter, integration.served_bus_under_load)."""
    gaps = counter_gaps(frames)
    missed = frames.missed_periods
    rate = (len(frames) - 1) / (frames[-1].timestamp - frames[0].timestamp - missed * 1e-3)
    print(f"{label}: {len(frames)} sensor frames, {gaps} gaps in their counter, {rate:.1f} per second in bus time"
          f" ({missed} periods the emulator missed itself taken off)")
    if gaps:
        fail(f"{label}: {gaps} sensor frames lost on the way to the client")
    if not 950 <= rate <= 1050:
        fail(f"{label}: sensor rate {rate:.1f} Hz in bus time, expected 1000 Hz within 5 %")


def junit_problem(junit):
    """Why `junit` is not valid JUnit by tests/junit/junit.xsd (xmllint), or "" when it is."""
    valid = subprocess.run(["xmllint", "--noout", "--schema", os.path.join(SOURCE, "tests/junit/junit.xsd"), junit],
                           capture_output=True, text=True)
    return "" if valid.returncode == 0 else valid.stderr.strip() or f"xmllint exited {valid.returncode}"


def junit_outcomes(out):
    """The testcases of `out`/junit.xml by name: (passed|failure|error|skipped, message); fails on invalid JUnit."""
    junit = os.path.join(out, "junit.xml")
    problem = junit_problem(junit)
    if problem:
        fail(f"{junit} is not valid JUnit: {problem}")
    cases = {}
    for case in ElementTree.parse(junit).getroot().iter("testcase"):
        kind = next((k for k in ("failure", "error", "skipped") if case.find(k) is not None), "passed")
        cases[case.get("name")] = (kind, case.find(kind).get("message") if kind != "passed" else "")
    return cases


def fail(message):
    print("FAILED:", message)
    sys.exit(1)


@contextlib.contextmanager
def quiet_python_can():
    """python-can logs a warning for every read that ends inside a frame; that is normal on a busy bus."""
    import logging
    logging.getLogger("can").setLevel(logging.ERROR)
    yield
