#include "controller/feedforward.hpp"

#include "model/polynomial_map.hpp"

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

PressureSolution solve_pressure(const model::Plant& model, double z, double force) {
  const model::MapRange& range = model.map_range();
  const model::PolynomialMaps* polynomial = model.polynomial_maps();
  if (polynomial == nullptr || polynomial->force().degree_p > 2) {
    const model::ChamberMaps& maps = model.maps();
    if (force <= maps.evaluate(z, range.p_min).force.value) return {range.p_min, InverseStatus::below_range};
    if (force >= maps.evaluate(z, range.p_max).force.value) return {range.p_max, InverseStatus::above_range};
    return bracketed_newton(maps, z, force, range.p_min, range.p_max);
  }
  // F(z, p) = a0 + a1 p + a2 p^2 at this z, evaluated as the maps do (Horner in z, then in p; tension only).
  const model::PolynomialSurface& s = polynomial->force();
  double a[3] = {0.0, 0.0, 0.0};
  for (int j = 0; j <= s.degree_p; ++j)
    for (int i = s.degree_z; i >= 0; --i) a[j] = a[j] * z + s.coefficient(i, j);
  const auto force_at = [&a](double p) { return std::max(0.0, (a[2] * p + a[1]) * p + a[0]); };
  if (force <= force_at(range.p_min)) return {range.p_min, InverseStatus::below_range};
  if (force >= force_at(range.p_max)) return {range.p_max, InverseStatus::above_range};
  const double p = rising_root(a[0] - force, a[1], a[2]);
  if (p >= range.p_min && p <= range.p_max) return {p, InverseStatus::ok};
  return bracketed_newton(model.maps(), z, force, range.p_min, range.p_max);
}

FeedforwardPoint feedforward(const model::Plant& model, const Reference& reference) {
  const model::Load& load = model.load();
  // Eq (15) solved for F: m1 (y'' - g) + d1 y' + k1 y.
  const double force = load.mass * (reference.y_ddot - model::standard_gravity) + load.damping * reference.y_dot +
                       load.stiffness * reference.y;
  const PressureSolution pressure = solve_pressure(model, reference.y, force);
  FeedforwardPoint out;
  out.status = pressure.status;
  out.x_d = {reference.y, reference.y_dot, pressure.p_rel};
  const model::ControlAffine fg = model.control_affine(out.x_d);
  const model::MapSample& f = fg.chamber.force;
  out.alpha = ((f.d_dz - load.stiffness) * fg.f[0] - load.damping * fg.f[1] + f.d_dp * fg.f[2]) / load.mass;
  out.beta = f.d_dp * fg.g[2] / load.mass;
  out.u_ff = (reference.y_dddot - out.alpha) / out.beta;
  return out;
}

} // namespace pta::controller
