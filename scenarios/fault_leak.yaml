# A leaking chamber: the position integrator holds the extra inflow the leak needs. Limits about 2-3x what the run
# measures (docs/scenario-file.md); without the leak the integrator holds about -1 Pa and integrator_mean fails.
name: fault_leak
description: A leak of 2e-10 m^3/(s Pa) from the start; the integrator holds its flow (about 31 Pa) and the slow moves track within 10 um.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
duration: 6.0
emulator:
  pressure_noise: 20
  effects: {leak_conductance: 2.0e-10}
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
  - {at: 3.5, target: 0.018, duration: 2.0}
checks:
  - {check: integrator_mean, move: 1, range: [15, 60]}      # Pa; measured 31 (2.5-3.5 s)
  - {check: max_tracking_error, move: 1, below: 0.000009}   # m; measured 3 um
  - {check: max_tracking_error, move: 2, below: 0.00001}    # measured 4 um
  - {check: settle_time, move: 2, below: 0.003, band: 0.00002} # s; measured 0 (the 1 ms period)
