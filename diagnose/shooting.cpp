#include "diagnose/shooting.hpp"

#include "model/effects.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pta::diagnose {
namespace {

/// What the sensors hold: the position's lag and the reading its play leaves, the pressure's lag; offsets removed.
struct Sensed {
  double lagged_z = 0.0, z = 0.0; ///< m
  double p_rel = 0.0;             ///< Pa
};

/// The replay's model of one recording: the measured state at a sample, and one period of the rig from a state.
class Stepper {
public:
  Stepper(const Model& m, const model::RigPhysics& physics, const ShootingData& data)
      : m_(m), physics_(physics), data_(data), wall_(physics.wall_temperature()), spool_(data.recording->v) {
    // The valve and its tube delay the command by `lag` periods, a fraction of one included: over the first part of
    // a period the spool still holds the command before.
    const double lag = std::max(m.conditions.valve_delay, 0.0) / data.period;
    whole_ = static_cast<std::ptrdiff_t>(std::floor(lag));
    fraction_ = lag - static_cast<double>(whole_);
    // The spool's lag follows the commands alone: it is run over the whole recording once (before the delay, with
    // which it commutes), from rest at the first command.
    for (size_t k = 1; k < spool_.size(); ++k)
      spool_[k] = model::lag_step(spool_[k - 1], data.recording->v[k], data.period, m.conditions.spool_lag);
  }
  /// The state at sample k with the gas at `temperature` (K): the measured one, less the sensors' offsets, and
  /// ahead of the reading by what the sensors' lags hold back. A lag tau reads y = x - tau x' + ..., so x(t) is
  /// about y(t + tau): read ahead in the smoothed signal, which keeps the noise of a value, not of a rate times tau.
  /// The play of the position reading holds it half its width behind a travel that moves.
  [[nodiscard]] model::RigPhysicsState measured(size_t k, double temperature) const {
    const emulator::SensorSettings& sensor = m_.conditions.sensor;
    model::RigPhysicsState x =
        physics_.at({ahead(data_.z.value, k, sensor.position_lag) - sensor.position_offset + behind_play(k),
                     ahead(data_.z.rate, k, sensor.position_lag),
                     ahead(data_.p_rel.value, k, sensor.pressure_lag) - sensor.pressure_offset});
    x.gas_mass *= wall_ / temperature;
    return x;
  }
  /// What the sensors hold at sample k, offsets removed: the smoothed readings, the lag of the position ahead of its
  /// reading by what the play holds back.
  [[nodiscard]] Sensed sensed(size_t k) const {
    const emulator::SensorSettings& sensor = m_.conditions.sensor;
    const double z = data_.z.value[k] - sensor.position_offset;
    return {z + behind_play(k), z, data_.p_rel.value[k] - sensor.pressure_offset};
  }
  /// One period of the sensors towards the plant's state x.
  [[nodiscard]] Sensed sense(const Sensed& held, const model::PlantState& x) const {
    const emulator::SensorSettings& sensor = m_.conditions.sensor;
    const double lagged_z = model::lag_step(held.lagged_z, x.z, data_.period, sensor.position_lag);
    return {lagged_z, model::play_step(held.z, lagged_z, sensor.position_backlash),
            model::lag_step(held.p_rel, x.p_rel, data_.period, sensor.pressure_lag)};
  }
  /// From sample k to k + 1.
  [[nodiscard]] model::RigPhysicsState advance(const model::RigPhysicsState& x, size_t k) const {
    const auto n = static_cast<std::ptrdiff_t>(k);
    model::RigPhysicsState next = x;
    if (fraction_ > 1e-9) next = physics_.advance(next, command(n - whole_ - 1), fraction_ * data_.period, 1);
    return physics_.advance(next, command(n - whole_), (1.0 - fraction_) * data_.period, 1);
  }
  /// The gas temperature (K) at every sample. With heat exchange it is a state no sensor measures: it is followed
  /// over the whole recording with the measured travel and pressure imposed at every step, so that a segment after a
  /// fast fill starts hot as the rig's gas does. Without, the wall's.
  [[nodiscard]] std::vector<double> gas_temperatures() const {
    std::vector<double> out(data_.recording->size(), wall_);
    if (!(m_.conditions.effects.heat_time_constant > 0.0)) return out;
    for (size_t k = 0; k + 1 < out.size(); ++k) {
      const double next = physics_.gas_temperature(advance(measured(k, out[k]), k));
      out[k + 1] = std::isfinite(next) && next > 0.0 ? next : out[k];
    }
    return out;
  }

private:
  /// m: how far the play holds the position reading behind the travel at sample k: half its width while the travel
  /// moves, none at rest, where it stopped within the play is unknown. Moving is 0.1 mm/s or more of the smoothed rate,
  /// a little above its noise at 1 um and 1 kHz: of 1, 0.3, 0.1 and 0.03 mm/s it fitted a foreign rig's backlash best.
  [[nodiscard]] double behind_play(size_t k) const {
    constexpr double moving = 1e-4; // m/s
    const double rate = data_.z.rate[k], half = m_.conditions.sensor.position_backlash / 2;
    return rate >= moving ? half : rate <= -moving ? -half : 0.0;
  }
  /// signal at sample k + lag / period, linear between samples, held at the end.
  [[nodiscard]] double ahead(const std::vector<double>& signal, size_t k, double lag) const {
    const double position = static_cast<double>(k) + std::max(lag, 0.0) / data_.period;
    const double last = static_cast<double>(signal.size() - 1);
    if (position >= last) return signal.back();
    const auto i = static_cast<size_t>(position);
    const double fraction = position - static_cast<double>(i);
    return signal[i] + fraction * (signal[i + 1] - signal[i]);
  }
  [[nodiscard]] double command(std::ptrdiff_t k) const {
    return spool_[static_cast<size_t>(std::max<std::ptrdiff_t>(k, 0))];
  }
  const Model& m_;
  const model::RigPhysics& physics_;
  const ShootingData& data_;
  double wall_;               ///< K
  std::vector<double> spool_; ///< the spool at every sample, before the delay
  std::ptrdiff_t whole_ = 0;  ///< periods of valve delay
  double fraction_ = 0.0;     ///< and the fraction of one
};

/// The replays of the segments of one part: calls emit(k, z, p_rel) for every predicted sample k, as the sensor
/// reads it, and end_segment() after each segment.
template <class Emit, class EndSegment>
void replay_part(const Model& m, const ShootingData& data, bool validation, const Emit& emit,
                 const EndSegment& end_segment) {
  const model::RigPhysics physics(*m.plant, m.conditions.effects, m.relief);
  const Stepper stepper(m, physics, data);
  const std::vector<double> temperatures = stepper.gas_temperatures();
  const emulator::SensorSettings& sensor = m.conditions.sensor;
  for (const Segment& s : data.segments) {
    if (s.validation != validation) continue;
    model::RigPhysicsState x = stepper.measured(s.begin, temperatures[s.begin]);
    Sensed sensed = stepper.sensed(s.begin);
    for (size_t k = s.begin; k < s.end; ++k) {
      x = stepper.advance(x, k);
      sensed = stepper.sense(sensed, x.plant);
      emit(k + 1, sensed.z + sensor.position_offset, sensed.p_rel + sensor.pressure_offset);
    }
    end_segment();
  }
}

} // namespace

Smoothed smooth(std::span<const double> signal, double period, int half_width) {
  const int width = 2 * half_width + 1;
  constexpr int degree = 3;
  // coefficients[c + h] holds, for a sample at offset c from its window's centre, the weights of value, rate and
  // acceleration over the window.
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> weights;
  for (int c = -half_width; c <= half_width; ++c) {
    Eigen::MatrixXd basis(width, degree + 1);
    for (int i = 0; i < width; ++i)
      for (int power = 0; power <= degree; ++power) basis(i, power) = std::pow(i - half_width - c, power);
    const Eigen::MatrixXd solve = basis.colPivHouseholderQr().solve(Eigen::MatrixXd::Identity(width, width));
    Eigen::Matrix<double, 3, Eigen::Dynamic> w(3, width);
    w.row(0) = solve.row(0);
    w.row(1) = solve.row(1) / period;
    w.row(2) = 2.0 * solve.row(2) / (period * period);
    weights.push_back(w);
  }
  const auto n = static_cast<std::ptrdiff_t>(signal.size());
  Smoothed out;
  out.value.resize(signal.size());
  out.rate.resize(signal.size());
  out.acceleration.resize(signal.size());
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::ptrdiff_t centre =
        std::clamp<std::ptrdiff_t>(k, half_width, std::max<std::ptrdiff_t>(n - 1 - half_width, half_width));
    const auto& w = weights[static_cast<size_t>(k - centre + half_width)];
    double estimate[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < width; ++i) {
      const std::ptrdiff_t j = std::clamp<std::ptrdiff_t>(centre - half_width + i, 0, n - 1);
      for (int row = 0; row < 3; ++row) estimate[row] += w(row, i) * signal[static_cast<size_t>(j)];
    }
    out.value[static_cast<size_t>(k)] = estimate[0];
    out.rate[static_cast<size_t>(k)] = estimate[1];
    out.acceleration[static_cast<size_t>(k)] = estimate[2];
  }
  return out;
}

namespace {
/// The stick-slip breakaways of samples [first, last): where the smoothed rate leaves rest (below 0.3 mm/s for 3 ms
/// or more) and reaches a slide (2 mm/s) within 10 ms, cut from there until the mass is at rest again for 10 ms, or
/// for 60 ms. Whether a model breaks away in this period or the next is decided by a fraction of a newton (the jump
/// feeds itself as the breakaway fades), so no replay from a segment's start times the jump; each piece after one
/// starts again from the measured state, at rest after a short jump, sliding steadily in a move.
std::vector<Breakaway> breakaways(const std::vector<double>& rate, size_t first, size_t last, double period) {
  constexpr double still = 3e-4, sliding = 2e-3; // m/s
  const auto periods = [&](double seconds) { return static_cast<size_t>(std::lround(seconds / period)); };
  std::vector<Breakaway> cuts;
  for (size_t k = first; k < last;) {
    if (std::abs(rate[k]) >= still) {
      ++k;
      continue;
    }
    size_t left = k;
    while (left < last && std::abs(rate[left]) < still) ++left;
    const bool slides_off =
        std::any_of(rate.begin() + static_cast<std::ptrdiff_t>(left),
                    rate.begin() + static_cast<std::ptrdiff_t>(std::min(left + periods(0.01), last)),
                    [&](double r) { return std::abs(r) >= sliding; });
    if (left - k >= periods(0.003) && slides_off) {
      size_t restart = left, at_rest = 0;
      for (; restart < last && restart < left + periods(0.06) && at_rest < periods(0.01); ++restart)
        at_rest = std::abs(rate[restart]) < still ? at_rest + 1 : 0;
      cuts.push_back({left, restart});
      k = restart;
    } else {
      k = left;
    }
  }
  return cuts;
}
} // namespace

ShootingData prepare_shooting(const Recording& recording, double period, double segment_duration, bool cut_breakaways) {
  ShootingData data;
  data.recording = &recording;
  data.period = period;
  // About 10 ms either side: the sensor noise averages out, a valve's step in pressure still shows.
  const int half_width = std::max(2, static_cast<int>(std::lround(0.01 / period)));
  // Each stretch between gaps alone: smoothed without the samples across a gap, cut into segments that end before it.
  std::vector<size_t> stretch_begins{0};
  for (const Gap& gap : gaps_of(recording, period)) stretch_begins.push_back(gap.before);
  stretch_begins.push_back(recording.size());
  for (Smoothed* out : {&data.z, &data.p_rel}) {
    out->value.reserve(recording.size());
    out->rate.reserve(recording.size());
    out->acceleration.reserve(recording.size());
  }
  const size_t length = std::max<size_t>(2, static_cast<size_t>(std::lround(segment_duration / period)));
  // Between breakaways a piece shorter than a segment (holds between stick-slip jumps last tens of ms) is one
  // segment of its own down to 20 ms.
  const size_t shortest = std::max<size_t>(2, static_cast<size_t>(std::lround(0.02 / period)));
  size_t count = 0;
  const auto add = [&](size_t begin, size_t end) { data.segments.push_back({begin, end, count++ % 3 == 1}); };
  for (size_t i = 0; i + 1 < stretch_begins.size(); ++i) {
    const size_t first = stretch_begins[i], last = stretch_begins[i + 1];
    for (const auto& [signal, out] : {std::pair{&recording.z, &data.z}, std::pair{&recording.p_rel, &data.p_rel}}) {
      const Smoothed part = smooth(std::span(*signal).subspan(first, last - first), period, half_width);
      out->value.insert(out->value.end(), part.value.begin(), part.value.end());
      out->rate.insert(out->rate.end(), part.rate.begin(), part.rate.end());
      out->acceleration.insert(out->acceleration.end(), part.acceleration.begin(), part.acceleration.end());
    }
    std::vector<Breakaway> found = breakaways(data.z.rate, first, last, period);
    data.breakaways.insert(data.breakaways.end(), found.begin(), found.end());
    if (!cut_breakaways) {
      for (size_t begin = first; begin + length < last; begin += length) add(begin, begin + length);
      continue;
    }
    size_t begin = first;
    found.push_back({last, last});
    for (const Breakaway& cut : found) {
      for (; begin + length < cut.from; begin += length) add(begin, begin + length);
      if (begin + shortest < cut.from) add(begin, cut.from - 1);
      begin = cut.to;
    }
  }
  return data;
}

void predict(const Model& m, const ShootingData& data, bool validation, Prediction& out) {
  const size_t n = data.recording->size();
  out.z.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.p_rel.assign(n, std::numeric_limits<double>::quiet_NaN());
  replay_part(
      m, data, validation,
      [&](size_t k, double z, double p) {
        out.z[k] = z;
        out.p_rel[k] = p;
      },
      [] {});
}

Prediction predict_all(const Model& m, const ShootingData& data) {
  Prediction all, held_out;
  predict(m, data, false, all);
  predict(m, data, true, held_out);
  for (size_t k = 0; k < all.z.size(); ++k)
    if (std::isnan(all.z[k])) {
      all.z[k] = held_out.z[k];
      all.p_rel[k] = held_out.p_rel[k];
    }
  return all;
}

void residuals(const Model& m, const ShootingData& data, bool validation, std::vector<double>& out,
               std::vector<size_t>& segment_ends) {
  const Recording& r = *data.recording;
  out.clear();
  segment_ends.clear();
  // A model that blows up (a parameter far off) gets a large, finite residual: the fit turns away from it.
  constexpr double blown_up = 1e3;
  replay_part(
      m, data, validation,
      [&](size_t k, double z, double p) {
        const double ez = (z - r.z[k]) / data.scale_z, ep = (p - r.p_rel[k]) / data.scale_p;
        out.push_back(std::isfinite(ez) ? ez : blown_up);
        out.push_back(std::isfinite(ep) ? ep : blown_up);
      },
      [&] { segment_ends.push_back(out.size()); });
}

} // namespace pta::diagnose
