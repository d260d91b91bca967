#pragma once
// Multiple shooting of a model over a recording: the recording is cut into segments of a few hundred ms,
// each started from the measured state (smoothed) and driven by the recorded valve commands, so that a slow drift
// cannot pile up into an error that hides a fast effect. The model is the rig's own: model::RigPhysics under the
// conditions of emulator::RigConditions (hidden effects, valve delay, sensor offsets), as the emulator runs it.

#include "diagnose/recording.hpp"
#include "emulator/rig.hpp"

#include <span>
#include <vector>

namespace pta::diagnose {

/// Local polynomial (Savitzky-Golay) estimates of a measured signal and its derivatives, per sample.
struct Smoothed {
  std::vector<double> value, rate, acceleration; ///< unit, unit/s, unit/s^2
};
/// Fits a cubic (value, rate and acceleration from the one fit) over 2 half_width + 1 samples around each one,
/// shifted inward at the ends.
[[nodiscard]] Smoothed smooth(std::span<const double> signal, double period, int half_width);

/// Samples [begin, end]: the model starts from the measured state at begin and predicts begin + 1 .. end.
struct Segment {
  size_t begin = 0, end = 0;
  bool validation = false; ///< held out: never fitted on
};

/// Samples [from, to) of a stick-slip breakaway the measured travel shows: from where it leaves rest until it is at
/// rest again (prepare_shooting).
struct Breakaway {
  size_t from = 0, to = 0;
};

/// What the replay needs of a recording, prepared once.
struct ShootingData {
  const Recording* recording = nullptr;
  double period = 0.0; ///< s
  Smoothed z, p_rel;   ///< m, Pa and their derivatives
  std::vector<Segment> segments;
  std::vector<Breakaway> breakaways;   ///< of the measured travel; cut out of the segments where asked
  double scale_z = 1.0, scale_p = 1.0; ///< m, Pa: the residuals are divided by these (the nominal misfit)
};
/// Segments of segment_duration (s) within each stretch between gaps (gaps_of), each stretch smoothed alone; every
/// third segment, counted from the second, is held out for validation. The stick-slip breakaways the measured travel
/// shows are listed; with cut_breakaways no segment spans one (docs/diagnosis.md, "Friction and backlash").
[[nodiscard]] ShootingData prepare_shooting(const Recording& recording, double period, double segment_duration,
                                            bool cut_breakaways = false);

/// Predicted z (m) and p_rel (Pa) as the sensor would read them, at every sample a segment predicts.
struct Prediction {
  std::vector<double> z, p_rel; ///< NaN where no segment of the part predicts
};

/// The model under test: the plant and the conditions of the rig (the nominal ones plus candidate effects).
struct Model {
  const model::Plant* plant = nullptr;
  emulator::RigConditions conditions;
  model::Relief relief = emulator::RigSettings{}.relief;
};

/// Replays the segments of one part (validation or not) into `out` (sized to the recording).
void predict(const Model& model, const ShootingData& data, bool validation, Prediction& out);
/// All segments.
[[nodiscard]] Prediction predict_all(const Model& model, const ShootingData& data);

/// The residuals of one part, (z - z_measured) / scale_z and (p - p_measured) / scale_p per predicted sample, in
/// segment order, written into `residuals` (resized); segment_ends[k] is the end of segment k's residuals.
void residuals(const Model& model, const ShootingData& data, bool validation, std::vector<double>& residuals,
               std::vector<size_t>& segment_ends);

/// How well a prediction matches: fit% (docs/background.md section 4: 100 (1 - |y - yhat| / |y - mean y|)), RMS and max
/// |error|.
struct Agreement {
  double fit_z = 0.0, fit_p = 0.0; ///< %
  double rms_z = 0.0, max_z = 0.0; ///< m
  double rms_p = 0.0, max_p = 0.0; ///< Pa
  size_t samples = 0;
};
/// Over the samples where `include(k)` holds and the prediction has a value.
template <class Include>
[[nodiscard]] Agreement agreement(const Recording& r, const Prediction& p, const Include& include);

} // namespace pta::diagnose

#include <cmath>

template <class Include>
pta::diagnose::Agreement pta::diagnose::agreement(const Recording& r, const Prediction& p, const Include& include) {
  Agreement a;
  double sum_z = 0.0, sum_p = 0.0;
  for (size_t k = 0; k < r.size(); ++k)
    if (!std::isnan(p.z[k]) && include(k)) {
      ++a.samples;
      sum_z += r.z[k];
      sum_p += r.p_rel[k];
    }
  if (a.samples == 0) return a;
  const double mean_z = sum_z / static_cast<double>(a.samples), mean_p = sum_p / static_cast<double>(a.samples);
  double error_z = 0.0, error_p = 0.0, spread_z = 0.0, spread_p = 0.0;
  for (size_t k = 0; k < r.size(); ++k)
    if (!std::isnan(p.z[k]) && include(k)) {
      const double ez = p.z[k] - r.z[k], ep = p.p_rel[k] - r.p_rel[k];
      error_z += ez * ez;
      error_p += ep * ep;
      spread_z += (r.z[k] - mean_z) * (r.z[k] - mean_z);
      spread_p += (r.p_rel[k] - mean_p) * (r.p_rel[k] - mean_p);
      a.max_z = std::max(a.max_z, std::abs(ez));
      a.max_p = std::max(a.max_p, std::abs(ep));
    }
  const auto count = static_cast<double>(a.samples);
  a.rms_z = std::sqrt(error_z / count);
  a.rms_p = std::sqrt(error_p / count);
  a.fit_z = spread_z > 0.0 ? 100.0 * (1.0 - std::sqrt(error_z / spread_z)) : 0.0;
  a.fit_p = spread_p > 0.0 ? 100.0 * (1.0 - std::sqrt(error_p / spread_p)) : 0.0;
  return a;
}
