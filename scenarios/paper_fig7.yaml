# The paper's Fig. 7 experiment against the emulated reference rig: four moves between 18 and 26 mm, T = 2, 2, 0.5,
# 0.5 s, with the paper's controller (no anti-windup). Fields: docs/scenario-file.md. Units: SI.
name: paper_fig7
description: >
  Moves 1-2 (T = 2 s) track within 0.2 mm without saturating the valve; moves 3-4 (T = 0.5 s) saturate it, and
  move 4 (deflation) deviates and overshoots because the position integrator winds up.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
target: emulator
clock: lockstep
initial_position: 0.018
emulator:
  position_noise: 1.0e-6   # m
  pressure_noise: 20       # Pa
  seed: 7
  # The rig's supply line droops 10 % at full inflow, which the controller's model does not know. With the exact
  # model move 3 needs 93 % of the valve's flow; with the droop it saturates, as on the paper's rig.
  effects: {supply_droop: 0.1}
duration: 10.0
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
  - {at: 6.5, target: 0.026, duration: 0.5}
  - {at: 8.5, target: 0.018, duration: 0.5}
checks:
  - {check: max_tracking_error, move: 1, below: 0.00002}    # m; measured 7 um (limits within 3x: docs/scenario-file.md)
  - {check: max_tracking_error, move: 2, below: 0.000015}   # measured 5 um
  - {check: saturated, move: 1, expected: false}
  - {check: saturated, move: 2, expected: false}
  - {check: saturated, move: 3, expected: true}
  - {check: saturated, move: 4, expected: true}
  - {check: overshoot, move: 4, above: 0.0007}              # m; measured 2.07 mm: the wind-up shows
  - {check: travel_within, range: [0.015, 0.0275]}          # measured [15.933, 26.044] mm
  - {check: pressure_below, below: 90000}
