#pragma once
// Log replay: a recorded rig log (frames.log, or any candump log of the rig's bus) fed to a controller build in
// lockstep, each Sensor frame once the controller answered the one before, and its valve commands compared with the
// recorded ones. The regression after a field problem: the new build on the very sensor data the rig saw.

#include "protocol/codec.hpp"
#include "protocol/transport.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

/// What a controller reads from a recorded log, in the log's order, and what the recorded controller answered.
struct RecordedLog {
  std::string path;
  std::vector<protocol::CanFrame> inputs;            ///< Sensor, MotionCommand and EmergencyStop frames
  std::vector<size_t> sensor_inputs;                 ///< the index in `inputs` of each Sensor frame
  std::vector<double> sensor_time;                   ///< s from the first Sensor frame, per Sensor frame
  std::vector<std::optional<double>> recorded_valve; ///< per Sensor frame: the spool position that answered it
};

/// Reads a candump log; throws std::runtime_error naming the file and line for a line that is not a candump line, a
/// frame of the controller's inputs that does not decode, or a log without Sensor frames.
[[nodiscard]] RecordedLog read_recorded_log(const std::string& path);

struct ReplayedSample {
  double t = 0.0; ///< s from the first Sensor frame
  int sensor_counter = 0;
  double z = 0.0, p_rel = 0.0;    ///< m, Pa: what the controller was given
  std::optional<double> recorded; ///< spool position, dimensionless
  std::optional<double> replayed;
};

struct ReplayResult {
  std::vector<ReplayedSample> samples;
  size_t compared = 0;  ///< samples with both a recorded and a replayed command
  size_t differing = 0; ///< of those, differing by more than the tolerance
  double max_difference = 0.0;
  std::optional<size_t> first_divergence; ///< sample index
  std::string error;                      ///< why the replay stopped before the log's end, empty when it did not
};

/// The peer's turn while the replay waits for an answer: an in-process controller handles its frames; for a process,
/// a check that it still runs (it throws std::runtime_error when it ended).
using PeerTurn = std::function<void()>;

/// Replays `log` to the controller on `bus`: the roll call (until its heartbeat), the lockstep start, then each input
/// in order, a Sensor frame's answer awaited for at most `answer_timeout` s of wall time. Commands differing by more
/// than `tolerance` (spool position) count as differences.
[[nodiscard]] ReplayResult replay_log(const RecordedLog& log, protocol::Transport& bus, const PeerTurn& turn,
                                      double tolerance, double answer_timeout);

} // namespace pta::harness
