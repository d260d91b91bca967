#!/usr/bin/python3
"""Diagnosis against a recording that is not this project's: a rig simulated here in Python, independently of
model/ and emulator/ (the paper's eqs 1, 2, 7, 9 from the plant file's numbers; RK4 at 4 substeps per period; its own
friction law (Karnopp's: stick at rest, a breakaway fading exponentially with speed), leak law, fractional valve delay
and controller), written as a CSV recording. The diagnosis must hold up against these small model-form differences:
no cause where nothing is hidden, and the effect's candidate where one is. An effect no candidate holds (friction that
grows with the travel) must give the verdict unexplained, saying where the misfit remains: never none, never a cause
that fits.

Coulomb friction and five quantities of the plant file and the sensors, hidden their own way (a heavier load, a
smaller inflow conductance, hoses' dead volume, a pressure transducer's lag integrated in substeps, a position
sensor's 30 um of backlash), must be named with their value within 5 % and the extended model at the noise floor.
Every case has the one verdict it must give (VERDICT), and a cause case names its effect and no other. The leak is
named with its value but stays above the floor, and friction with a breakaway is named with both its levels, the
Coulomb level within 5 %, the breakaway within 20 % (unexplained, saying where the misfit remains, the next step
naming --cut-breakaways); the test holds them to that until the diagnosis explains them. With --cut-breakaways both
levels are named, the Coulomb level within 5 %, the breakaway not 20 % low (only the holds bound it, from below).
Stick-slip breakaways are found only where friction is hidden.

Mixtures (MIXTURES) hide two or three causes at once from different parts of the rig (load, valve, gas, sensors),
each in this rig's form (a larger or smaller exhaust path, a position sensor's low-pass integrated in substeps), and
must be named together, each within 10 %; one mixture holds a cause no candidate holds beside a table cause.
Every `unexplained` or `ambiguous` verdict must end with a next step: a family of effects to add, what to record and
how long, and how to tell each alternative set apart; `none` and `cause` with none.
gaps_1khz and gaps_500hz cut gaps of 2 to 50 periods out of a recording of a heavier load, at either rate.
supply_drift lets the supply pressure fall steadily: unexplained, the drift named with its rate.

usage: foreign_rig.py CASE OUT     CASE: none, friction, breakaway, leak, delay, position_friction, sensor_backlash,
                                         heavy_load, small_inflow, dead_volume, pressure_sensor_lag, or a
                                         mixture_* of MIXTURES, gaps_1khz, gaps_500hz, supply_drift"""
import json
import math
import os
import random
import re
import subprocess
import sys

BUILD, SOURCE = os.environ["PTA_BUILD"], os.environ["PTA_SOURCE"]
PLANT = f"{SOURCE}/scenarios/plants/pta200.yaml"
PERIOD, SUBSTEPS, G = 1e-3, 4, 9.80665


def number(text, key):
    return float(re.search(rf"^\s*{key}:\s*([-0-9.e+]+)", text, re.M).group(1))


def surface(text, name):
    block = re.search(rf"  {name}:\n(.*?)z_range", text, re.S).group(1)
    rows = [[float(x) for x in row.split(",")] for row in re.findall(r"- \[([^\]]+)\]", block)]
    return lambda z, p: sum(c * z ** i * p ** j for i, row in enumerate(rows) for j, c in enumerate(row))


text = open(PLANT).read()
force, volume = surface(text, "force"), surface(text, "volume")
mass, stiffness, damping = number(text, "mass"), number(text, "stiffness"), number(text, "damping")
chi, temperature = number(text, "polytropic_exponent"), number(text, "temperature")
ambient, density = number(text, "ambient_pressure"), number(text, "ambient_density")
supply, b, m_index = number(text, "supply_pressure"), number(text, "critical_ratio"), number(text, "subsonic_index")
c_max = 1.5e-8  # m^3/(s Pa), the plant file's C(1) = -C(-1), linear in v
R = 287.058


def psi(r):
    """ISO 6358 with a laminar branch above r = 0.999, as docs/background.md section 2 describes it."""
    if r <= b:
        return 1.0
    lam = 0.999
    if r <= lam:
        return (1.0 - ((r - b) / (1.0 - b)) ** 2) ** m_index
    at = (1.0 - ((lam - b) / (1.0 - b)) ** 2) ** m_index
    return at * (1.0 - r) / (1.0 - lam)


def valve_flow(v, p, supply_now):
    c = c_max * v
    if c >= 0.0:
        return c * density * supply_now * psi(p / supply_now)
    return c * density * p * psi(ambient / p)


def simulate(effects, seed, duration=30.0):
    coulomb, leak, delay = effects.get("friction", 0.0), effects.get("leak", 0.0), effects.get("delay", 0.0)
    growing = effects.get("position_friction", 0.0)  # N at the maps' top travel, 0 at their bottom (12 mm)
    breakaway = effects.get("breakaway", 0.0)  # N beyond the Coulomb level at rest
    breakaway_speed = effects.get("breakaway_speed", 1e-3)  # m/s over which the breakaway fades to 1/e
    backlash = effects.get("backlash", 0.0)  # m: the sensor's reading moves only once the travel pulls it
    true_mass = mass * (1.0 + effects.get("mass", 0.0))  # kg: a heavier load than the plant file's
    inflow_gain = 1.0 + effects.get("inflow", 0.0)  # of the supply path's conductance
    hoses = effects.get("dead_volume", 0.0)  # m^3 beyond the volume map
    pressure_lag = effects.get("pressure_lag", 0.0)  # s: the transducer's time constant, integrated in substeps
    exhaust_gain = 1.0 + effects.get("exhaust", 0.0)  # of the exhaust path's conductance
    position_filter = effects.get("position_filter", 0.0)  # s: the position sensor's low-pass, in substeps
    supply_drift = effects.get("supply_drift", 0.0)  # Pa/s: the supply pressure changing steadily during the recording
    supply_now = supply

    def rate(x, v, direction):
        z, zd, p_rel = x
        p = p_rel + ambient
        h = 1e-7
        vz = (volume(z + h, p_rel) - volume(z - h, p_rel)) / (2 * h)
        vp = (volume(z, p_rel + 100.0) - volume(z, p_rel - 100.0)) / 200.0
        if direction == 0.0:
            return (0.0, 0.0, pressure_rate(x, v, p, vz, vp))  # stuck
        friction = 0.0 if direction is None else -direction * resisting(z, zd)
        zdd = (force(z, p_rel) - stiffness * z - damping * zd + friction) / true_mass + G
        return (zd, zdd, pressure_rate(x, v, p, vz, vp))

    def pressure_rate(x, v, p, vz, vp):
        z, zd, p_rel = x
        flow = valve_flow(v, p, supply_now) * (inflow_gain if v > 0 else exhaust_gain) - leak * p_rel  # the leak laminar: in proportion to p_rel
        return chi * (flow * R * temperature - zd * p * vz) / (volume(z, p_rel) + hoses + chi * p * vp)

    # Friction of this rig's own form (Karnopp's): sliding, the Coulomb level (growing with the travel where hidden)
    # plus a breakaway that fades exponentially with the speed; at rest the mass sticks while the other forces stay
    # within the breakaway force. Its direction is fixed over a substep, from the substep's start (RK4's stages
    # switching it kicked a mass near rest to 1 mm/s), and a substep whose velocity crosses zero ends at rest there.
    def resisting(z, zd):
        return coulomb + growing * max(z - 0.012, 0.0) / 0.038 + breakaway * math.exp(-abs(zd) / breakaway_speed)

    def direction_of(x):
        """+1 or -1 sliding, 0 stuck, None without friction."""
        z, zd, p_rel = x
        if resisting(z, 0.0) == 0.0:
            return None
        if zd != 0.0:
            return math.copysign(1.0, zd)
        pull = force(z, p_rel) - stiffness * z + true_mass * G  # N: all but friction
        return math.copysign(1.0, pull) if abs(pull) > resisting(z, 0.0) else 0.0

    def substep(x, v, h):
        direction = direction_of(x)
        k1 = rate(x, v, direction)
        k2 = rate([a + 0.5 * h * k for a, k in zip(x, k1)], v, direction)
        k3 = rate([a + 0.5 * h * k for a, k in zip(x, k2)], v, direction)
        k4 = rate([a + h * k for a, k in zip(x, k3)], v, direction)
        after = [a + h / 6 * (p + 2 * q + 2 * r + s) for a, p, q, r, s in zip(x, k1, k2, k3, k4)]
        if direction and after[1] * direction < 0.0:
            after[1] = 0.0
        return after

    def rest_pressure(z):
        lo, hi = 1e4, 9e4
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if force(z, mid) < stiffness * z - mass * G else (lo, mid)
        return 0.5 * (lo + hi)

    moves = [(0.5, 0.026, 2.0), (3.5, 0.020, 1.0), (5.5, 0.030, 1.5), (8.0, 0.0185, 3.0), (12.0, 0.022, 0.6),
             (14.0, 0.018, 0.8), (16.0, 0.028, 2.5), (20.0, 0.024, 0.7), (22.0, 0.019, 1.2), (25.0, 0.027, 1.0),
             (27.5, 0.020, 1.5)]

    def reference(t):
        z = 0.018
        for at, target, length in moves:
            if t >= at:
                s = min((t - at) / length, 1.0)
                z = z + (target - z) * s * s * s * (10 - 15 * s + 6 * s * s)
        return z

    rng = random.Random(seed)
    z0 = 0.018
    x = [z0, 0.0, rest_pressure(z0)]
    integral, commands, rows = 0.0, [], []
    reading, sensed_p, filtered_z = x[0], x[2], x[0]
    for k in range(int(duration / PERIOD) + 1):
        t = k * PERIOD
        supply_now = supply + supply_drift * t
        reading = min(max(reading, filtered_z - backlash / 2), filtered_z + backlash / 2)
        z_meas = round((reading + rng.gauss(0, 1e-6)) / 1e-6) * 1e-6
        p_meas = round((sensed_p + rng.gauss(0, 20.0)) / 2.0) * 2.0
        z_ref = reference(t)
        integral += (z_ref - z_meas) * PERIOD
        p_ref = rest_pressure(z_ref) + 4e5 * (z_ref - z_meas) + 4e6 * integral
        v = max(-1.0, min(1.0, (p_ref - p_meas) / 4000.0))
        v = round(v * 32767) / 32767
        rows.append((t, v, z_meas, p_meas))
        commands.append(v)
        # The valve follows the command `delay` late, a fraction of a period included.
        lag = delay / PERIOD
        whole, fraction = int(lag), lag - int(lag)
        older = commands[max(k - whole - 1, 0)]
        newer = commands[max(k - whole, 0)]
        h = PERIOD / SUBSTEPS
        for s in range(SUBSTEPS):
            x = substep(x, older if (s + 0.5) * h < fraction * PERIOD else newer, h)
            if pressure_lag > 0.0:  # explicit Euler of p_sensed' = (p - p_sensed) / tau at each substep
                sensed_p += h / pressure_lag * (x[2] - sensed_p)
            if position_filter > 0.0:  # the same for the position sensor's filter
                filtered_z += h / position_filter * (x[0] - filtered_z)
        if pressure_lag == 0.0:
            sensed_p = x[2]
        if position_filter == 0.0:
            filtered_z = x[0]
    return rows


# Several causes at once, each in this rig's own form: the effects hidden, the verdict, and the candidates that must
# be named (each within 10 % of its value) with no other cause beside them. `unexplained` mixtures hold a cause no
# candidate holds beside a table cause, which must still be named.
MIXTURES = {
    "mixture_load_inflow": ({"mass": 0.2, "inflow": -0.23}, "cause",
                            {"mass_error": 0.2, "inflow_conductance_error": -0.23}),
    "mixture_light_load_position_filter_exhaust": (
        {"mass": -0.25, "position_filter": 0.01, "exhaust": 0.25}, "cause",
        {"mass_error": -0.25, "position_sensor_lag": 0.01, "exhaust_conductance_error": 0.25}),
    "mixture_dead_volume_pressure_lag": ({"dead_volume": 4e-4, "pressure_lag": 0.008}, "cause",
                                         {"dead_volume": 4e-4, "pressure_sensor_lag": 0.008}),
    "mixture_load_inflow_pressure_lag": ({"mass": 0.3, "inflow": -0.2, "pressure_lag": 0.01}, "cause",
                                         {"mass_error": 0.3, "inflow_conductance_error": -0.2,
                                          "pressure_sensor_lag": 0.01}),
    # A fractional delay is told from a spool lag only as ambiguous (as the delay case alone): the causes are named.
    "mixture_exhaust_delay": ({"exhaust": -0.3, "delay": 0.01}, "ambiguous",
                              {"exhaust_conductance_error": -0.3, "valve_delay": 0.01}),
    "mixture_load_position_friction": ({"mass": 0.25, "position_friction": 40.0}, "unexplained", {"mass_error": 0.25}),
}


def next_step_problems(d):
    """`unexplained` and `ambiguous` end with what to do: a family to add (or a split to try), what to record and for
    how long; other verdicts with nothing."""
    step = d.get("next_step", "")
    if d["verdict"] not in ("unexplained", "ambiguous"):
        return [f"a next step after verdict {d['verdict']}: {step!r}"] if step else []
    print(f"next step: {step}")
    problems = []
    if not re.search(r"record .*\d+ s or more", step):
        problems.append(f"the next step does not say what to record and how long: {step!r}")
    if d["verdict"] == "unexplained" and not re.search(r"add a candidate|fit the maps again|diagnose the first", step):
        problems.append(f"the next step names no family of effects to add: {step!r}")
    for a in d["alternatives"]:
        if f"to tell {a['replaces']} from {a['by']}, record" not in step:
            problems.append(f"the next step does not say how to tell {a['replaces']} from {a['by']}")
    return problems


def breakaway_problems(d, hidden):
    """Stick-slip breakaways are found only where friction is hidden, and where the replay leaves them unexplained the
    next step names --cut-breakaways, warning that the cut bounds the breakaway force from below only."""
    found = d["breakaways"]["count"]
    if not any(hidden.get(k) for k in ("friction", "breakaway", "position_friction")):
        return [f"{found} stick-slip breakaways found where no friction is hidden"] if found else []
    step = d.get("next_step", "")
    if d["verdict"] == "unexplained" and found >= 3 and not d["breakaways"]["cut"] \
            and "diagnose again with --cut-breakaways" not in step:
        return [f"{found} breakaways, unexplained, and the next step does not name --cut-breakaways: {step!r}"]
    if "--cut-breakaways" in step and "from below only" not in step:
        return [f"the next step names --cut-breakaways without its warning: {step!r}"]
    return []


def drift_problems(d):
    """Only a drift case may name a drift: any other would be a drift read into a model-form difference."""
    return [f"a drift named where none is hidden: {d['drift']}"] if d.get("drift") else []


def friction_level_problems(d, effects, label, bounded_above=True):
    """Both levels named: the Coulomb level within 5 %, the breakaway within 20 % (its law fades exponentially here,
    as a Gaussian in the candidate: the verdict stays unexplained, docs/diagnosis.md). With its jumps cut out of the
    segments only the holds judge the breakaway, which bound it from below only: then it must not be 20 % low."""
    found = {c["effect"]: c["value"] for c in d["causes"]}
    print(f"{label}: verdict {d['verdict']}, causes {found}, breakaways {d['breakaways']}")
    problems = []
    for name, value, within in (("coulomb_friction", effects["friction"], 0.05),
                                ("stribeck_friction", effects["breakaway"], 0.2)):
        low = value * (1.0 - within)
        high = value * (1.0 + within) if bounded_above or name != "stribeck_friction" else math.inf
        if not low <= found.get(name, 0.0) <= high:
            problems.append(f"{label}: {name} {found.get(name)}, hidden {value:g}: not within [{low:g}, {high:g}]")
    return problems


def cut_breakaway_problems(out, effects):
    """With --cut-breakaways both levels are named, the breakaways cut."""
    d = diagnose_recording(out, "diagnosis-cut", ["--cut-breakaways"])
    problems = [] if d["breakaways"]["cut"] and d["breakaways"]["count"] >= 3 else [
        f"--cut-breakaways: breakaways {d['breakaways']}: 3 or more, cut, expected"]
    problems += friction_level_problems(d, effects, "--cut-breakaways", bounded_above=False)
    for p in problems:
        print(f"FAILED: {p}")
    return problems


def documented_pair(a, b):
    return any(line.startswith("|") and f"`{a}`" in line and f"`{b}`" in line
               for line in open(f"{SOURCE}/docs/diagnosis.md"))


def mixture(case, out):
    hidden, verdict, named = MIXTURES[case]
    rows = simulate(hidden, seed=5)
    d = diagnose_rows(rows, out)
    found = {c["effect"]: c["value"] for c in d["causes"]}
    print(f"{case}: hidden {hidden}; verdict {d['verdict']}, causes {found}, remains {d.get('remains')!r}")
    failures = []
    if d["verdict"] != verdict:
        failures.append(f"verdict {d['verdict']}, {verdict} expected")
    if verdict in ("cause", "ambiguous") and sorted(found) != sorted(named):
        failures.append(f"causes {sorted(found)}, exactly {sorted(named)} expected")
    for name, value in named.items():
        if name not in found:
            failures.append(f"{name} not named")
        elif not abs(found[name] - value) <= 0.1 * abs(value):
            failures.append(f"{name} = {found[name]:.6g}, hidden {value:.6g}: not within 10 %")
    for a in d["alternatives"] if verdict != "unexplained" else []:  # a set that misses is not a claim
        if not documented_pair(a["replaces"], a["by"]):
            failures.append(f"{a['replaces']} replaced by {a['by']} fits as well: not a documented confounded pair")
    if verdict == "unexplained" and "misses by" not in d.get("remains", ""):
        failures.append(f"no account of what remains: {d.get('remains')!r}")
    failures += next_step_problems(d) + drift_problems(d) + breakaway_problems(d, hidden)
    for f in failures:
        print(f"FAILED: {case}: {f}")
    sys.exit(1 if failures else 0)


def diagnose_rows(rows, out):
    with open(f"{out}/recording.csv", "w") as f:
        f.write("t,v,z,p_rel\n")
        for row in rows:
            f.write(",".join(repr(x) for x in row) + "\n")
    return diagnose_recording(out, "diagnosis")


def diagnose_recording(out, folder, options=()):
    """Diagnoses OUT/recording.csv into OUT/FOLDER; its diagnosis.json."""
    run = subprocess.run([f"{BUILD}/bin/pta-harness", "diagnose", f"{out}/recording.csv", "--plant", PLANT, "--out",
                          f"{out}/{folder}", *options], capture_output=True, text=True, timeout=600)
    print(run.stdout.strip())
    if run.returncode != 0:
        sys.exit(f"FAILED: diagnose exit {run.returncode}: {run.stderr[-2000:]}")
    return json.load(open(f"{out}/{folder}/diagnosis.json"))


# A recorder that drops samples: a heavier load recorded at 1 kHz or 500 Hz, with gaps of 2 to 50 periods cut out
# (the first missing sample's index, how many). Diagnosed across them, each gap listed.
GAP_CASES = {"gaps_1khz": 1e-3, "gaps_500hz": 2e-3}
GAPS = [(1500, 2), (6000, 7), (9000, 20), (11000, 35), (13500, 50)]


def gapped(case, out):
    global PERIOD
    PERIOD = GAP_CASES[case]
    rows = simulate({"mass": 0.2}, seed=5)
    dropped = {k for first, count in GAPS for k in range(first, first + count)}
    d = diagnose_rows([row for k, row in enumerate(rows) if k not in dropped], out)
    listed = [(round(g["after_s"] / PERIOD) + 1, g["missing_samples"]) for g in d["gaps"]]
    found = {c["effect"]: c["value"] for c in d["causes"]}
    print(f"{case}: period {d['period_s']} s, gaps {listed}; verdict {d['verdict']}, causes {found}")
    failures = []
    if listed != GAPS:
        failures.append(f"gaps listed {listed}, cut {GAPS}")
    if d["verdict"] != "cause" or list(found) != ["mass_error"]:
        failures.append(f"verdict {d['verdict']}, causes {list(found)}: mass_error alone expected")
    elif not abs(found["mass_error"] - 0.2) <= 0.05 * 0.2:
        failures.append(f"mass_error {found['mass_error']:.6g}, hidden 0.2: not within 5 %")
    failures += next_step_problems(d) + drift_problems(d)
    for f in failures:
        print(f"FAILED: {case}: {f}")
    sys.exit(1 if failures else 0)


# A quantity that changes steadily during the recording (the supply pressure falling as a regulator drifts): the
# verdict unexplained, with the drift named in `remains` and diagnosis.json `drift`, its rate within 20 %.
DRIFT_CASES = {"supply_drift": ({"supply_drift": -1500.0}, "supply_pressure_offset", -1500.0)}


def drifting(case, out):
    hidden, effect, rate = DRIFT_CASES[case]
    d = diagnose_rows(simulate(hidden, seed=5), out)
    drift = d.get("drift") or {}
    print(f"{case}: hidden {hidden}; verdict {d['verdict']}, drift {drift}, remains {d.get('remains')!r}")
    failures = []
    if d["verdict"] != "unexplained":
        failures.append(f"verdict {d['verdict']}: unexplained with a drift expected")
    if drift.get("effect") != effect:
        failures.append(f"drift {drift.get('effect')}, {effect} expected")
    elif not abs(drift["rate_per_s"] - rate) <= 0.2 * abs(rate):
        failures.append(f"drift rate {drift['rate_per_s']:.6g} per s, hidden {rate:.6g}: not within 20 %")
    if f"a drift: {effect} goes from" not in d.get("remains", ""):
        failures.append(f"remains does not name the drift: {d.get('remains')!r}")
    failures += next_step_problems(d)
    for f in failures:
        print(f"FAILED: {case}: {f}")
    sys.exit(1 if failures else 0)


case, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
if case in MIXTURES:
    mixture(case, out)
if case in GAP_CASES:
    gapped(case, out)
if case in DRIFT_CASES:
    drifting(case, out)
effects = {"none": {}, "friction": {"friction": 40.0}, "breakaway": {"friction": 30.0, "breakaway": 12.0},
           "leak": {"leak": 7.5e-10},  # kg/(s Pa): about an orifice of 2e-10 m^3/(s Pa) at 40 kPa
           "delay": {"delay": 0.0065}, "position_friction": {"position_friction": 60.0},
           "sensor_backlash": {"backlash": 30e-6}, "heavy_load": {"mass": 0.2}, "small_inflow": {"inflow": -0.23},
           "dead_volume": {"dead_volume": 4e-4}, "pressure_sensor_lag": {"pressure_lag": 0.008}}[case]
d = diagnose_rows(simulate(effects, seed=5), out)
causes = [c["effect"] for c in d["causes"]]
expected = {"none": None, "friction": "coulomb_friction", "breakaway": "coulomb_friction", "leak": "leak_conductance", "delay": "valve_delay",
            "position_friction": "unexplained", "sensor_backlash": "position_sensor_backlash", "heavy_load": "mass_error",
            "small_inflow": "inflow_conductance_error", "dead_volume": "dead_volume",
            "pressure_sensor_lag": "pressure_sensor_lag"}[case]
# Hidden quantities of the plant file's and the sensors' whose value the diagnosis must find within 5 %.
HIDDEN = {"heavy_load": 0.2, "small_inflow": -0.23, "dead_volume": 4e-4, "pressure_sensor_lag": 0.008,
          "sensor_backlash": 30e-6}


# The verdict each case gives, at the fixed seed. The leak is named with its value but leaves the extended model above
# the floor (7 floors, most while holding), friction with a breakaway at 14 floors (its stick-slip jumps' timing is
# decided by each segment's noisy start, docs/diagnosis.md): the honest verdict is unexplained until the diagnosis
# explains them (issue 34). A valve delay of a fraction of a period is told from a spool lag only as ambiguous.
VERDICT = {"none": "none", "friction": "cause", "breakaway": "unexplained", "leak": "unexplained", "delay": "ambiguous",
           "position_friction": "unexplained", "sensor_backlash": "ambiguous", "heavy_load": "cause",
           "small_inflow": "cause", "dead_volume": "cause", "pressure_sensor_lag": "cause"}
if d["verdict"] != VERDICT[case]:
    print(f"FAILED: {case}: verdict {d['verdict']}, {VERDICT[case]} expected: {d.get('remains', '')}")
    sys.exit(1)
expected_causes = {"breakaway": ["coulomb_friction", "stribeck_friction"]}.get(case, [expected])
if expected not in (None, "unexplained") and causes != expected_causes:
    print(f"FAILED: {case}: causes {causes}, only {' and '.join(expected_causes)} expected")
    sys.exit(1)
if expected is None:
    ok = d["verdict"] == "none"
elif expected == "unexplained":
    ok = d["verdict"] == "unexplained" and re.search(r"misses by .* times its noise floor .*: most while \w+", d.get("remains", ""))
    print(f"{case}: {d.get('remains')}")
else:
    ok = bool(causes) and causes[0] == expected
    top = d["causes"][0] if causes else {}
    if ok and case == "friction":
        ok = abs(top["value"] - 40.0) <= 0.05 * 40.0
    if ok and case == "breakaway":
        problems = friction_level_problems(d, effects, "breakaway")
        for p in problems:
            print(f"FAILED: {p}")
        ok = not problems + cut_breakaway_problems(out, effects)
    if ok and case == "delay":
        ok = abs(top["value"] - 0.0065) <= 0.05 * 0.0065
    if case in HIDDEN:
        # Named first, or ambiguous with a documented partner (then its fit of the first round is the value).
        ambiguous = d["verdict"] == "ambiguous" and expected in d["ambiguous"] and len(d["ambiguous"]) <= 2 and all(
            documented_pair(expected, other) for other in d["ambiguous"] if other != expected)
        fit = top if ok else next((f for f in d["ranking"] if f["effect"] == expected), {}) if ambiguous else {}
        ok = bool(fit) and abs(fit["value"] - HIDDEN[case]) <= 0.05 * abs(HIDDEN[case]) and d["verdict"] != "unexplained"
        print(f"{case}: {expected} hidden {HIDDEN[case]}, found {fit.get('value')}")
for problem in next_step_problems(d) + drift_problems(d) + breakaway_problems(d, effects):
    print(f"FAILED: {case}: {problem}")
    ok = False
print(f"{case}: verdict {d['verdict']}, causes {d['causes']}: {'ok' if ok else 'FAILED'}")
sys.exit(0 if ok else 1)
