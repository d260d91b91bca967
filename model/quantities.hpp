#pragma once
// Every physical quantity of the plant file, declared once: its name, SI unit, physical range, nominal value, where
// it acts and what it is; the plant file reader takes names, units and ranges from here, and quantity("name") does not
// compile for a name not declared. The effects a rig may have beyond it are declared the same way, each with its
// field, its diagnosis search and its test magnitudes, in emulator/conditions.hpp.

#include <span>
#include <string_view>

namespace pta::model {

/// Where a quantity acts, for the docs and for grouping.
enum class Acts { load, chamber, gas, valve, supply, sensor };

/// The magnitudes its tests hide an effect at (tests/integration/diagnosis): its off value plus a value drawn
/// uniformly from [lowest, highest], of either sign when either_sign.
struct Tested {
  double lowest = 0.0, highest = 0.0;
  bool either_sign = false;
  [[nodiscard]] constexpr bool empty() const { return !(lowest < highest); }
};

/// How the diagnosis looks for an effect (docs/diagnosis.md): an effect with a search is one of its candidates.
struct Search {
  double lower = 0.0, upper = 0.0; ///< the range the fit searches, in the quantity's unit; empty: no candidate
  bool logarithmic = false;        ///< searched over log(value): a time constant
  std::string_view refines{};      ///< a candidate that must be a cause first (Stribeck behind Coulomb); empty: none
  std::string_view signature{};    ///< what gives it away in the residuals
  std::string_view excited_by{};   ///< what a recording must contain to show it
  Tested tested{};                 ///< empty: hidden alone by no test (a candidate with a test of its own)
};

struct Quantity {
  std::string_view name{};            ///< a plant file's section.key, or an effect's name as in a plant file's effects
  std::string_view unit{};            ///< SI; empty: relative or a pure number
  double lowest = 0.0, highest = 0.0; ///< the values with physical sense
  double nominal = 0.0; ///< the plant file's default (the reference rig's where it has none), or an effect's "off"
  Acts acts = Acts::load;
  std::string_view doc{}; ///< one line
  bool fault = false;     ///< a test-mode fault of the emulator, never a property of the rig
  Search search{};        ///< as a diagnosis candidate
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
