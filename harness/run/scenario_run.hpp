#pragma once
// One scenario file run with its reports (junit.xml, summary.json, report.html) in a folder this process holds: what
// `pta-harness run` and pta.run do.

#include "harness/run/run.hpp"
#include "harness/run/run_report.hpp"

#include <string>

namespace pta::harness {

/// The run as the command line (or pta.run's keywords, of the same names) asks for it.
struct RunRequest {
  std::string scenario;         ///< file
  std::string out;              ///< output folder; empty: out/NAME
  std::string controller_build; ///< overrides the scenario's
  std::string controller_file;  ///< overrides the scenario's controller file
  std::string bus;              ///< emulator target: a bus to share instead of serving one
  std::string bin_dir;          ///< where pta-emulator, pta-controller and pta-bus are
  bool rig = false;             ///< a rig target may drive real hardware
  bool inproc = false;          ///< in this process (lockstep, the project's controller)
  bool without_faults = false;  ///< faults and hidden effects removed
  bool progress = true;         ///< progress lines for long runs
  bool compress = false;        ///< frames.log and signals.csv gzip-compressed (NAME.gz)
};

struct RunOutcome {
  Scenario scenario;
  RunResult result;
  JunitSuite suite;
  std::string out_dir;
};

/// Loads, runs and reports the scenario. A run that cannot start still leaves junit.xml and summary.json (an error
/// testcase naming the cause) and throws; FolderBusy when another process holds the folder.
[[nodiscard]] RunOutcome run_and_report(const RunRequest& request);

} // namespace pta::harness
