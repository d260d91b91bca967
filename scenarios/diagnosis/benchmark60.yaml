# The diagnosis benchmark (docs/performance.md): excitation.yaml's moves twice over, 60 s, with a leak and Coulomb
# friction hidden (remove emulator.effects for the clean minute).
name: diagnosis_benchmark60
description: A minute of closed-loop moves with a leak and Coulomb friction hidden, for the diagnosis benchmark.
plant: ../plants/pta200.yaml
controller: ../controllers/paper-antiwindup.yaml
clock: lockstep
initial_position: 0.018
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 11
  effects: {leak_conductance: 2.0e-10, coulomb_friction: 40}
duration: 60.0
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.020, duration: 1.0}
  - {at: 5.5, target: 0.030, duration: 1.5}
  - {at: 8.0, target: 0.0185, duration: 3.0}
  - {at: 12.0, target: 0.022, duration: 0.6}
  - {at: 14.0, target: 0.018, duration: 0.8}
  - {at: 16.0, target: 0.028, duration: 2.5}
  - {at: 20.0, target: 0.024, duration: 0.7}
  - {at: 22.0, target: 0.019, duration: 1.2}
  - {at: 25.0, target: 0.027, duration: 1.0}
  - {at: 27.5, target: 0.020, duration: 1.5}
  - {at: 30.5, target: 0.026, duration: 2.0}
  - {at: 33.5, target: 0.020, duration: 1.0}
  - {at: 35.5, target: 0.030, duration: 1.5}
  - {at: 38.0, target: 0.0185, duration: 3.0}
  - {at: 42.0, target: 0.022, duration: 0.6}
  - {at: 44.0, target: 0.018, duration: 0.8}
  - {at: 46.0, target: 0.028, duration: 2.5}
  - {at: 50.0, target: 0.024, duration: 0.7}
  - {at: 52.0, target: 0.019, duration: 1.2}
  - {at: 55.0, target: 0.027, duration: 1.0}
  - {at: 57.5, target: 0.020, duration: 1.5}
checks:
  - {check: travel_within, range: [0.012, 0.035]}
