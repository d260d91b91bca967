#pragma once
// pta-harness run: starts the bus, the emulator and the controller build as processes (or attaches to a rig), sends
// the scenario's moves and injections at their times, records every frame and the decoded signals, and evaluates the
// checks.

#include "emulator/command_line.hpp"
#include "harness/scenario/report_trace.hpp"
#include "harness/scenario/scenario.hpp"
#include "harness/scenario/trace.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pta::harness {

struct RunOptions {
  std::string out_dir;
  std::string bin_dir;      ///< where pta-emulator and pta-controller are
  bool rig_allowed = false; ///< --rig
  std::string bus;          ///< emulator target: a bus to share instead of serving one (socketcan:vcan0, ...)
  bool progress = true;     ///< progress lines on stderr for runs longer than a few seconds
  bool compress = false;    ///< --compress: frames.log and signals.csv written gzip-compressed, as NAME.gz
};

/// The files a run records in its folder (under NAME.gz when compressed).
inline constexpr const char* frames_log_name = "frames.log";
inline constexpr const char* signals_csv_name = "signals.csv";
/// --compress, as run, compensate and the nightly offer it.
inline constexpr const char* compress_help =
    "write frames.log and signals.csv gzip-compressed (frames.log.gz, signals.csv.gz, about a sixth of the size); "
    "diagnose, compare, replay, zcat, python-can and pandas read them as they are";
/// The name a run records `name` under: NAME, or NAME.gz when compressed.
[[nodiscard]] std::string recorded_name(const std::string& name, bool compressed);
/// The recorded file `name` of the run folder `folder`: FOLDER/NAME.gz when only that exists, else FOLDER/NAME.
[[nodiscard]] std::string recorded_path(const std::string& folder, const std::string& name);

struct ProcessReport {
  std::string name;
  std::string ended;        ///< how it ended
  bool failed = false;      ///< ended on its own before the run was over, or not cleanly
  double at = 0.0;          ///< emulated s when it was seen to end
  std::string log;          ///< path of its output
  bool by_scenario = false; ///< ended by the scenario's own fault (kill_controller_at), not by itself
};

/// s of emulated time recorded after a run is cut short (interrupted, a process ended, an error), so that the rig's
/// safe state (valve watchdog, 50 ms) is in frames.log and checked.
inline constexpr double safe_state_tail = 0.2;
/// Room a run needs in its output folder: bytes per sensor period and a reserve (docs/scenario-file.md).
inline constexpr double output_bytes_per_period = 500.0;
inline constexpr double output_reserve_bytes = 4e6;
/// Checks that the output folder `out_dir` (an OutputFolder, made and locked) has room for `periods` sensor periods of
/// output; throws std::runtime_error naming the folder.
void check_output_room(const std::string& out_dir, double periods);
/// s: the safe_state_within limit of a run cut short whose scenario sets none.
inline constexpr double safe_state_default_limit = 0.1;
/// s of wall time: the rig_responsive limit of a real-time run whose scenario sets none. 250 periods: a loaded
/// 2-core host delays a frame by tens of ms (cyclictest), a stalled rig by more.
inline constexpr double rig_responsive_default_limit = 0.25;
/// s of sensor frames: the controller_responsive limit of every run whose scenario sets none, on both clocks. The
/// same 250 periods: in lockstep every frame is answered, in real time a loaded host delays an answer by tens of ms.
inline constexpr double controller_responsive_default_limit = 0.25;

struct RunResult {
  double emulated = 0.0;    ///< s: the time of the last period recorded
  ReportTrace report_trace; ///< the rows the report draws (the full trace went to signals.csv as it came)
  std::vector<CheckResult> checks;
  std::vector<SweepStep> sweep; ///< a sweep's judged moves, longest T first; empty without a sweep
  std::vector<ProcessReport> processes;
  std::string error; ///< why the run could not complete, empty when it did
  double overruns = 0.0;
  double wall_seconds = 0.0;
  double started_at = 0.0; ///< s since the epoch (UTC), whole microseconds: the run's start, frames.log's time origin
  std::string frames_file = frames_log_name, signals_file = signals_csv_name; ///< their names in the run folder
  std::uint64_t frames = 0;
  std::uint64_t sensor_frames_lost = 0; ///< missing from the sensor counter's sequence
  bool cut_short = false;               ///< ended before its duration: interrupted, a process ended, an error
  int interrupted_by = 0;               ///< SIGINT or SIGTERM that stopped the run, 0 if none did
  bool output_failed = false;           ///< an output file could not be written (a full disk): set-up, exit 2
  double controller_stopped_at = -1.0;  ///< emulated s when the controller stopped mid-run, negative if it did not
  /// Who sent each frame of the bus: known on the bus the harness serves, not on a shared one (--bus, a rig's) nor
  /// in process (where nothing else can join). `foreign_frames`: frames a client sent that the DBC gives to another
  /// node (protocol::describe_foreign_frames), "" when none; a run with any fails.
  enum class Senders { in_process, attributed, shared_bus } senders = Senders::in_process;
  std::string foreign_frames;
  double cut_at = -1.0; ///< emulated s when the run was cut short, negative if it was not
  /// Real time: the longest wall time between two sensor frames reaching the harness (s), and the emulated time of
  /// the frame that ended it (s, negative before a second frame): a rig that stalls shows here, not in frames.log,
  /// whose stamps are the sensor periods.
  double longest_sensor_gap = 0.0, longest_sensor_gap_at = -1.0;
  /// (emulated s, wall s since the start) every 256 periods: the wall time each testcase's span took.
  std::vector<std::pair<double, double>> wall_clock;
  /// The one root cause of a run cut short, in words: the interrupt, the first process that failed, or the error.
  [[nodiscard]] std::string stop_cause() const;
  /// Wall s the run took from emulated time `from` to `to` (interpolated in wall_clock).
  [[nodiscard]] double wall_between(double from, double to) const;
  [[nodiscard]] bool passed() const;
  /// "pass", "fail" or "interrupted"; the reports say "error" for a run that could not start.
  [[nodiscard]] std::string verdict() const;
};

/// The rig the scenario asks for (plant, effects, faults and noise at the start, seed), at rest at its initial
/// position: what every target runs. Injections reach it later, as TestInject frames on the bus.
[[nodiscard]] emulator::RigDescription describe_rig(const Scenario& scenario, const model::Plant& rig_plant);

/// s since the epoch (UTC) now, in whole microseconds (what a candump time stamp carries).
[[nodiscard]] double epoch_now();

/// Runs a scenario; files go to options.out_dir (frames.log, signals.csv, process logs). Throws std::runtime_error
/// before anything starts when the scenario cannot run (rig without --rig, missing executables).
[[nodiscard]] RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

} // namespace pta::harness
