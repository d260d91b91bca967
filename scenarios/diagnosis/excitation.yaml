# A recording for diagnosis (docs/diagnosis.md): 30 s of closed-loop moves of several durations (0.6-3 s) and
# amplitudes (2-14 mm), up and down, with holds between them, sensor noise on. tests/integration/diagnosis/diagnosis.py hides an
# effect in it (emulator.effects) and asks `pta-harness diagnose` to find it from signals.csv.
name: diagnosis_excitation
description: Closed-loop moves of several durations and amplitudes for diagnosis; no checks beyond the travel.
plant: ../plants/pta200.yaml
controller: ../controllers/paper-antiwindup.yaml
clock: lockstep
initial_position: 0.018
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 11
duration: 30.0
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
checks:
  - {check: travel_within, range: [0.012, 0.035]}
