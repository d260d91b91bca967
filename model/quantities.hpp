#pragma once
// Every physical quantity of the plant file and every effect a rig may have beyond it, declared once: its name, SI
// unit, physical range, nominal (or "off") value, where it acts, what it is, and how the diagnosis searches for it.
// The plant file reader, the emulator's conditions and injections and the diagnosis candidates take names, units
// and ranges from here (docs/diagnosis.md prints the candidates' table from it); quantity("name") does not compile
// for a name not declared. Adding a candidate: its line here, its field in model::Effects (or the sensors'), its
// entry in emulator::conditions() binding the name to the field, and its physics.

#include <span>
#include <string_view>

namespace pta::model {

/// Where a quantity acts, for the docs and for grouping.
enum class Acts { load, chamber, gas, valve, supply, sensor };

/// How the diagnosis looks for an effect (docs/diagnosis.md): an effect with a search is one of its candidates.
struct Search {
  double lower = 0.0, upper = 0.0; ///< the range the fit searches, in the quantity's unit; empty: no candidate
  bool logarithmic = false;        ///< searched over log(value): a time constant
  std::string_view refines;        ///< a candidate that must be a cause first (Stribeck behind Coulomb); empty: none
  std::string_view signature;      ///< what gives it away in the residuals
  std::string_view excited_by;     ///< what a recording must contain to show it
};

struct Quantity {
  std::string_view name;  ///< a plant file's section.key, or an effect's name as in a plant file's effects
  std::string_view unit;  ///< SI; empty: relative or a pure number
  double lowest, highest; ///< the values with physical sense
  double nominal;         ///< the plant file's default (the reference rig's where it has none), or an effect's "off"
  Acts acts;
  std::string_view doc; ///< one line
  bool fault = false;   ///< a test-mode fault of the emulator, never a property of the rig
  Search search{};      ///< as a diagnosis candidate
  [[nodiscard]] constexpr bool is_candidate() const { return search.lower < search.upper; }
};

// clang-format off
inline constexpr Quantity quantity_table[] = {
  // The plant file (docs/plant-file.md).
  {"load.mass", "kg", 1e-3, 1e5, 10.0, Acts::load, "m1: the moving mass of eq (2)"},
  {"load.stiffness", "N/m", 0.0, 1e9, 4e4, Acts::load, "k1: the spring of eq (2)"},
  {"load.damping", "N s/m", 0.0, 1e8, 400.0, Acts::load, "d1: the viscous damper of eq (2)"},
  {"gas.polytropic_exponent", "", 1.0, 1.4, 1.2, Acts::gas, "chi of eq (7): 1 isothermal, 1.4 adiabatic"},
  {"gas.temperature", "K", 100.0, 1000.0, 293.15, Acts::gas, "T of the supplied air and of the chamber's wall"},
  {"gas.ambient_pressure", "Pa", 1e3, 1e6, 101325.0, Acts::gas, "p_a, absolute"},
  {"gas.ambient_density", "kg/m^3", 1e-2, 100.0, 1.204, Acts::gas, "rho_a of eq (9)"},
  {"gas.gas_constant", "J/(kg K)", 1.0, 1e5, 287.058, Acts::gas, "R_s of dry air"},
  {"valve.supply_pressure", "Pa", 1e3, 1e8, 2.5e5, Acts::supply, "p_s, absolute: above p_a"},
  {"valve.critical_ratio", "", 1e-3, 0.999, 0.528, Acts::valve, "b of eq (8)"},
  {"valve.subsonic_index", "", 1e-2, 10.0, 0.5, Acts::valve, "m of ISO 6358: 0.5 is the ellipse of eq (8)"},
  {"valve.laminar_ratio", "", 1e-3, 1.0, 0.999, Acts::valve, "where the laminar line of ISO 6358 starts; above b"},

  // Effects beyond the nominal model (model::Effects, emulator::RigConditions): what a rig may have.
  {"coulomb_friction", "N", 0.0, 5000.0, 0.0, Acts::load, "F_c: friction against the motion", false,
   {0.0, 300.0, false, "", "mechanical equation error follows the sign of the velocity; moves stop short",
    "moves in both directions"}},
  {"stribeck_friction", "N", 0.0, 5000.0, 0.0, Acts::load, "F_s: extra breakaway friction near rest", false,
   {0.0, 300.0, false, "coulomb_friction", "extra force at breakaway, near zero velocity",
    "starts from rest"}},
  {"stribeck_velocity", "m/s", 1e-6, 1.0, 1e-3, Acts::load, "v_s: how fast the breakaway friction fades"},
  {"mass_error", "", -0.9, 10.0, 0.0, Acts::load, "the true m1 is m1 (1 + error): a heavier or lighter load", false,
   {-0.7, 1.0, false, "", "rest travel shifted by the weight; acceleration error in proportion to z''",
    "holds and fast moves"}},
  {"stiffness_error", "", -0.9, 10.0, 0.0, Acts::load, "the true k1 is k1 (1 + error)", false,
   {-0.5, 0.5, false, "", "mechanical equation error proportional to the travel",
    "holds at several travels"}},
  {"damping_error", "", -1.0, 10.0, 0.0, Acts::load, "the true d1 is d1 (1 + error)", false,
   {-0.8, 2.0, false, "", "mechanical equation error proportional to the velocity",
    "moves at several speeds"}},
  {"force_gain", "", 0.1, 10.0, 1.0, Acts::chamber, "the true force is gain F(z, p): a scale of the force map", false,
   {0.5, 1.5, false, "", "mechanical equation error proportional to the PTA force",
    "holds at several pressures"}},
  {"volume_error", "", -0.9, 10.0, 0.0, Acts::chamber, "the true volume map is V(z, p) (1 + error)", false,
   {-0.4, 0.6, false, "", "pressure rate wrong in proportion to the volume, and to the volume's change with travel",
    "fills and vents over the travel"}},
  {"dead_volume", "m^3", 0.0, 0.01, 0.0, Acts::chamber, "hoses and fittings added to the chamber volume", false,
   {0.0, 1e-3, false, "", "pressure rate wrong most where the chamber is small",
    "fills and vents at short travel"}},
  {"polytropic_exponent", "", 1.0, 1.67, 0.0, Acts::gas, "the true chi; 0 keeps the plant file's", false,
   {1.0, 1.4, false, "", "pressure rate wrong in proportion to the flow",
    "fast fills and vents"}},
  {"temperature_offset", "K", -200.0, 500.0, 0.0, Acts::gas, "the true gas temperature is T + offset", false,
   {-40.0, 60.0, false, "", "pressure rate wrong in proportion to the flow, not to the travel's rate",
    "fills and vents"}},
  {"heat_time_constant", "s", 1e-3, 1e4, 0.0, Acts::gas, "adiabatic gas exchanging heat with the wall in this time; 0: polytropic", false,
   {0.02, 30.0, true, "", "pressure relaxes for seconds after a fast fill or vent",
    "fast fills or vents followed by holds"}},
  {"leak_conductance", "m^3/(s Pa)", 0.0, 1e-7, 0.0, Acts::chamber, "an orifice from the chamber to ambient", false,
   {0.0, 5e-9, false, "", "pressure falls while the valve is closed above ambient",
    "holds at pressure"}},
  {"inflow_conductance_error", "", -0.99, 10.0, 0.0, Acts::valve, "the true C(v > 0) is C(v) (1 + error)", false,
   {-0.6, 0.6, false, "", "pressure error only while filling",
    "filling"}},
  {"exhaust_conductance_error", "", -0.99, 10.0, 0.0, Acts::valve, "the true C(v < 0) is C(v) (1 + error)", false,
   {-0.6, 0.6, false, "", "pressure error only while venting",
    "venting"}},
  {"valve_dead_band", "", 0.0, 0.99, 0.0, Acts::valve, "|v| below which the spool passes no air", false,
   {0.0, 0.4, false, "", "no flow at small valve commands",
    "small valve commands (fine corrections, slow moves)"}},
  {"valve_delay", "s", 0.0, 0.25, 0.0, Acts::valve, "dead time from command to spool (valve and tube)", false,
   {0.0, 0.08, false, "", "pressure error proportional to its rate; residual lags the input",
    "fast changes of the valve command"}},
  {"spool_lag", "s", 0.0, 1.0, 0.0, Acts::valve, "time constant of the spool following its command", false,
   {0.0, 0.05, false, "", "pressure responds to a valve step smoothly, not at once",
    "steps of the valve command"}},
  {"supply_pressure_offset", "Pa", -1e6, 1e6, 0.0, Acts::supply, "the true p_s is p_s + offset", false,
   {-5e4, 5e4, false, "", "filling rate wrong, most near the supply pressure",
    "fills to high pressure"}},
  {"supply_droop", "", 0.0, 0.99, 0.0, Acts::supply, "relative drop of p_s at full inflow: p_s (1 - droop v)", false,
   {0.0, 0.6, false, "", "pressure error only while filling, growing with the opening",
    "filling at large openings"}},
  {"supply_loss", "", 0.0, 1.0, 0.0, Acts::supply, "relative p_s lost at any opening: a failing supply", true},
  {"position_offset", "m", -0.01, 0.01, 0.0, Acts::sensor, "added to the position reading", false,
   {-5e-3, 5e-3, false, "", "constant travel residual at rest",
    "any recording"}},
  {"pressure_offset", "Pa", -1e5, 1e5, 0.0, Acts::sensor, "added to the pressure reading", false,
   {-1e4, 1e4, false, "", "constant pressure residual at rest",
    "any recording"}},
  {"position_sensor_lag", "s", 0.0, 1.0, 0.0, Acts::sensor, "time constant of the position reading", false,
   {0.0, 0.05, false, "", "travel residual proportional to the velocity",
    "fast moves"}},
  {"position_sensor_backlash", "m", 0.0, 0.01, 0.0, Acts::sensor,
   "play of the position reading: it moves only once the travel is half of it away", false,
   {0.0, 2e-4, false, "", "travel residual at reversals, the reading flat while the travel turns",
    "moves in both directions"}},
  {"pressure_sensor_lag", "s", 0.0, 1.0, 0.0, Acts::sensor, "time constant of the pressure reading", false,
   {0.0, 0.05, false, "", "pressure residual proportional to the pressure's rate, the travel unaffected",
    "fast fills and vents"}},

  // Test-mode faults of the emulator: never a property of the rig.
  {"drop_probability", "", 0.0, 1.0, 0.0, Acts::sensor, "of each sensor frame being lost", true},
  {"duplicate_probability", "", 0.0, 1.0, 0.0, Acts::sensor, "of each sensor frame being sent twice", true},
  {"corrupt_probability", "", 0.0, 1.0, 0.0, Acts::sensor, "of each sensor frame having one data byte flipped", true},
  {"sensor_dropout", "s", 0.0, 3600.0, 0.0, Acts::sensor, "no sensor frames for this long from the injection on", true},
  {"sensor_stuck", "", 0.0, 1.0, 0.0, Acts::sensor, "1: the sensor repeats its last reading", true},
};
// clang-format on

[[nodiscard]] inline std::span<const Quantity> quantities() { return quantity_table; }

/// The declaration of `name`; at compile time, an unknown name is an error.
[[nodiscard]] consteval const Quantity& quantity(std::string_view name) {
  for (const Quantity& q : quantity_table)
    if (q.name == name) return q;
  throw "model::quantity: no such quantity is declared in model/quantities.hpp";
}

/// The same at run time: nullptr for an unknown name.
[[nodiscard]] inline const Quantity* find_quantity(std::string_view name) {
  for (const Quantity& q : quantity_table)
    if (q.name == name) return &q;
  return nullptr;
}

/// Where it acts, in words, for the docs.
[[nodiscard]] constexpr std::string_view acts_name(Acts acts) {
  constexpr std::string_view names[] = {"load", "chamber", "gas", "valve", "supply", "sensor"};
  return names[static_cast<int>(acts)];
}

} // namespace pta::model
