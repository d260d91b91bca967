#include "model/maps/geometry_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pta::model {
namespace {

constexpr double half_pi = std::numbers::pi / 2.0;
/// Niiyama's strain factor pi/(pi - 2).
constexpr double strain_gain = std::numbers::pi / (std::numbers::pi - 2.0);

/// 1 - sin(t)/t and its derivative, by series where the difference would cancel.
struct OneMinusSinc {
  double value, slope;
};
OneMinusSinc one_minus_sinc(double t) {
  if (t < 1e-2) {
    const double t2 = t * t;
    return {t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0)), t / 3.0 * (1.0 - t2 / 10.0 * (1.0 - t2 / 28.0))};
  }
  const double s = std::sin(t), c = std::cos(t);
  return {1.0 - s / t, (s - t * c) / (t * t)};
}

/// theta in [lo, pi/2] with 1 - sin(theta)/theta = target, for target inside that interval's image.
double solve_half_angle(double target, double lo) {
  double hi = half_pi;
  double t = std::clamp(std::sqrt(6.0 * target), lo, hi);
  for (int iteration = 0; iteration < 60; ++iteration) {
    const OneMinusSinc s = one_minus_sinc(t);
    const double residual = s.value - target;
    if (residual > 0.0) hi = t;
    else lo = t;
    double next = t - residual / s.slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 * t) return next;
    t = next;
  }
  return t;
}

} // namespace

GeometryMap::GeometryMap(const ChamberGeometry& geometry) : geometry_(geometry) {
  if (!(geometry.width > 0.0 && geometry.length > 0.0 && geometry.chambers >= 1 && geometry.strain >= 0.0 &&
        geometry.dead_volume >= 0.0 && geometry.max_pressure > 0.0))
    throw std::invalid_argument("geometry map: width, length, chambers, max_pressure must be positive; "
                                "strain and dead volume not negative");
}

double GeometryMap::travel_limit() const {
  return geometry_.chambers * geometry_.length * (1.0 - 2.0 / std::numbers::pi);
}

MapRange GeometryMap::range() const {
  const double flattest = geometry_.chambers * geometry_.length * one_minus_sinc(min_half_angle).value;
  return {flattest, travel_limit(), 0.0, geometry_.max_pressure};
}

ChamberSample GeometryMap::evaluate(double z, double p_rel) const {
  const auto& [w, l0, n_chambers, ce, dead, p_top] = geometry_;
  const double n = n_chambers;
  const double p = std::max(p_rel, 0.0); // a chamber under vacuum lies flat: no force
  const double ce_p = ce * p;
  const double denom = 1.0 + strain_gain * ce_p;
  const double target = (z / (n * l0) + ce_p) / denom;
  const double target_dz = 1.0 / (n * l0 * denom);
  const double target_dp = ce * (1.0 - strain_gain * target) / denom;

  const double lowest = one_minus_sinc(min_half_angle).value;
  ChamberSample sample;
  const bool pressure_in_range = p_rel >= 0.0 && p_rel <= p_top;
  if (target >= 1.0 - 2.0 / std::numbers::pi) { // slack beyond the travel limit
    sample.force = {0.0, 0.0, 0.0, pressure_in_range};
    sample.volume = {n * w * l0 * l0 / std::numbers::pi + dead, 0.0, 0.0, pressure_in_range};
    return sample;
  }
  const bool flat = target <= lowest;
  const double theta = flat ? min_half_angle : solve_half_angle(target, min_half_angle);
  const double s = std::sin(theta), c = std::cos(theta);
  // d theta / d target = 1 / (d(1 - sin/theta)/d theta); frozen at the clamp.
  const double theta_per_target = flat ? 0.0 : 1.0 / one_minus_sinc(theta).slope;
  const double theta_dz = theta_per_target * target_dz;
  const double theta_dp = theta_per_target * target_dp;

  const double h = c / theta;                            // force per (p w L0)
  const double h_t = -(theta * s + c) / (theta * theta); // dh/dtheta
  sample.force.value = p * w * l0 * h;
  sample.force.d_dz = p * w * l0 * h_t * theta_dz;
  sample.force.d_dp = p_rel >= 0.0 ? w * l0 * (h + p * h_t * theta_dp) : 0.0;
  sample.force.in_range = pressure_in_range && !flat;

  const double t2 = theta * theta;
  const double g = (theta - s * c) / (2.0 * t2);         // volume per (n w L0^2)
  const double g_t = c * (s - theta * c) / (t2 * theta); // dg/dtheta
  const double v_scale = n * w * l0 * l0;
  sample.volume.value = v_scale * g + dead;
  sample.volume.d_dz = v_scale * g_t * theta_dz;
  sample.volume.d_dp = p_rel >= 0.0 ? v_scale * g_t * theta_dp : 0.0;
  sample.volume.in_range = sample.force.in_range;
  return sample;
}

} // namespace pta::model
