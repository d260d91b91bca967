# The rig path under qemu (tests/vcan/init): the paper's slow moves (Fig. 7, moves 1 and 2) on a rig on vcan0,
# pta-emulator without --test-mode standing in for it. Control in real time under qemu without KVM measures the host
# (docstring of check-exchange.py: one run tracked within 3.2 mm, another's pressure reached the stand-in's relief
# valve, 120 kPa), so the one check is the travel's, and the tracking and the pressure are reported;
# tests/integration/rig_path.py judges tracking on the host. Units: SI.
name: rig_slow_moves
description: the paper's slow moves on a rig on vcan0 (a stand-in pta-emulator without test mode)
plant: scenarios/plants/pta200.yaml
controller: scenarios/controllers/paper.yaml
target: rig
rig_transport: socketcan:vcan0
duration: 6.5
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
checks:
  - {check: travel_within, range: [0.005, 0.065]}
