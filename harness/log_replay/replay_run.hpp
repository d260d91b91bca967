#pragma once
// A recorded rig log fed to a controller build (or the project's controller in this process) in lockstep: where its
// valve commands differ from the recorded ones, as replay.csv, a report page and a verdict (docs/replay.md).

#include <string>

namespace pta::harness {

struct ReplayRequest {
  std::string log; ///< candump log of the rig's bus (a run's frames.log, or any format of docs/recording-file.md)
  std::string controller_build; ///< the executable; empty: pta-controller in `bin_dir`
  bool inproc = false;          ///< the project's controller in this process instead of a build
  std::string controller;       ///< controller file; empty: the one of the run whose summary.json is beside the log
  std::string out;              ///< output folder; empty: replay/ beside the log
  double tolerance = 1.5e-5;    ///< the largest spool-position difference that is none: half of SpoolPosition's step
  std::string bin_dir;          ///< where pta-controller is
};

struct ReplayOutcome {
  std::string out_dir;
  std::string verdict;  ///< one line
  bool stopped = false; ///< the replay could not go on (result.error): nothing was judged
  bool differs = false; ///< a valve command differs from the recorded one
};

/// Replays and writes replay.csv and report.html into the output folder. Throws std::runtime_error on a request
/// that cannot replay (a log without valve commands answering sensor frames, --inproc with a build).
[[nodiscard]] ReplayOutcome replay_into_folder(const ReplayRequest& request);

} // namespace pta::harness
