#include "harness/open_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pta::harness {

ValveProfile::ValveProfile(std::vector<double> time, std::vector<double> position)
    : time_(std::move(time)), position_(std::move(position)) {
  if (time_.empty() || time_.size() != position_.size())
    throw std::invalid_argument("valve profile: needs at least one (t, v) point");
  for (size_t k = 0; k < time_.size(); ++k) {
    if (k > 0 && !(time_[k] > time_[k - 1]))
      throw std::invalid_argument("valve profile: time must increase (row " + std::to_string(k + 1) + ")");
    if (!(position_[k] >= -1.0 && position_[k] <= 1.0))
      throw std::invalid_argument("valve profile: v must lie in [-1, 1] (row " + std::to_string(k + 1) + ")");
  }
}

double ValveProfile::at(double t) const {
  const auto after = std::upper_bound(time_.begin(), time_.end(), t);
  if (after == time_.begin()) return 0.0; // closed before the profile starts
  return position_[static_cast<size_t>(after - time_.begin()) - 1];
}

std::vector<OpenLoopSample> simulate_open_loop(const model::Plant& plant, const ValveProfile& valve,
                                               const model::PlantState& initial, const OpenLoopSettings& settings) {
  const auto periods = static_cast<long>(std::llround(settings.duration / settings.period));
  const model::Rk4 rk4{std::max(settings.substeps, 1)};
  const model::DormandPrince reference;
  std::vector<OpenLoopSample> samples;
  samples.reserve(static_cast<size_t>(periods) + 1);
  model::PlantState x = initial;
  for (long k = 0; k <= periods; ++k) {
    const double t = static_cast<double>(k) * settings.period;
    const double v = valve.at(t + 1e-9 * settings.period);
    samples.push_back({t, v, x, plant.outputs(x, v)});
    if (k == periods) break;
    x = settings.substeps > 0 ? rk4.advance(plant, x, v, settings.period)
                              : reference.advance(plant, x, v, settings.period);
  }
  return samples;
}

} // namespace pta::harness
