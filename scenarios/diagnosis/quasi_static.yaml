# A quasi-static recording around one operating point (docs/diagnosis.md, confounded pairs): slow 1 mm moves about
# 22 mm, 20 s. In such data stiffness_error and force_gain only shift the rest position alike;
# tests/integration/diagnosis/diagnosis.py hides one and requires the verdict `ambiguous` naming both.
name: diagnosis_quasi_static
description: Slow 1 mm moves about 22 mm for diagnosis; no checks beyond the travel.
plant: ../plants/pta200.yaml
controller: ../controllers/paper-antiwindup.yaml
clock: lockstep
initial_position: 0.022
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 11
duration: 20.0
moves:
  - {at: 1.0, target: 0.0225, duration: 3.0}
  - {at: 6.0, target: 0.0215, duration: 3.0}
  - {at: 11.0, target: 0.0225, duration: 3.0}
  - {at: 16.0, target: 0.0215, duration: 3.0}
checks:
  - {check: travel_within, range: [0.012, 0.035]}
