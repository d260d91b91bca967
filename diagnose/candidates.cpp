#include "diagnose/candidates.hpp"

#include "model/quantities.hpp"
#include "protocol/text_digits.hpp"

#include <algorithm>

namespace pta::diagnose {
namespace {

/// A candidate of a declared quantity, searched over [lower, upper] (inside its physical range, or no build).
consteval Candidate searched(const model::Quantity& q, double lower, double upper, bool logarithmic,
                             std::string_view refines, std::string_view signature, std::string_view excited_by) {
  if (!(q.lowest <= lower && lower < upper && upper <= q.highest))
    throw "diagnose::candidates: the search range must lie inside the quantity's physical range";
  if (q.fault) throw "diagnose::candidates: a test-mode fault is not a property of a rig";
  return {q.name, q.unit, lower, upper, logarithmic, refines, signature, excited_by, q.doc};
}

using model::quantity;
// The costliest fit first (the gas temperature is followed over the whole recording), so that the threads that fit
// candidates side by side finish together.
constexpr Candidate candidate_table[] = {
    searched(quantity("heat_time_constant"), 0.02, 30.0, true, "",
             "pressure relaxes for seconds after a fast fill or vent", "fast fills or vents followed by holds"),
    searched(quantity("coulomb_friction"), 0.0, 300.0, false, "",
             "mechanical equation error follows the sign of the velocity; moves stop short",
             "moves in both directions"),
    searched(quantity("stribeck_friction"), 0.0, 300.0, false, "coulomb_friction",
             "extra force at breakaway, near zero velocity", "starts from rest"),
    searched(quantity("mass_error"), -0.5, 1.0, false, "",
             "rest travel shifted by the weight; acceleration error in proportion to z''", "holds and fast moves"),
    searched(quantity("damping_error"), -0.8, 2.0, false, "", "mechanical equation error proportional to the velocity",
             "moves at several speeds"),
    searched(quantity("leak_conductance"), 0.0, 5e-9, false, "",
             "pressure falls while the valve is closed above ambient", "holds at pressure"),
    searched(quantity("valve_dead_band"), 0.0, 0.4, false, "", "no flow at small valve commands",
             "small valve commands (fine corrections, slow moves)"),
    searched(quantity("valve_delay"), 0.0, 0.08, false, "",
             "pressure error proportional to its rate; residual lags the input", "fast changes of the valve command"),
    searched(quantity("spool_lag"), 0.0, 0.05, false, "", "pressure responds to a valve step smoothly, not at once",
             "steps of the valve command"),
    searched(quantity("stiffness_error"), -0.5, 0.5, false, "", "mechanical equation error proportional to the travel",
             "holds at several travels"),
    searched(quantity("force_gain"), 0.5, 1.5, false, "", "mechanical equation error proportional to the PTA force",
             "holds at several pressures"),
    searched(quantity("volume_error"), -0.4, 0.6, false, "",
             "pressure rate wrong in proportion to the volume, and to the volume's change with travel",
             "fills and vents over the travel"),
    searched(quantity("dead_volume"), 0.0, 1e-3, false, "", "pressure rate wrong most where the chamber is small",
             "fills and vents at short travel"),
    searched(quantity("polytropic_exponent"), 1.0, 1.4, false, "", "pressure rate wrong in proportion to the flow",
             "fast fills and vents"),
    searched(quantity("temperature_offset"), -40.0, 60.0, false, "",
             "pressure rate wrong in proportion to the flow, not to the travel's rate", "fills and vents"),
    searched(quantity("inflow_conductance_error"), -0.6, 0.6, false, "", "pressure error only while filling",
             "filling"),
    searched(quantity("exhaust_conductance_error"), -0.6, 0.6, false, "", "pressure error only while venting",
             "venting"),
    searched(quantity("supply_pressure_offset"), -5e4, 5e4, false, "",
             "filling rate wrong, most near the supply pressure", "fills to high pressure"),
    searched(quantity("supply_droop"), 0.0, 0.6, false, "", "pressure error only while filling, growing with the opening",
             "filling at large openings"),
    searched(quantity("position_offset"), -5e-3, 5e-3, false, "", "constant travel residual at rest", "any recording"),
    searched(quantity("pressure_offset"), -1e4, 1e4, false, "", "constant pressure residual at rest", "any recording"),
    searched(quantity("position_sensor_lag"), 0.0, 0.05, false, "", "travel residual proportional to the velocity",
             "fast moves"),
    searched(quantity("pressure_sensor_lag"), 0.0, 0.05, false, "",
             "pressure residual proportional to the pressure's rate, the travel unaffected", "fast fills and vents"),
};

constexpr ConfoundedPair pair_table[] = {
    {"stiffness_error", "force_gain",
     "holds over a wide range of travel at similar pressure (the spring force grows with travel, the PTA force "
     "with pressure); in quasi-static data around one operating point both only shift the rest position"},
    {"valve_dead_band", "valve_delay",
     "large steps of the valve command (a delay shifts every change, a dead band only removes small openings)"},
    {"polytropic_exponent", "heat_time_constant",
     "fast fills followed by holds of seconds (heat relaxes the pressure after the fill, a polytropic exponent "
     "does not)"},
    {"supply_droop", "valve_delay", "fills at several openings (droop grows with the opening, a delay does not)"},
    {"spool_lag", "valve_delay",
     "steps of the valve command (a dead time shifts the pressure's answer, a lag rounds its start)"},
    {"pressure_sensor_lag", "valve_delay",
     "fast moves (a valve delay also delays the travel's answer, a pressure sensor's lag does not)"},
    {"volume_error", "dead_volume",
     "fills and vents over the whole travel (a scale of the map changes the volume's slope, a dead volume does not)"},
    {"supply_pressure_offset", "inflow_conductance_error",
     "fills from low and from high pressure (choked, a conductance and a supply pressure scale the flow alike; "
     "near the supply pressure they do not)"},
    {"temperature_offset", "volume_error",
     "no excitation: the pressure equation holds the gas temperature and the volume only as V/T (a temperature 10 % "
     "high acts as a volume 9 % low); a measured chamber volume or gas temperature decides"},
    {"temperature_offset", "polytropic_exponent",
     "moves with the valve closed (the exponent scales the pressure's answer to the travel, a temperature does not)"},
    {"mass_error", "force_gain",
     "holds at several pressures and fast moves (the weight shifts every rest position alike, the force gain in "
     "proportion to the force)"},
};

} // namespace

std::span<const Candidate> candidates() { return candidate_table; }

const Candidate* candidate_named(std::string_view effect) {
  const auto* found = std::find_if(std::begin(candidate_table), std::end(candidate_table),
                                   [&](const Candidate& c) { return c.effect == effect; });
  return found == std::end(candidate_table) ? nullptr : found;
}

std::string candidate_list() {
  std::string names;
  for (const Candidate& c : candidate_table) {
    if (!names.empty()) names.append(", ");
    names.append(c.effect);
  }
  return names;
}

std::span<const ConfoundedPair> confounded_pairs() { return pair_table; }

std::string separation_of(std::string_view a, std::string_view b) {
  for (const ConfoundedPair& p : pair_table)
    if ((p.first == a && p.second == b) || (p.first == b && p.second == a)) return std::string(p.separated_by);
  const Candidate* ca = candidate_named(a);
  const Candidate* cb = candidate_named(b);
  return std::string(ca ? ca->excited_by : a) + " (for " + std::string(a) + ") or " +
         std::string(cb ? cb->excited_by : b) + " (for " + std::string(b) + ")";
}

std::string candidates_markdown() {
  using protocol::exact_text;
  std::string out = "| effect | unit | physical range | off | acts on | range searched | signature | excited by | "
                    "confounded with |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Candidate& c : candidate_table) {
    const model::Quantity* q = model::find_quantity(c.effect);
    std::string partners;
    for (const ConfoundedPair& p : pair_table)
      if (p.first == c.effect || p.second == c.effect)
        partners += (partners.empty() ? "`" : ", `") + std::string(p.first == c.effect ? p.second : p.first) + "`";
    out += "| `" + std::string(c.effect) + "` | " + (c.unit.empty() ? "-" : std::string(c.unit)) + " | " +
           exact_text(q->lowest) + " to " + exact_text(q->highest) + " | " + exact_text(q->nominal) + " | " +
           std::string(model::acts_name(q->acts)) + ": " + std::string(q->doc) + " | " + exact_text(c.lower) + " to " +
           exact_text(c.upper) + (c.logarithmic ? " (log)" : "") +
           (c.refines.empty() ? "" : " (after `" + std::string(c.refines) + "`)") + " | " + std::string(c.signature) +
           " | " + std::string(c.excited_by) + " | " + (partners.empty() ? "-" : partners) + " |\n";
  }
  out += "\n| pair | what separates them |\n|---|---|\n";
  for (const ConfoundedPair& p : pair_table)
    out += "| `" + std::string(p.first) + "`, `" + std::string(p.second) + "` | " + std::string(p.separated_by) + " |\n";
  return out;
}

} // namespace pta::diagnose
