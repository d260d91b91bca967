#!/usr/bin/python3
"""Every enumerated value the code sends has a name in pta.dbc (issue 16): two recorded runs, paper_fig7 in lockstep
(TestControl, the controller's flags) and fault_sensor_dropout in real time (TestInject, the rig's heartbeat and
sensor flags), decoded through pta.dbc with Debian's python3-canmatrix, as a CAN tool would show them. A frame of an
id the DBC lacks, or a raw value of an enumerated signal without a name, fails; so does a run in which an enumerated
signal of the multi-valued kinds (TestCommand, InjectKind, RigState, ControllerState) never appears."""
import os
import subprocess
import sys

import canmatrix.formats

from rig_processes import BUILD, SOURCE, fail

RUNS = ["paper_fig7", "fault_sensor_dropout"]
MUST_SEE = {"TestCommand", "InjectKind", "RigState", "ControllerState"}

work = sys.argv[1]
db = canmatrix.formats.loadp_flat(os.path.join(SOURCE, "protocol/pta.dbc"))
named = {}  # signal -> the names seen
for scenario in RUNS:
    out = os.path.join(work, "value-names", scenario)
    run = subprocess.run([os.path.join(BUILD, "bin/pta-harness"), "run", os.path.join(SOURCE, "scenarios", scenario + ".yaml"),
                          "--out", out], capture_output=True, text=True, timeout=120)
    if run.returncode not in (0, 1):
        fail(f"{scenario}: pta-harness exited with {run.returncode}:\n{run.stderr}")
    with open(os.path.join(out, "frames.log")) as log:
        for number, line in enumerate(log, 1):
            can_id, data = line.split()[2].split("#")
            frame = db.frame_by_id(canmatrix.ArbitrationId(int(can_id, 16)))
            if frame is None:
                fail(f"{scenario}/frames.log:{number}: pta.dbc has no frame 0x{can_id}")
            for signal, value in frame.decode(bytearray.fromhex(data)).items():
                if not value.signal.values:
                    continue
                if int(value.raw_value) not in value.signal.values:
                    fail(f"{scenario}/frames.log:{number}: {frame.name}.{signal} = {value.raw_value} has no name in pta.dbc")
                named.setdefault(signal, set()).add(value.named_value)
enumerated = {s.name for f in db.frames for s in f.signals if s.values}
for signal in sorted(named):
    print(f"{signal}: {', '.join(sorted(named[signal]))}")
print(f"{len(named)} of {len(enumerated)} enumerated signals sent, every value named; never sent: "
      f"{', '.join(sorted(enumerated - set(named)))}")
if missing := MUST_SEE - set(named):
    fail(f"never sent in {RUNS}: {', '.join(sorted(missing))}")
