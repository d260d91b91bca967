#!/usr/bin/python3
"""The paper's Fig. 7 closed loop as a control engineer would write it in Python with SciPy: the plant (eqs 1, 2, 7,
9 with the reference rig's numbers from its plant file and the scenario's 10 % supply droop) integrated by
solve_ivp over every 1 ms control period with the valve held, and the paper's controller (flatness-based
feedforward, P on pressure, I on position, valve inversion) stepped once a period on the sensor's reading,
quantised as the wire quantises it (1 um, 1 Pa, spool steps of 1/32767). No noise: the peer and the harness must
agree sample by sample (bench/peers/compare checks it).

usage: paper_fig7.py PLANT OUT.csv      writes t_s, z_m, p_rel_Pa, v per period"""
import math
import sys

import numpy as np
import yaml
from scipy.integrate import solve_ivp

G = 9.80665
PERIOD = 1e-3  # s
DURATION = 10.0  # s
Z0 = 0.018  # m
MOVES = [(0.5, 0.026, 2.0), (3.5, 0.018, 2.0), (6.5, 0.026, 0.5), (8.5, 0.018, 0.5)]  # at (s), target (m), T (s)
DROOP = 0.1  # the rig's supply droop at full inflow, unknown to the controller
K_P, K_I = 1.0e-6, 1.0e7  # kg/(s Pa), Pa/(m s)
P_REL_MAX = 90000.0  # Pa: no filling above
INTEGRATOR_LIMIT = 1e5  # Pa of pressure reference the integrator may hold

plant = yaml.safe_load(open(sys.argv[1]))
force_c = np.array(plant["maps"]["force"]["coefficients"])  # [i][j]: z^i p^j
volume_c = np.array(plant["maps"]["volume"]["coefficients"])
p_lo, p_hi = plant["maps"]["force"]["p_rel_range"]
m1, k1, d1 = (plant["load"][k] for k in ("mass", "stiffness", "damping"))
gas, valve = plant["gas"], plant["valve"]
chi, T, p_a, rho_a = gas["polytropic_exponent"], gas["temperature"], gas["ambient_pressure"], gas["ambient_density"]
R = gas.get("gas_constant", 287.058)
p_s, b = valve["supply_pressure"], valve["critical_ratio"]
m_index, lam = valve.get("subsonic_index", 0.5), valve.get("laminar_ratio", 0.999)
v_table, c_table = np.array(valve["conductance"]["position"]), np.array(valve["conductance"]["value"])


def surface(c, z, p):
    """Value, d/dz, d/dp of sum c_ij z^i p^j."""
    zi = np.array([z ** i for i in range(c.shape[0])])
    pj = np.array([p ** j for j in range(c.shape[1])])
    dzi = np.array([i * z ** (i - 1) if i else 0.0 for i in range(c.shape[0])])
    dpj = np.array([j * p ** (j - 1) if j else 0.0 for j in range(c.shape[1])])
    return zi @ c @ pj, dzi @ c @ pj, zi @ c @ dpj


def psi(r):
    """ISO 6358 flow function with its laminar line near r = 1."""
    if r <= b:
        return 1.0
    if r <= lam:
        return (1.0 - ((r - b) / (1.0 - b)) ** 2) ** m_index
    return (1.0 - ((lam - b) / (1.0 - b)) ** 2) ** m_index * (1.0 - r) / (1.0 - lam)


def mass_flow(c, p, supply):
    """kg/s into the chamber at conductance c (m^3/(s Pa)) and chamber pressure p (Pa absolute)."""
    if c > 0.0:
        up, down = supply, p
    else:
        up, down = p, p_a
    if up <= down:  # flow reverses: from the higher pressure
        up, down, c = down, up, -c
    return c * rho_a * up * psi(down / up)


def rig(t, x, v):
    z, zd, p_rel = x
    p = p_rel + p_a
    force = max(surface(force_c, z, p_rel)[0], 0.0)
    volume, v_z, v_p = surface(volume_c, z, p_rel)
    c = np.interp(v, v_table, c_table)
    supply = max(p_s * (1.0 - DROOP * max(v, 0.0)), p_a)
    zdd = (force - k1 * z - d1 * zd) / m1 + G
    pd = chi * (mass_flow(c, p, supply) * R * T - zd * p * v_z) / (volume + chi * p * v_p)
    return [zd, zdd, pd]


def reference(t):
    """y_d and its first three derivatives: the 7th-order polynomial of each move."""
    y, start = Z0, Z0
    for at, target, length in MOVES:
        if t < at:
            break
        start, y = y, target
        if t < at + length:
            s, span = (t - at) / length, target - start
            shape = [35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7, 140 * s**3 - 420 * s**4 + 420 * s**5 - 140 * s**6,
                     420 * s**2 - 1680 * s**3 + 2100 * s**4 - 840 * s**5, 840 * s - 5040 * s**2 + 8400 * s**3 - 4200 * s**4]
            return [start + span * shape[0]] + [span * shape[n] / length**n for n in (1, 2, 3)]
    return [y, 0.0, 0.0, 0.0]


def pressure_for(z, force):
    """F(z, p) = force for p on the maps' range (the force is quadratic in p)."""
    a = [sum(force_c[i][j] * z**i for i in range(force_c.shape[0])) for j in range(3)]
    f_at = lambda p: max(0.0, (a[2] * p + a[1]) * p + a[0])
    if force <= f_at(p_lo):
        return p_lo, False
    if force >= f_at(p_hi):
        return p_hi, False
    return (-a[1] + math.sqrt(a[1] ** 2 - 4 * a[2] * (a[0] - force))) / (2 * a[2]), True


def feedforward(y):
    """Eqs (14)-(19): the desired pressure and the mass flow that tracks y_d'''."""
    force = m1 * (y[2] - G) + d1 * y[1] + k1 * y[0]
    p_d, ok = pressure_for(y[0], force)
    p = p_d + p_a
    f, f_z, f_p = surface(force_c, y[0], p_d)
    volume, v_z, v_p = surface(volume_c, y[0], p_d)
    capacity = chi / (volume + chi * p * v_p)
    f1 = (max(f, 0.0) - k1 * y[0] - d1 * y[1]) / m1 + G
    f2 = -y[1] * p * v_z * capacity
    alpha = ((f_z - k1) * y[1] - d1 * f1 + f_p * f2) / m1
    beta = f_p * R * T * capacity / m1
    return p_d, ((y[3] - alpha) / beta if ok else 0.0)


def invert_valve(z, p_rel, u):
    """The spool position that gives mass flow u at the measured state, and whether the valve saturates."""
    p = p_rel + p_a
    u_max, u_min = mass_flow(c_table[-1], p, p_s), mass_flow(c_table[0], p, p_s)
    if u >= u_max and u > 0.0:
        return 1.0
    if u <= u_min and u < 0.0:
        return -1.0
    if u == 0.0:
        return 0.0
    port = u_max / c_table[-1] if u > 0.0 else u_min / c_table[0]
    return float(np.interp(u / port, c_table, v_table))


def rest_pressure(z):
    return pressure_for(z, k1 * z - m1 * G)[0]


x = [Z0, 0.0, rest_pressure(Z0)]
integral = 0.0
rows = []
for k in range(int(round(DURATION / PERIOD)) + 1):
    t = k * PERIOD
    z_read, p_read = round(x[0] * 1e6) * 1e-6, float(round(x[2]))
    y = reference(t)
    p_d, u_ff = feedforward(y)
    u = u_ff + K_P * (p_d + K_I * integral - p_read)
    v = invert_valve(z_read, p_read, u)
    integral = min(max(integral + (PERIOD if k else 0.0) * (y[0] - z_read), -INTEGRATOR_LIMIT / K_I),
                   INTEGRATOR_LIMIT / K_I)
    if p_read > P_REL_MAX and v > 0.0:
        v = 0.0
    v = round(min(max(v, -1.0), 1.0) * 32767) / 32767
    rows.append((t, z_read, p_read, v))
    x = solve_ivp(rig, (t, t + PERIOD), x, args=(v,), rtol=1e-6, atol=[1e-9, 1e-7, 1e-2]).y[:, -1]

with open(sys.argv[2], "w") as out:
    out.write("t_s,z_m,p_rel_Pa,v\n")
    out.writelines(f"{t!r},{z!r},{p!r},{v!r}\n" for t, z, p, v in rows)
