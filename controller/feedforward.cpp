#include "controller/feedforward.hpp"

#include "model/maps/polynomial_map.hpp"

#include <algorithm>
#include <cmath>

namespace pta::controller {
namespace {

/// Root of a0 + a1 p + a2 p^2 = 0 on the rising side of the parabola, or NaN when there is none.
double rising_root(double a0, double a1, double a2) {
  if (std::abs(a2) < 1e-300) return a1 != 0.0 ? -a0 / a1 : NAN;
  const double discriminant = a1 * a1 - 4.0 * a2 * a0;
  if (discriminant < 0.0) return NAN;
  // Rising side: F_p = a1 + 2 a2 p > 0, i.e. the root with + sqrt; written without cancellation.
  const double root_d = std::sqrt(discriminant);
  return a1 >= 0.0 ? -2.0 * a0 / (a1 + root_d) : (-a1 + root_d) / (2.0 * a2);
}

PressureSolution bracketed_newton(const model::ChamberMaps& maps, double z, double force, double lo, double hi) {
  double p = 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const model::MapSample f = maps.evaluate(z, p).force;
    const double residual = f.value - force;
    (residual > 0.0 ? hi : lo) = p;
    double next = f.d_dp > 0.0 ? p - residual / f.d_dp : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - p) <= 1e-12 * std::max(1.0, std::abs(p))) return {next, InverseStatus::ok};
    p = next;
  }
  return {p, InverseStatus::ok};
}

} // namespace

namespace detail {

PressureSolution solve_quadratic_pressure(const model::Plant& model, const std::array<double, 3>& a, double z,
                                          double force) {
  const model::MapRange& range = model.map_range();
  // Evaluated as the maps do (Horner in p; tension only).
  const auto force_at = [&a](double p) { return std::max(0.0, (a[2] * p + a[1]) * p + a[0]); };
  if (force <= force_at(range.p_min)) return {range.p_min, InverseStatus::below_range};
  if (force >= force_at(range.p_max)) return {range.p_max, InverseStatus::above_range};
  const double p = rising_root(a[0] - force, a[1], a[2]);
  if (p >= range.p_min && p <= range.p_max) return {p, InverseStatus::ok};
  return bracketed_newton(model.maps(), z, force, range.p_min, range.p_max);
}

} // namespace detail

FrictionForce friction_force(const model::Friction& f, double v) {
  if (f.coulomb == 0.0 && f.stribeck == 0.0) return {};
  // m/s: of 0.1, 0.3, 1 and 3 mm/s, 0.3 tracked Coulomb and Stribeck friction best (tests/unit/compensation_test.cpp):
  // smoother, the move starts late against the stuck mass; sharper, the force asked for steps.
  constexpr double smoothing = 3e-4;
  const double ratio = v / f.stribeck_velocity, peak = f.stribeck * std::exp(-ratio * ratio);
  const double level = f.coulomb + peak, level_slope = -2.0 * ratio / f.stribeck_velocity * peak;
  const double sign = std::tanh(v / smoothing), sign_slope = (1.0 - sign * sign) / smoothing;
  return {level * sign, level_slope * sign + level * sign_slope};
}

PressureSolution solve_pressure(const model::Plant& model, double z, double force) {
  const model::PolynomialMaps* polynomial = model.polynomial_maps();
  if (polynomial != nullptr && polynomial->force().degree_p <= 2)
    return detail::solve_quadratic_pressure(model, polynomial->force().coefficients_in_p(z), z, force);
  const model::MapRange& range = model.map_range();
  const model::ChamberMaps& maps = model.maps();
  if (force <= maps.evaluate(z, range.p_min).force.value) return {range.p_min, InverseStatus::below_range};
  if (force >= maps.evaluate(z, range.p_max).force.value) return {range.p_max, InverseStatus::above_range};
  return bracketed_newton(maps, z, force, range.p_min, range.p_max);
}

} // namespace pta::controller
