# The paper's controller (section 5) on the reference rig: flatness-based feedforward, P on pressure, I on position,
# with back-calculation anti-windup through the realisable pressure reference (docs/background.md section 5). Fields: docs/controller-file.md. Units: SI.
model: ../plants/pta200.yaml   # plant file the feedforward and the valve inversion use
control_period: 0.001          # s: one step per sensor frame at 1 kHz
gains:
  pressure: 1.0e-6             # k_p in kg/(s Pa): 1 g/s per kPa of pressure error
  integral: 1.0e7              # k_I in Pa/(m s): 10 kPa of pressure reference per mm s of position error
anti_windup:
  mode: back_calculation
  tracking_time: 0.05          # s: how fast the integrator unwinds to the realisable pressure reference
feasibility_threshold: 0.8     # warn when u_ff needs more than 80 % of the valve's flow (the paper's rule)
limits:
  p_rel_max: 90000             # Pa: no filling above
  travel: [0.005, 0.065]       # m: motion targets outside are refused; no filling above, no venting below
  sensor_timeout: 0.02         # s without a valid sensor frame before the valve goes to timeout_valve
  timeout_valve: 0             # closed: hold the air in
  emergency_valve: -1          # vent fully: release the force
