# Saturation sweep, inflation: moves between 18 and 26 mm of shrinking T, each followed by a slow move back, against the
# emulated reference rig (its supply droops as in paper_fig7). Each T is judged by the same per-move checks; the
# verdict is the shortest T before the first failure, with the reason the next T fails. Fields:
# docs/scenario-file.md. Units: SI.
name: saturation_inflation
description: >
  Inflation moves 18 -> 26 mm with T shrinking from 1.5 s to 0.35 s: the report states the shortest T that still tracks
  within 0.2 mm without overshoot, and why the next one fails.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 7
  effects: {supply_droop: 0.1}
sweep:
  direction: inflation
  between: [0.018, 0.026]                                 # m
  durations: [1.5, 1.0, 0.8, 0.7, 0.6, 0.55, 0.5, 0.45, 0.4, 0.35] # s
  rest: 1.0                                               # s after each move
  return_duration: 2.0                                    # s, the move back (not judged)
  each_move:
    - {check: max_tracking_error, below: 0.0002}
    - {check: overshoot, below: 0.0001}
  shortest_at_most: 0.6   # s: the paper's controller must track inflation moves this fast
  shortest_at_least: 0.5  # s: and the rig's drooping supply must stop it there (without the droop 0.45 s passes)
checks:
  - {check: travel_within, range: [0.0175, 0.027]}          # measured [17.995, 26.283] mm
  - {check: pressure_below, below: 90000}
