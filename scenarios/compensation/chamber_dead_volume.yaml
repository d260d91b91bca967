# For `pta-harness compensate` (docs/compensation.md): the rig has 0.5 l of hoses beyond the chamber, which the
# paper's controller does not know. The moves of Fig. 7, the fast ones at T = 1.5 s: at 1 s the slower chamber
# saturates the valve on the last one, which no compensation can undo, and a smaller dead volume the diagnosis cannot
# tell from a volume error on these moves (refused_ambiguous_dead_volume). The loop's own check judges the gain; the
# scenario's checks keep both runs within the rig's range.
name: chamber_dead_volume
description: For pta-harness compensate. The rig has 0.5 l of hoses beyond the chamber; compensated, the paper's moves track within the limits.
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
  effects: {dead_volume: 5.0e-4}   # m^3
duration: 10.5
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
  - {at: 6.5, target: 0.026, duration: 1.5}
  - {at: 8.5, target: 0.018, duration: 1.5}
checks:
  - {check: travel_within, range: [0.012, 0.03]}   # m: the diagnosis needs the recording within the maps
  - {check: pressure_below, below: 90000}           # Pa
