# The supply loses 30 % of its pressure during an inflation: the valve saturates sooner and the move lags, but the
# controller stays bounded and arrives once the remaining supply suffices.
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
  - {at: 1.0, kind: supply_drop, value: 0.3}
checks:
  - {check: max_tracking_error, move: 1, below: 0.0003}
  - {check: settle_time, move: 1, below: 0.5, band: 0.00005}
  - {check: pressure_below, below: 90000}
