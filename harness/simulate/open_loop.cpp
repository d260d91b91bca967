#include "harness/simulate/open_loop.hpp"

#include "harness/io/csv.hpp"
#include "model/file/plant_file.hpp"

#include <fmt/format.h>

#include <memory>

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

namespace {
constexpr double max_samples = 1e7; ///< beyond, the samples alone would take gigabytes

} // namespace

std::vector<OpenLoopSample> simulate_valve_file(const SimulateRequest& options) {
  const model::Plant plant = file::load_plant(options.plant);
  const CsvTable table = read_csv(options.valve);
  const std::vector<double> t = table.quantity("t", "s"), v = table.quantity("v", "");
  std::unique_ptr<ValveProfile> profile;
  try {
    profile = std::make_unique<ValveProfile>(t, v);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(options.valve + ": " + e.what());
  }
  if (!(options.duration >= 0.0))
    throw std::runtime_error(fmt::format("--duration {} s: must be a positive number of seconds (none: the profile's "
                                         "last time)",
                                         options.duration));
  const OpenLoopSettings settings{options.period, options.duration > 0.0 ? options.duration : profile->end_time(),
                                  options.substeps};
  const double ambient = plant.gas().ambient_pressure, supply = plant.valve().supply_pressure;
  const double initial_pressure = options.initial_pressure.value_or(plant.map_range().p_min);
  if (!(initial_pressure > -ambient && initial_pressure <= supply - ambient))
    throw std::invalid_argument(fmt::format("--initial-pressure {} Pa: must lie in (-{}, {}] Pa, above vacuum and at "
                                            "most the supply (relative to ambient {} Pa)",
                                            initial_pressure, ambient, supply - ambient, ambient));
  if (!(settings.duration / settings.period <= max_samples))
    throw std::invalid_argument(
        options.duration > 0.0 ? fmt::format("--duration {} s at --period {} s: more than {} samples",
                                             settings.duration, settings.period, max_samples)
                               : fmt::format("{}: the profile ends at t = {} s, more than {} samples at --period {} s",
                                             options.valve, settings.duration, max_samples, settings.period));
  const model::PlantState initial = plant.rest_state(initial_pressure);
  const model::PlantOutputs at_rest = plant.outputs(initial, 0.0);
  if (!(at_rest.volume > 0.0) || !std::isfinite(initial.z))
    throw std::invalid_argument(fmt::format("--initial-pressure {} Pa: the plant's maps give no rest there (z = {} m, "
                                            "volume = {} m^3)",
                                            initial_pressure, initial.z, at_rest.volume));
  const std::vector<OpenLoopSample> samples = simulate_open_loop(plant, *profile, initial, settings);
  for (const OpenLoopSample& s : samples)
    if (!std::isfinite(s.state.z) || !std::isfinite(s.state.z_dot) || !std::isfinite(s.state.p_rel))
      throw std::runtime_error(fmt::format("{}: the simulation is not finite from t = {} s (z = {} m, p_rel = {} Pa): "
                                           "check the plant's values",
                                           options.plant, s.t, s.state.z, s.state.p_rel));
  return samples;
}

} // namespace pta::harness
