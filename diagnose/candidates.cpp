#include "diagnose/candidates.hpp"

#include <algorithm>

namespace pta::diagnose {
namespace {

// The costliest fit first (the gas temperature is followed over the whole recording), so that the threads that fit
// candidates side by side finish together.
constexpr Candidate candidate_table[] = {
    {"heat_time_constant", "s", 0.02, 30.0, true, "",
     "pressure relaxes for seconds after a fast fill or vent", "fast fills or vents followed by holds"},
    {"coulomb_friction", "N", 0.0, 300.0, false, "",
     "mechanical equation error follows the sign of the velocity; moves stop short",
     "moves in both directions"},
    {"stribeck_friction", "N", 0.0, 300.0, false, "coulomb_friction",
     "extra force at breakaway, near zero velocity", "starts from rest"},
    {"leak_conductance", "m^3/(s Pa)", 0.0, 5e-9, false, "",
     "pressure falls while the valve is closed above ambient", "holds at pressure"},
    {"valve_dead_band", "", 0.0, 0.4, false, "", "no flow at small valve commands",
     "small valve commands (fine corrections, slow moves)"},
    {"valve_delay", "s", 0.0, 0.08, false, "", "pressure error proportional to its rate; residual lags the input",
     "fast changes of the valve command"},
    {"stiffness_error", "", -0.5, 0.5, false, "", "mechanical equation error proportional to the travel",
     "holds at several travels"},
    {"force_gain", "", 0.5, 1.5, false, "", "mechanical equation error proportional to the PTA force",
     "holds at several pressures"},
    {"polytropic_exponent", "", 1.0, 1.4, false, "", "pressure rate wrong in proportion to the flow",
     "fast fills and vents"},
    {"exhaust_conductance_error", "", -0.6, 0.6, false, "", "pressure error only while venting", "venting"},
    {"supply_droop", "", 0.0, 0.6, false, "", "pressure error only while filling, growing with the opening",
     "filling at large openings"},
    {"position_offset", "m", -5e-3, 5e-3, false, "", "constant travel residual at rest", "any recording"},
    {"pressure_offset", "Pa", -1e4, 1e4, false, "", "constant pressure residual at rest", "any recording"},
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

} // namespace pta::diagnose
