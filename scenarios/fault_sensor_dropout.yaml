# The sensor goes silent for 50 ms in the middle of a move: past its 20 ms timeout the controller closes the valve,
# and when the sensor returns it catches up with the reference.
name: fault_sensor_dropout
description: A 50 ms sensor dropout at t = 1.5 s, mid-move; the controller holds the air (about 0.33 mm behind), then recovers.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
clock: real_time   # the controller notices a silent sensor by its own clock
duration: 4.0
emulator:
  pressure_noise: 20
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
injections:
  - {at: 1.5, kind: sensor_dropout, value: 0.05}
checks:
  - {check: max_tracking_error, move: 1, below: 0.0005}
  - {check: settle_time, move: 1, below: 0.5, band: 0.00005}
  - {check: travel_within, range: [0.005, 0.065]}
