# 5 % of the sensor frames lost on the bus: the controller sees the counter jump, keeps its time and tracks on.
# Limits about 2-3x what the run measures; without the loss sensor_frames_lost counts 0 and fails.
name: fault_frame_loss
description: The paper's two slow moves with 5 % of the sensor frames dropped (about 300 of 6000); tracking stays within 10 um.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
duration: 6.0
emulator:
  pressure_noise: 20
  seed: 3
  effects: {drop_probability: 0.05}
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
checks:
  - {check: sensor_frames_lost, range: [150, 600]}          # measured 315
  - {check: max_tracking_error, move: 1, below: 0.000009}   # m; measured 3 um
  - {check: max_tracking_error, move: 2, below: 0.000009}   # measured 3 um
  - {check: travel_within, range: [0.017995, 0.026005]}     # measured [17.998, 26.002] mm
