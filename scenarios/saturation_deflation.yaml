# Saturation sweep, deflation: moves between 18 and 26 mm of shrinking T, each followed by a slow move back, against the
# emulated reference rig. Each T is judged by the same per-move checks; the verdict is the shortest T before the first
# failure, with the reason the next T fails. Deflation is limited by the exhaust, not the supply: the supply droop of
# paper_fig7 did not change a single check value here, so this scenario has no hidden effect (and so none to remove).
# Fields: docs/scenario-file.md. Units: SI.
name: saturation_deflation
description: >
  Deflation moves 26 -> 18 mm with T shrinking from 2 s to 0.7 s: the report states the shortest T that still tracks
  within 0.2 mm without overshoot, and why the next one fails.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 7
sweep:
  direction: deflation
  between: [0.018, 0.026]                                 # m
  durations: [2.0, 1.6, 1.3, 1.1, 1.0, 0.9, 0.8, 0.7] # s
  rest: 1.0                                               # s after each move
  return_duration: 2.0                                    # s, the move back (not judged)
  each_move:
    - {check: max_tracking_error, below: 0.0002}
    - {check: overshoot, below: 0.0001}
  shortest_at_most: 1.2   # s: deflation (exhaust to the atmosphere) is slower
checks:
  - {check: travel_within, range: [0.0165, 0.0265]}         # measured [16.992, 26.005] mm
  - {check: pressure_below, below: 90000}
