#include "diagnose/evidence.hpp"

#include "model/effects.hpp"

#include <cmath>
#include <numeric>

namespace pta::diagnose {
namespace {

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const auto n = static_cast<double>(a.size());
  const double mean_a = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mean_b = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    ab += (a[k] - mean_a) * (b[k] - mean_b);
    aa += (a[k] - mean_a) * (a[k] - mean_a);
    bb += (b[k] - mean_b) * (b[k] - mean_b);
  }
  return aa > 0.0 && bb > 0.0 ? ab / std::sqrt(aa * bb) : 0.0;
}

double rms(const std::vector<double>& x) {
  double sum = 0.0;
  for (double value : x) sum += value * value;
  return x.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(x.size()));
}

/// Fraction of autocorrelations at lags 1..50 outside the 99 % band of white noise.
double whiteness(const std::vector<double>& residual) {
  const size_t n = residual.size();
  if (n < 100) return 0.0;
  const double mean = std::accumulate(residual.begin(), residual.end(), 0.0) / static_cast<double>(n);
  double zero_lag = 0.0;
  for (double r : residual) zero_lag += (r - mean) * (r - mean);
  if (zero_lag == 0.0) return 0.0;
  constexpr int lags = 50;
  int outside = 0;
  for (int lag = 1; lag <= lags; ++lag) {
    double sum = 0.0;
    for (size_t k = static_cast<size_t>(lag); k < n; ++k) sum += (residual[k] - mean) * (residual[k - lag] - mean);
    if (std::abs(sum / zero_lag) > 2.58 / std::sqrt(static_cast<double>(n))) ++outside;
  }
  return static_cast<double>(outside) / lags;
}

} // namespace

Evidence gather_evidence(const Model& m, const ShootingData& data, const Prediction& prediction) {
  const Recording& r = *data.recording;
  const model::Plant& plant = *m.plant;
  const model::RigPhysics physics(plant, m.conditions.effects, m.relief);
  const emulator::SensorSettings& sensor = m.conditions.sensor;
  const size_t n = r.size();
  // The smoothed estimates need a few samples either side; the ends are left out.
  const size_t margin = 20;
  Evidence e;
  e.first_sample = margin;
  std::vector<double> velocity_sign, travel, force, pressure, small_valve, closed_above_ambient, flow_change;
  const auto lag_samples = static_cast<size_t>(std::lround(0.01 / data.period));
  for (size_t k = margin; k + margin < n; ++k) {
    const model::PlantState x{data.z.value[k] - sensor.position_offset, data.z.rate[k],
                              data.p_rel.value[k] - sensor.pressure_offset};
    const model::RigPhysicsState state = physics.at(x);
    const model::RigPhysicsState rate = physics.derivative(state, r.v[k]);
    const double mass = plant.load().mass;
    e.velocity.push_back(x.z_dot);
    e.mechanical_error.push_back(mass * (data.z.acceleration[k] - rate.plant.z_dot));
    e.pneumatic_error.push_back(data.p_rel.rate[k] - rate.plant.p_rel);
    velocity_sign.push_back(std::tanh(x.z_dot / 1e-3));
    travel.push_back(x.z);
    force.push_back(plant.maps().evaluate(x.z, x.p_rel).force.value);
    pressure.push_back(x.p_rel);
    small_valve.push_back(std::abs(r.v[k]) < 0.05 ? r.v[k] : 0.0);
    closed_above_ambient.push_back(std::abs(r.v[k]) < 0.02 ? x.p_rel : 0.0);
    const double earlier = physics.valve_mass_flow(x, r.v[k >= lag_samples ? k - lag_samples : 0]);
    flow_change.push_back(earlier - physics.valve_mass_flow(x, r.v[k]));
  }
  e.mechanical_rms = rms(e.mechanical_error);
  e.pneumatic_rms = rms(e.pneumatic_error);
  const auto add = [&](const char* signature, const char* suggests, const std::vector<double>& signal) {
    e.correlations.push_back(
        {signature, suggests, correlation(e.mechanical_error, signal), correlation(e.pneumatic_error, signal)});
  };
  add("sign of velocity", "coulomb_friction, stribeck_friction", velocity_sign);
  add("travel", "stiffness_error, position_offset", travel);
  add("PTA force", "force_gain", force);
  add("pressure", "pressure_offset, polytropic_exponent", pressure);
  add("valve near zero", "valve_dead_band", small_valve);
  add("valve closed above ambient", "leak_conductance", closed_above_ambient);
  add("flow 10 ms earlier minus now", "valve_delay", flow_change);

  std::vector<double> residual_z, residual_p;
  for (size_t k = 0; k < n; ++k)
    if (!std::isnan(prediction.z[k])) {
      residual_z.push_back(prediction.z[k] - r.z[k]);
      residual_p.push_back(prediction.p_rel[k] - r.p_rel[k]);
    }
  e.whiteness_z = whiteness(residual_z);
  e.whiteness_p = whiteness(residual_p);
  return e;
}

} // namespace pta::diagnose
