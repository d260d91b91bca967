#pragma once
// A recording of the rig (docs/recording-file.md): at every control period the valve command sent in answer to the
// sample, the travel and the chamber pressure; and the checks that refuse what the analysis cannot use.

#include "model/plant.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace pta::diagnose {

struct Recording {
  std::string source;        ///< the file, for messages
  std::vector<double> t;     ///< s
  std::vector<double> v;     ///< valve command in [-1, 1], sent in answer to the sample of its row
  std::vector<double> z;     ///< m, travel as measured
  std::vector<double> p_rel; ///< Pa above ambient, as measured
  [[nodiscard]] size_t size() const { return t.size(); }
};

/// A recording the analysis cannot use; the message names the source, the sample and the rule.
class RecordingError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

inline constexpr double shortest_recording = 2.0; ///< s

/// The median of the steps between successive times (s): a recording's period, whatever a few late samples did.
/// Needs at least two times.
[[nodiscard]] double median_step(const std::vector<double>& times);

/// Checks the recording against the rules of docs/recording-file.md (finite values, time increasing at one period
/// without gaps, at least 2 s, v in [-1, 1], inside the plant's maps) and returns its period in s.
double check_recording(const Recording& recording, const model::Plant& plant);

} // namespace pta::diagnose
