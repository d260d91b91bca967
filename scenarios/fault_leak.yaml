# A leaking chamber: the position integrator holds the extra inflow the leak needs.
name: fault_leak
description: A leak of 2e-10 m^3/(s Pa) from the start; the slow moves still track within 0.2 mm.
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
  - {check: max_tracking_error, move: 1, below: 0.0002}
  - {check: max_tracking_error, move: 2, below: 0.0002}
  - {check: settle_time, move: 2, below: 0.5, band: 0.00002}
