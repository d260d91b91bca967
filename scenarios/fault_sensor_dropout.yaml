# The sensor goes silent for 50 ms in the middle of a move: past its 20 ms timeout the controller closes the valve,
# and when the sensor returns it catches up with the reference. Limits about 1.5-4x what the run measures (it runs in
# real time: under load the start moves the rest by a few um); without the dropout sensor_frames_lost counts 0 and
# fails.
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
  - {check: sensor_frames_lost, range: [25, 100]}           # measured 50: 50 ms at 1 kHz
  - {check: max_tracking_error, move: 1, below: 0.0005}     # m; measured 0.33 mm, the air held for 30 ms
  - {check: settle_time, move: 1, below: 0.003, band: 0.00005} # s; measured 0, also under CI load
  - {check: travel_within, range: [0.01797, 0.02603]}       # measured [17.998, 26.004] mm idle, [17.993, 26.006] under CI load
