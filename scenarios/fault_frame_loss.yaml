# 5 % of the sensor frames lost on the bus: the controller sees the counter jump, keeps its time and tracks on.
name: fault_frame_loss
description: The paper's two slow moves with 5 % of the sensor frames dropped; tracking stays within 0.2 mm.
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
  - {check: max_tracking_error, move: 1, below: 0.0002}
  - {check: max_tracking_error, move: 2, below: 0.0002}
  - {check: travel_within, range: [0.005, 0.065]}
