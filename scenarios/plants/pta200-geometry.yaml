# pta200, geometry model: a 200 x 200 mm single-chamber PTA on the paper's rig, with maps computed from the chamber's
# geometry (circular arcs with fabric strain, docs/background.md section 3). This is the reference rig's "truth": the grid that
# pta200.yaml's polynomial maps are fitted to is sampled from it. Where each number comes from: docs/reference-rig.md.
# Units: SI (m, Pa absolute unless named p_rel, kg, N, s, K).
maps:
  kind: geometry
  width: 0.2          # m, w
  length: 0.2         # m, L0 (free length along the pull)
  chambers: 1
  strain: 1.2e-6      # 1/Pa, Ce: gives F(z = 0, p_rel = 0.7 bar) = 3457 N
  dead_volume: 2.0e-5 # m^3, 20 ml of tube and fittings
  max_pressure: 1.0e5 # Pa relative, top of the declared range
load:
  mass: 10            # kg, m1
  stiffness: 40000    # N/m, k1
  damping: 400        # N s/m, d1
gas:
  polytropic_exponent: 1.2
  temperature: 293.15     # K
  ambient_pressure: 101325 # Pa
  ambient_density: 1.204  # kg/m^3, dry air at 20 degC and 101325 Pa
valve:
  supply_pressure: 250000 # Pa absolute
  critical_ratio: 0.528   # b of an ideal nozzle
  subsonic_index: 0.5
  laminar_ratio: 0.999
  conductance:            # C(v) in m^3/(s Pa), linear, no dead band
    position: [-1, 0, 1]
    value: [-1.5e-8, 0, 1.5e-8]
