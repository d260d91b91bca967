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
/// s: the periods a time column in seconds can have; outside, it is in other units (milliseconds) or no sensor period.
inline constexpr double shortest_period = 1e-4, longest_period = 0.1;
/// m/s: no PTA moves its load this fast (the fastest feasible moves reach 0.5 m/s); a sample that jumps further in
/// one period than this allows is a spike of the sensor or the file, not travel.
inline constexpr double fastest_travel = 2.0;
/// How many times the fastest pressure rate of the plant (fastest_pressure_rate) a sample may step by before it is
/// a spike: room for a chamber that is smaller or a valve that is larger than the plant file says.
inline constexpr double spike_margin = 4.0;
/// m: travel beyond which a recording whose valve command never changes cannot be explained by noise.
inline constexpr double travel_without_valve = 1e-3;
/// Samples a recorder may drop in one gap, and the fraction of the recording's periods it may drop in all: enough for
/// the frames a loaded logger loses (a few ms at a time), too few to hide a move.
inline constexpr size_t longest_gap = 50;
inline constexpr double most_missing = 0.05;

/// Samples missing between two that follow each other in the recording.
struct Gap {
  size_t before = 0;     ///< the index of the sample after the gap; the gap lies between it and the one before
  double start = 0.0;    ///< s: the time of the last sample before it
  double duration = 0.0; ///< s: from that sample to the next one
  size_t missing = 0;    ///< periods without a sample
};
/// The gaps of a recording whose period is `period` (s): steps of more than 1.5 periods.
[[nodiscard]] std::vector<Gap> gaps_of(const Recording& recording, double period);

/// A stretch of a recording the diagnosis replays: samples [begin, end).
struct Block {
  size_t begin = 0, end = 0;
  double start = 0.0, duration = 0.0; ///< s
};
/// A recording longer than `longest` s as `longest / length` blocks of `length` s spread evenly over it, first and last
/// included, so that the fits' cost stops growing with the recording while every part of it (and a drift across it)
/// still shows; a shorter one as one block of the whole.
[[nodiscard]] std::vector<Block> blocks_of(const Recording& recording, double longest, double length);
/// The samples of the blocks, in order; a time step between two blocks is a gap to prepare_shooting, never spanned.
[[nodiscard]] Recording samples_of(const Recording& recording, const std::vector<Block>& blocks);

/// Pa/s: the fastest the plant's valve can fill or vent its chamber (choked flow into the maps' smallest volume).
[[nodiscard]] double fastest_pressure_rate(const model::Plant& plant);

/// The median of the steps between successive times (s): a recording's period, whatever a few late samples did.
/// Needs at least two times.
[[nodiscard]] double median_step(const std::vector<double>& times);

/// The standard deviation of the white noise on `values` (a sensor channel sampled fast against its signal): from
/// the third differences, which cancel a signal smooth over four samples and hold 20 times the noise's variance,
/// through their median absolute deviation, so that the moves' few fast samples do not count.
[[nodiscard]] double noise_floor(const std::vector<double>& values);

/// Checks the recording against the rules of docs/recording-file.md (finite values, time increasing at one period
/// and in seconds, gaps of whole periods up to longest_gap and most_missing in all, at least 2 s, v in [-1, 1] and
/// changing when z does, values the plant can have and steps it can make, inside the plant's maps) and returns its
/// period in s.
double check_recording(const Recording& recording, const model::Plant& plant);

} // namespace pta::diagnose
