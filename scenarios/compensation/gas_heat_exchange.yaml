# For `pta-harness compensate` (docs/compensation.md): the rig has a gas exchanging heat with the wall (1.5 s), which the paper's controller does
# not know. The moves of Fig. 7, the fast ones at T = 1 s so that the recording stays within the maps for the
# diagnosis. The loop's own check judges the gain (docs/compensation.md); the scenario's checks keep both runs
# within the rig's range.
name: gas_heat_exchange
description: For pta-harness compensate. The rig has a gas exchanging heat with the wall (1.5 s); compensated, the paper's moves track within the limits.
compensation: gain   # what pta-harness compensate must find (docs/compensation.md)
plant: ../plants/pta200.yaml
controller: ../controllers/paper.yaml
target: emulator
clock: lockstep
initial_position: 0.018
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 7
  effects: {heat_time_constant: 1.5}
duration: 10.0
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
  - {at: 6.5, target: 0.026, duration: 1.0}
  - {at: 8.5, target: 0.018, duration: 1.0}
checks:
  - {check: travel_within, range: [0.012, 0.03]}   # m: the diagnosis needs the recording within the maps
  - {check: pressure_below, below: 90000}           # Pa
