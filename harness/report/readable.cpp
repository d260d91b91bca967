#include "harness/report/readable.hpp"

#include <fmt/format.h>

#include <cmath>

namespace pta::harness {

DisplayUnit display_unit(const std::string& unit, double scale) {
  struct Prefix {
    const char* unit;
    double below; ///< the scale under which this prefix is used
    double factor;
    const char* name;
  };
  static constexpr Prefix prefixes[] = {{"m", 1e-3, 1e6, "um"}, {"m", INFINITY, 1e3, "mm"},
                                        {"Pa", 1e3, 1.0, "Pa"}, {"Pa", INFINITY, 1e-3, "kPa"},
                                        {"s", 1.0, 1e3, "ms"},  {"s", INFINITY, 1.0, "s"}};
  for (const Prefix& p : prefixes)
    if (unit == p.unit && std::abs(scale) < p.below) return {p.factor, p.name};
  if (unit.empty() || unit == "1") return {1.0, ""};
  return {1.0, unit};
}

std::string readable_value(double value, const std::string& unit, double scale) {
  const DisplayUnit shown = display_unit(unit, scale);
  const std::string digits = fmt::format("{:.4g}", value * shown.factor);
  return shown.name.empty() ? digits : digits + " " + shown.name;
}

std::string signed_readable(double value, const std::string& unit, double scale) {
  return fmt::format("{}{}", value > 0.0 ? "+" : "", readable_value(value, unit, scale));
}

} // namespace pta::harness
