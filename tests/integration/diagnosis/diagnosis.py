#!/usr/bin/python3
"""Diagnosis must find an effect hidden in a recording. A closed-loop run (pta-harness run --inproc: pta-controller's
node against pta-emulator's rig, sensor noise and quantisation on) of scenarios/diagnosis/excitation.yaml with the
effect hidden at a magnitude drawn from a seeded range, then `pta-harness diagnose` of its signals.csv with only the
nominal plant.

usage: diagnosis.py effect NAME OUT      the hidden effect is the one cause, verdict cause (or ambiguous in a
                                         documented confounded pair of 2: the extended model at the floor), no
                                         other cause named, its value within 5 % (offsets: or 1 noise sigma; the docs
                                         report at most 2.3 %), validation RMS z down at least 50 %
       diagnosis.py stribeck OUT         Coulomb and Stribeck friction hidden: coulomb_friction named between the
                                         two levels, unexplained; with --cut-breakaways both named (Coulomb
                                         within 3 %, Stribeck 10 %), cause
       diagnosis.py none OUT             no effect, 10 noise seeds: verdict none in at least 9
       diagnosis.py two OUT              a leak and Coulomb friction at once: both named and nothing else, within
                                         5 %, from signals.csv and from the run's frames.log alike
       diagnosis.py mixture A,B[,C] OUT  the effects A, B (and C) hidden at once, each at a seeded magnitude (-A: below
                                         its nominal value): verdict cause (ambiguous only in documented
                                         confounded pairs), exactly these named, each within 10 %
       diagnosis.py gaps OUT             a leak and a heavier load, with 5 gaps of 3 to 50 samples cut out of signals.csv
                                         and out of frames.log: both named within 5 %, every gap listed
       diagnosis.py extended OUT         the extended plant.yaml as the emulator's plant reproduces the recording
       diagnosis.py quasi_static OUT     stiffness_error around one operating point: ambiguous with force_gain
Seeds are fixed (CI); PTA_DIAGNOSIS_SEED=random draws one and prints it, PTA_DIAGNOSIS_SEED=N repeats it."""
import json
import math
import os
import random
import subprocess
import sys

BUILD = os.environ["PTA_BUILD"]
SOURCE = os.environ["PTA_SOURCE"]
HARNESS = f"{BUILD}/bin/pta-harness"
PLANT = f"{SOURCE}/scenarios/plants/pta200.yaml"
POSITION_NOISE, PRESSURE_NOISE = 1e-6, 20.0  # m, Pa: the excitation scenario's sensor



def declared_magnitudes():
    """Each candidate's off value and the magnitudes its declaration has the tests hide it at (emulator/conditions.hpp),
    as pta-test-candidates prints them, in the units of emulator.effects (docs/scenario-file.md)."""
    listed = subprocess.run([f"{BUILD}/bin/pta-test-candidates"], capture_output=True, text=True, check=True).stdout
    return {c["name"]: c for c in map(json.loads, listed.splitlines())}


MAGNITUDES = declared_magnitudes()


def seed_for(name):
    chosen = os.environ.get("PTA_DIAGNOSIS_SEED", "")
    seed = random.SystemRandom().randrange(1 << 31) if chosen == "random" else int(chosen or 1)
    print(f"seed {seed} (repeat with PTA_DIAGNOSIS_SEED={seed})")
    return seed * 1000 + sum(map(ord, name))


def draw(name, rng):
    """The off value plus a magnitude drawn from the declaration's, of a drawn sign where it may have either."""
    declared = MAGNITUDES[name]
    lo, hi = declared["lowest"], declared["highest"]
    value = lo + (hi - lo) * rng.random()
    if declared["either_sign"] and rng.random() < 0.5:
        value = -value
    return declared["nominal"] + value


def record(out, effects, seed=11, plant=PLANT, scenario="excitation", inproc=True):
    """Runs a scenario of scenarios/diagnosis with `effects` hidden; returns the signals.csv path."""
    os.makedirs(out, exist_ok=True)
    text = open(f"{SOURCE}/scenarios/diagnosis/{scenario}.yaml").read()
    text = text.replace("../plants/pta200.yaml", plant).replace("../controllers/", f"{SOURCE}/scenarios/controllers/")
    inline = ", ".join(f"{k}: {v!r}" for k, v in effects.items())
    text = text.replace("  seed: 11", f"  seed: {seed}" + (f"\n  effects: {{{inline}}}" if effects else ""))
    scenario = os.path.join(out, "scenario.yaml")
    open(scenario, "w").write(text)
    run = subprocess.run([HARNESS, "run", *(["--inproc"] if inproc else []), scenario, "--out", f"{out}/run"],
                         capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        sys.exit(f"FAILED: the recording run failed (exit {run.returncode}): {run.stderr[-2000:]}")
    return f"{out}/run/signals.csv"


def diagnose(recording, out, plant=PLANT, options=()):
    run = subprocess.run([HARNESS, "diagnose", recording, "--plant", plant, "--out", out, *options],
                         capture_output=True, text=True, timeout=600)
    print(run.stdout.strip())
    if run.returncode != 0:
        sys.exit(f"FAILED: diagnose exit {run.returncode}: {run.stderr[-2000:]}")
    return json.load(open(f"{out}/diagnosis.json"))


def documented_pair(a, b):
    for line in open(f"{SOURCE}/docs/diagnosis.md"):
        if line.startswith("|") and f"`{a}`" in line and f"`{b}`" in line:
            return True
    return False


def named(d, name):
    """The cause of that name in the diagnosis, or None."""
    return next((c for c in d["causes"] if c["effect"] == name), None)


# Effects whose "off" is not 0: the tolerance is on the departure from the nominal model.
NOMINAL = {"force_gain": 1.0, "polytropic_exponent": 1.2}


def check_value(name, fitted, hidden, fraction=0.05):
    tolerance = fraction * abs(hidden - NOMINAL.get(name, 0.0))
    if name == "position_offset":
        tolerance = max(tolerance, POSITION_NOISE)
    if name == "pressure_offset":
        tolerance = max(tolerance, PRESSURE_NOISE)
    ok = abs(fitted - hidden) <= tolerance
    print(f"{name}: fitted {fitted:.6g}, hidden {hidden:.6g}, tolerance {tolerance:.3g}: {'ok' if ok else 'FAILED'}")
    return ok


def effect(name, out):
    rng = random.Random(seed_for(name))
    hidden = draw(name, rng)
    print(f"hidden: {name} = {hidden!r}")
    d = diagnose(record(out, {name: hidden}), f"{out}/diagnosis")
    failures = []
    top = d["causes"][0]["effect"] if d["causes"] else None
    if d["verdict"] == "ambiguous" and name in d["ambiguous"]:
        others = [a for a in d["ambiguous"] if a != name]
        if len(d["ambiguous"]) > 2 or not all(documented_pair(name, o) for o in others):
            failures.append(f"ambiguous between {d['ambiguous']}: not a documented confounded pair of 2")
    elif top != name:
        failures.append(f"top cause {top} (verdict {d['verdict']}), hidden {name}")
    if d["verdict"] not in ("cause", "ambiguous"):
        failures.append(f"verdict {d['verdict']}, cause or ambiguous expected: {d.get('remains', '')}")
    extra = [c["effect"] for c in d["causes"] if c["effect"] != name and c["effect"] not in d.get("ambiguous", [])]
    if extra:
        failures.append(f"causes named beside the hidden {name}: {extra}")
    cause = named(d, name)
    if cause is None and d["verdict"] == "ambiguous":
        cause = next((f for f in d["ranking"] if f["effect"] == name), None)
    if cause is None or not check_value(name, cause["value"], hidden):
        failures.append("fitted value not within the tolerance")
    before, after = d["validation"]["before"]["rms_z_m"], d["validation"]["after"]["rms_z_m"]
    print(f"validation RMS z {before:.4g} m -> {after:.4g} m")
    if not after <= 0.5 * before:
        failures.append(f"validation RMS z only down to {after / before:.0%} of the nominal model's")
    return failures


def stribeck(out):
    rng = random.Random(seed_for("stribeck"))
    coulomb = draw("coulomb_friction", rng)
    breakaway = 0.5 * coulomb
    print(f"hidden: coulomb_friction = {coulomb!r}, stribeck_friction = {breakaway!r}")
    recording = record(out, {"coulomb_friction": coulomb, "stribeck_friction": breakaway})
    d = diagnose(recording, f"{out}/diagnosis")
    top = d["causes"][0]["effect"] if d["causes"] else None
    failures = [] if top == "coulomb_friction" else [f"top cause {top}, not coulomb_friction"]
    # The moves show the Coulomb level, the stick at every hold the breakaway force: one level fits between them. The
    # stick-slip jumps' timing depends on the noisy start of each segment (docs/diagnosis.md), so the extended model
    # stays above the floor: unexplained, which the test holds it to until the diagnosis explains it.
    level = d["causes"][0]["value"] if top == "coulomb_friction" else None
    print(f"coulomb_friction: fitted {level}, between {coulomb:.6g} and {coulomb + breakaway:.6g} expected")
    if level is not None and not coulomb <= level <= coulomb + breakaway:
        failures.append("coulomb_friction not between the hidden Coulomb level and the breakaway force")
    if d["verdict"] != "unexplained" or "misses by" not in d.get("remains", ""):
        failures.append(f"verdict {d['verdict']}: unexplained, saying what remains, expected")
    if "diagnose again with --cut-breakaways" not in d.get("next_step", ""):
        failures.append(f"the next step does not name --cut-breakaways: {d.get('next_step')!r}")
    # With the breakaways cut out of the segments, both levels are named and the extended model is at the floor.
    cut = diagnose(recording, f"{out}/diagnosis-cut", options=["--cut-breakaways"])
    found = {c["effect"]: c["value"] for c in cut["causes"]}
    print(f"--cut-breakaways: verdict {cut['verdict']}, causes {found}")
    if cut["verdict"] != "cause" or sorted(found) != ["coulomb_friction", "stribeck_friction"]:
        failures.append(f"--cut-breakaways: verdict {cut['verdict']}, causes {sorted(found)}: both frictions expected")
    # The holds bound the breakaway force from below only (its jumps are cut): over seeds 1-6 it came out 1 % low to
    # 9 % high, the Coulomb level within 0.6 %.
    for name, value, within in (("coulomb_friction", coulomb, 0.03), ("stribeck_friction", breakaway, 0.1)):
        if name in found and not abs(found[name] - value) <= within * value:
            failures.append(f"--cut-breakaways: {name} {found[name]:.6g}, hidden {value:.6g}: not within {within:.0%}")
    return failures


def none(out):
    rng = random.Random(seed_for("none"))
    seeds = [rng.randrange(1, 10**9) for _ in range(10)]
    verdicts = []
    for seed in seeds:
        d = diagnose(record(f"{out}/{seed}", {}, seed=seed), f"{out}/{seed}/diagnosis")
        verdicts.append(d["verdict"])
        print(f"noise seed {seed}: {d['verdict']} {[c['effect'] for c in d['causes']]}")
    count = verdicts.count("none")
    print(f"verdict none in {count} of 10")
    return [] if count >= 9 else [f"verdict none in only {count} of 10 recordings without an effect"]


def two(out):
    rng = random.Random(seed_for("two"))
    hidden = {"leak_conductance": draw("leak_conductance", rng), "coulomb_friction": draw("coulomb_friction", rng)}
    print(f"hidden: {hidden}")
    recording = record(out, hidden)
    d = diagnose(recording, f"{out}/diagnosis")
    # The run's candump log (frames.log, decoded through the DBC's frames) is the same recording.
    log = diagnose(recording.replace("signals.csv", "frames.log"), f"{out}/from-frames-log")
    failures = []
    if sorted(c["effect"] for c in log["causes"]) != sorted(c["effect"] for c in d["causes"]):
        failures.append(f"frames.log gives causes {log['causes']}, signals.csv {d['causes']}")
    if sorted(c["effect"] for c in d["causes"]) != sorted(hidden):
        failures.append(f"causes {[c['effect'] for c in d['causes']]}, hidden {sorted(hidden)}: nothing more, nothing less")
    for name, value in hidden.items():
        cause = named(d, name)
        if cause is None:
            failures.append(f"{name} not named (causes {[c['effect'] for c in d['causes']]})")
        elif not check_value(name, cause["value"], value):
            failures.append(f"{name}: fitted value not within 5 %")
    return failures


def mixture(names, out):
    rng = random.Random(seed_for(names.replace(",", "+")))
    hidden = {}
    for name in names.split(","):  # -NAME: the magnitude drawn below the nominal value (a lighter load)
        value = draw(name.lstrip("-"), rng)
        nominal = NOMINAL.get(name.lstrip("-"), 0.0)
        hidden[name.lstrip("-")] = nominal - abs(value - nominal) if name.startswith("-") else value
    print(f"hidden: {hidden}")
    d = diagnose(record(out, hidden), f"{out}/diagnosis")
    found = {c["effect"]: c["value"] for c in d["causes"]}
    failures = []
    # Ambiguous only between documented confounded pairs (as for one effect alone), with the hidden set named.
    undocumented = [a for a in d["alternatives"] if not documented_pair(a["replaces"], a["by"])]
    if d["verdict"] not in ("cause", "ambiguous") or undocumented:
        failures.append(f"verdict {d['verdict']} ({d.get('remains') or d.get('separation')}), cause expected")
    if sorted(found) != sorted(hidden):
        failures.append(f"causes {sorted(found)}, hidden {sorted(hidden)}: nothing more, nothing less")
    for name, value in hidden.items():
        if name in found and not check_value(name, found[name], value, 0.10):
            failures.append(f"{name}: fitted value not within 10 %")
    return failures


# Samples a recorder dropped: (the first missing sample's index, how many).
GAPS = [(2500, 3), (7000, 10), (12000, 25), (18000, 40), (24000, 50)]


def gaps(out):
    rng = random.Random(seed_for("gaps"))
    hidden = {"leak_conductance": draw("leak_conductance", rng), "mass_error": draw("mass_error", rng)}
    print(f"hidden: {hidden}; gaps (first missing sample, samples) {GAPS}")
    recording = record(out, hidden)
    dropped = {k for first, count in GAPS for k in range(first, first + count)}
    header, *rows = open(recording).read().splitlines(keepends=True)
    cut_csv = f"{out}/with-gaps.csv"
    open(cut_csv, "w").writelines([header] + [row for k, row in enumerate(rows) if k not in dropped])
    # frames.log: every frame from the dropped samples' Sensor frames up to the next kept one.
    cut_log, sample, kept = f"{out}/with-gaps.log", -1, []
    for line in open(recording.replace("signals.csv", "frames.log")):
        if " 100#" in line:
            sample += 1
        if sample not in dropped:
            kept.append(line)
    open(cut_log, "w").writelines(kept)
    failures = []
    for label, path in (("CSV", cut_csv), ("frames.log", cut_log)):
        run = subprocess.run([HARNESS, "diagnose", path, "--plant", PLANT, "--out", f"{out}/diagnosis-{label}"],
                             capture_output=True, text=True, timeout=600)
        print(run.stdout.strip())
        if run.returncode != 0:
            failures.append(f"{label}: diagnose exit {run.returncode}: {run.stderr[-600:]}")
            continue
        d = json.load(open(f"{out}/diagnosis-{label}/diagnosis.json"))
        listed = [(round(g["after_s"] / d["period_s"]) + 1, g["missing_samples"]) for g in d["gaps"]]
        # signals.csv's first row is t = 0.001 s: its sample k is at (k + 1) ms; frames.log counts from 0.
        expected = [(first + (1 if label == "CSV" else 0), count) for first, count in GAPS]
        if listed != expected:
            failures.append(f"{label}: gaps listed {listed}, cut {expected}")
        total = sum(count for _, count in GAPS)
        if f"gaps: {total} samples missing in {len(GAPS)} gaps" not in run.stdout:
            failures.append(f"{label}: the terminal does not list the gaps")
        found = {c["effect"]: c["value"] for c in d["causes"]}
        if d["verdict"] != "cause" or sorted(found) != sorted(hidden):
            failures.append(f"{label}: verdict {d['verdict']}, causes {sorted(found)}, hidden {sorted(hidden)}")
        for name, value in hidden.items():
            if name in found and not check_value(name, found[name], value):
                failures.append(f"{label}: {name} not within 5 %")
    return failures


def rms_difference(a, b, column):
    rows_a = [line.split(",") for line in open(a).read().splitlines()]
    rows_b = [line.split(",") for line in open(b).read().splitlines()]
    k = rows_a[0].index(column)
    pairs = [(float(x[k]), float(y[k])) for x, y in zip(rows_a[1:], rows_b[1:])]
    return math.sqrt(sum((x - y) ** 2 for x, y in pairs) / len(pairs))


def extended(out):
    rng = random.Random(seed_for("extended"))
    hidden = {"valve_dead_band": draw("valve_dead_band", rng), "leak_conductance": draw("leak_conductance", rng)}
    print(f"hidden: {hidden}")
    recording = record(f"{out}/hidden", hidden)
    d = diagnose(recording, f"{out}/diagnosis")
    failures = []
    # Replayed on the extended plant, the recording shows nothing left to find, and its misfit is the noise's.
    again = diagnose(recording, f"{out}/again", plant=f"{out}/diagnosis/plant.yaml")
    replay = again["validation"]["before"]
    print(f"replay on plant.yaml: RMS z {replay['rms_z_m']:.3g} m, p_rel {replay['rms_p_rel_Pa']:.3g} Pa")
    if again["verdict"] != "none":
        failures.append(f"on the extended plant the diagnosis still finds {again['causes']}")
    if not (replay["rms_z_m"] < 3 * POSITION_NOISE and replay["rms_p_rel_Pa"] < 1.5 * PRESSURE_NOISE):
        failures.append("the extended plant does not replay the recording within the sensor noise")
    # As the emulator's plant (no hidden effect left in the scenario), the same run again, pta-emulator and
    # pta-controller as processes: the same recording.
    rerun = record(f"{out}/rerun", {}, plant=f"{out}/diagnosis/plant.yaml", inproc=False)
    z, p = rms_difference(recording, rerun, "z_m"), rms_difference(recording, rerun, "p_rel_Pa")
    print(f"emulator on plant.yaml against the recording: RMS difference z {z:.3g} m, p_rel {p:.3g} Pa")
    nominal = record(f"{out}/nominal", {})
    z_nominal = rms_difference(recording, nominal, "z_m")
    print(f"emulator on the nominal plant against the recording: RMS difference z {z_nominal:.3g} m")
    if not (z < POSITION_NOISE and p < PRESSURE_NOISE):
        failures.append("the emulator on plant.yaml does not reproduce the recording within the sensor noise")
    if d["verdict"] == "none":
        failures.append("nothing found in the recording with hidden effects")
    return failures


def quasi_static(out):
    rng = random.Random(seed_for("quasi_static"))
    hidden = draw("stiffness_error", rng)
    print(f"hidden: stiffness_error = {hidden!r}, around one operating point")
    d = diagnose(record(out, {"stiffness_error": hidden}, scenario="quasi_static"), f"{out}/diagnosis")
    failures = []
    if d["verdict"] != "ambiguous" or sorted(d["ambiguous"]) != ["force_gain", "stiffness_error"]:
        failures.append(f"verdict {d['verdict']} {d['ambiguous']}, not ambiguous between stiffness_error and force_gain")
    if not documented_pair("stiffness_error", "force_gain"):
        failures.append("the pair is not in docs/diagnosis.md")
    if "force_gain" not in d["separation"] or "travel" not in d["separation"]:
        failures.append(f"no excitation that separates them: {d['separation']!r}")
    cause = named(d, "stiffness_error") or next((f for f in d["ranking"] if f["effect"] == "stiffness_error"), None)
    if cause is None or not check_value("stiffness_error", cause["value"], hidden):
        failures.append("stiffness_error not within 25 %")
    return failures


if __name__ == "__main__":
    case = sys.argv[1]
    failures = (effect(sys.argv[2], sys.argv[3]) if case == "effect" else
                mixture(sys.argv[2], sys.argv[3]) if case == "mixture" else globals()[case](sys.argv[2]))
    for f in failures:
        print(f"FAILED: {f}")
    sys.exit(1 if failures else 0)
