#pragma once
// Numbers as every page and terminal line of the harness shows them to people (compare, the nightly history): 4
// significant digits in the prefix of the unit that suits the scale of what they are read against. Files keep the
// exact SI values (common/text_digits.hpp).

#include <string>

namespace pta::harness {

/// The prefix of `unit` (SI) in which values of about `scale` read best: m under 1 mm in um, else mm; Pa under 1 kPa
/// in Pa, else kPa; s under 1 s in ms; a count ("1" or "") without a unit.
struct DisplayUnit {
  double factor = 1.0; ///< display value = SI value * factor
  std::string name;    ///< "um", "kPa", ...; empty for a count
};
[[nodiscard]] DisplayUnit display_unit(const std::string& unit, double scale);

/// `value` (in `unit`) with 4 significant digits in display_unit(unit, scale): 7e-6 m at a scale of 2e-5 is "7 um",
/// 18066 Pa "18.07 kPa", a count 315 "315".
[[nodiscard]] std::string readable_value(double value, const std::string& unit, double scale);
/// The same with its sign: "+1 um", "-0.5 kPa".
[[nodiscard]] std::string signed_readable(double value, const std::string& unit, double scale);

} // namespace pta::harness
