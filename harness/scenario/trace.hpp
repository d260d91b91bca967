#pragma once
// What a run recorded, one row per control period (sensor frame), and what its checks found.

#include "harness/scenario/scenario.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace pta::harness {

struct TraceRow {
  double t = 0.0;                  ///< s, emulated (sensor frames x period)
  double z = 0.0;                  ///< m, sensor
  double p_rel = 0.0;              ///< Pa, sensor
  double y_d = 0.0;                ///< m, controller status A
  double x3_d = 0.0;               ///< Pa, controller status A
  double u_ff = 0.0, u_fb = 0.0;   ///< kg/s, controller status B
  double u_min = 0.0, u_max = 0.0; ///< kg/s: the valve's limits at the measured state, on the controller's model
  double v = 0.0;                  ///< valve command
  double integrator = 0.0;         ///< Pa, k_I x integral
  bool saturated = false;
  bool watchdog = false;       ///< the rig's valve watchdog bit
  bool valve_answered = false; ///< a valve command answered this sensor frame
  bool has_status = false;     ///< both halves of the controller status (A, B) have arrived by now (values held)
  /// Status A arrived in this period: y_d, x3_d and saturated are this period's, not held from the one before (A
  /// and B alternate at 500 Hz each). Checks that compare the reference with the measurement use only these rows.
  bool reference_fresh = false;
};

/// Where the recorder hands each period's row once it is complete (its controller status and valve command in).
class TraceSink {
public:
  virtual ~TraceSink() = default;
  virtual void add(const TraceRow& row) = 0;
};

struct CheckResult {
  std::string name; ///< e.g. "move 4: overshoot"
  Check check;
  double value = 0.0; ///< measured, SI
  bool passed = false;
  std::string message; ///< measured value and threshold in words; a failure says when and in which move
  double at = NAN;     ///< s of emulated time: when the value judged occurred; NaN: no one instant
  /// Why the check was not judged: the run stopped before the span it looks at ended, and what stopped it. Empty: it
  /// was judged. A skipped check neither passes nor fails; the one root cause fails once, where it is reported.
  std::string skipped;
};

/// One judged move of a sweep: its T, whether every probe of it passed, and why not.
struct SweepStep {
  double duration = 0.0; ///< T in s
  int move = 0;          ///< 1-based
  bool passed = false;
  double saturated_fraction = 0.0; ///< of the transition
  std::string why;                 ///< the failing probes' messages
};

/// What a run counted beside the trace, for the whole-run checks.
struct RunCounts {
  double overruns = 0.0;               ///< the emulator's missed real-time deadlines
  double sensor_frames_lost = 0.0;     ///< sensor frames the counter shows missing (dropped, dropout)
  double controller_stopped_at = -1.0; ///< emulated s when the controller stopped mid-run (killed, died, or the run
                                       ///< was cut short); negative when it ran to the end
  double longest_sensor_gap = 0.0;     ///< wall s between two sensor frames (real time; 0 in lockstep)
  double longest_sensor_gap_at = -1.0; ///< emulated s of the frame that ended it
};

} // namespace pta::harness
