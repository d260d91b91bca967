#include "diagnose/candidates.hpp"

#include "common/text_digits.hpp"
#include "emulator/conditions.hpp"

#include <algorithm>
#include <array>

namespace pta::diagnose {
namespace {

/// The candidate of a declared quantity with a search; candidate_table is built at compile time, where a throw is
/// a build error.
constexpr Candidate candidate_of(const model::Quantity& q) {
  const model::Search& s = q.search;
  if (!(q.lowest <= s.lower && s.upper <= q.highest))
    throw "diagnose::candidates: the search range must lie inside the quantity's physical range";
  if (s.logarithmic && !(s.lower > 0.0)) throw "diagnose::candidates: a logarithmic search starts above 0";
  if (q.fault) throw "diagnose::candidates: a test-mode fault is not a property of a rig";
  const model::Tested& t = s.tested;
  if (!t.empty() &&
      !(s.lower <= q.nominal + (t.either_sign ? -t.highest : t.lowest) && q.nominal + t.highest <= s.upper))
    throw "diagnose::candidates: the tests must hide an effect at magnitudes its search covers";
  return {q.name, q.unit, s.lower, s.upper, s.logarithmic, s.refines, s.signature, s.excited_by, q.doc};
}

/// Every declared effect with a search, in the declarations' order.
constexpr auto candidate_table = [] {
  constexpr auto count = static_cast<size_t>(std::ranges::count_if(
      emulator::declarations, [](const emulator::Declaration& d) { return d.quantity.is_candidate(); }));
  std::array<Candidate, count> out{};
  size_t i = 0;
  for (const emulator::Declaration& d : emulator::declarations)
    if (d.quantity.is_candidate()) out[i++] = candidate_of(d.quantity);
  return out;
}();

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
    {"position_sensor_backlash", "coulomb_friction",
     "reversals at several speeds, with the load's travel measured a second way (a dial gauge): backlash holds the "
     "reading over a travel of its width, for less time the faster the reversal, while the load and its pressure move "
     "on; friction stops the load itself until its force has turned"},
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
  const auto* found = std::find_if(candidate_table.begin(), candidate_table.end(),
                                   [&](const Candidate& c) { return c.effect == effect; });
  return found == candidate_table.end() ? nullptr : found;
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
  using common::exact_text;
  std::string out = "| effect | unit | physical range | off | acts on | range searched | signature | excited by | "
                    "confounded with |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const Candidate& c : candidate_table) {
    const model::Quantity* q = emulator::condition_named(c.effect)->declaration;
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
    out +=
        "| `" + std::string(p.first) + "`, `" + std::string(p.second) + "` | " + std::string(p.separated_by) + " |\n";
  return out;
}

} // namespace pta::diagnose
