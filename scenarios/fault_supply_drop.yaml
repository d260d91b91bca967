# The supply loses 30 % of its pressure during an inflation: the move lags, the integrator makes up the flow the
# controller's model expects from the full supply, and the move arrives. Limits about 2-3x what the run measures;
# without the drop the integrator holds about -1 Pa and integrator_mean fails.
name: fault_supply_drop
description: Supply pressure drops by 30 % at t = 1.0 s during the first slow move.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
duration: 5.0
emulator:
  pressure_noise: 20
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
injections:
  - {at: 1.0, kind: supply_loss, value: 0.3}
checks:
  - {check: integrator_mean, move: 1, range: [20, 100]}     # Pa; measured 45 (2.5-5 s)
  - {check: max_tracking_error, move: 1, below: 0.00025}    # m; measured 95 um
  - {check: settle_time, move: 1, below: 0.3, band: 0.00005} # s; measured 0.114
  - {check: pressure_below, below: 50000}                   # Pa; measured 44.4 kPa, 44.1 kPa at rest at 26 mm
