# For `pta-harness compensate` (docs/compensation.md): the rig has 30 N of Coulomb friction with a 15 N breakaway
# peak (Stribeck friction), which the paper's controller does not know. Its stick-slip jumps are cut out of the
# diagnosis's segments (cut_breakaways, docs/diagnosis.md), which then names both levels; compensated, the controller
# feeds the friction forward along the reference and pushes a mass stuck at a hold toward its target. The moves of
# Fig. 7, the fast ones at T = 1 s so that the recording stays within the maps for the diagnosis.
name: friction_stribeck
description: For pta-harness compensate. The rig has 30 N of Coulomb friction with a 15 N breakaway; compensated, the paper's moves track within the limits.
compensation: gain   # what pta-harness compensate must find (docs/compensation.md)
cut_breakaways: true # the loop's diagnosis cuts stick-slip breakaways out of its segments
plant: ../plants/pta200.yaml
controller: ../controllers/paper.yaml
target: emulator
clock: lockstep
initial_position: 0.018
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 7
  effects: {coulomb_friction: 30, stribeck_friction: 15}   # N
duration: 10.0
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
  - {at: 6.5, target: 0.026, duration: 1.0}
  - {at: 8.5, target: 0.018, duration: 1.0}
checks:
  - {check: travel_within, range: [0.012, 0.03]}   # m: the diagnosis needs the recording within the maps
  - {check: pressure_below, below: 90000}           # Pa
