#pragma once
// Scenario files (YAML, SI units; docs/scenario-file.md): what to run a controller build against, which moves to
// send, which faults and hidden effects to inject, and which checks decide the verdict.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

/// emulator: processes on a bus; inproc: the emulator's rig and the controller node in the harness's process
/// (lockstep, same codec and frames, for fast sweeps); rig: real hardware.
enum class Target { emulator, inproc, rig };
enum class Clock { lockstep, real_time };
/// The names a scenario file gives them (target: emulator, inproc, rig; clock: lockstep, real_time), summary.json too.
[[nodiscard]] const char* to_string(Target target);
[[nodiscard]] const char* to_string(Clock clock);

/// The process name of the build under test in reports (ProcessReport::name), whatever its executable.
inline constexpr const char* controller_process_name = "controller build";

/// Why an expected failure fails (expect_failure.cause).
enum class ExpectedCause {
  check_failed,      ///< a check judged its value and found it beyond its limit (not skipped, not an error)
  controller_killed, ///< the scenario's own kill_controller_at, at that time
};
[[nodiscard]] const char* to_string(ExpectedCause cause);

/// What `pta-harness compensate` must find for the scenario (its `compensation` field); the nightly runs a scenario
/// with one through the loop.
enum class ExpectedCompensation {
  none,    ///< no expectation: a scenario for `run`
  gain,    ///< compensated, the RMS error over the moves halved or within 1.5 times the clean run's
  refused, ///< every cause the diagnosis named refused, nothing compensated
};
[[nodiscard]] const char* to_string(ExpectedCompensation expected);

struct ScenarioMove {
  double at = 0.0;       ///< s after the run's start
  double target = 0.0;   ///< m
  double duration = 1.0; ///< T in s
};

/// A fault or hidden effect sent to the emulator at a time (TestInject kind names of docs/wire-protocol.md).
struct Injection {
  double at = 0.0;
  std::string kind;
  double value = 0.0;
};

/// A check's limit as its kind writes it (harness/scenario/check_kinds.hpp), in the kind's SI unit: every bound set
/// must hold.
struct CheckLimits {
  std::optional<double> below;    ///< value < below
  std::optional<double> at_least; ///< value >= at_least
  std::optional<double> at_most;  ///< value <= at_most
  std::optional<bool> expected;   ///< whether it happens: (value > 0) == expected
  [[nodiscard]] bool hold(double value) const {
    return (!below || value < *below) && (!at_least || value >= *at_least) && (!at_most || value <= *at_most) &&
           (!expected || (value > 0.0) == *expected);
  }
};

struct Check {
  std::string kind; ///< one of check_kinds (harness/scenario/check_kinds.hpp)
  int move = 0;     ///< 1-based move the check looks at; 0 for whole-run checks
  CheckLimits limits;
  double band = 20e-6; ///< settle_time: m
  bool probe = false;  ///< a sweep's per-move check: it finds the limit, the sweep's verdict judges it
};

/// Moves of shrinking T in one direction, each followed by a slow move back: finds the shortest T the controller
/// build handles (saturation scenarios). The judged moves carry the sweep's per-move checks as probes; the verdict
/// is that every T down to `shortest_at_most` passed.
struct Sweep {
  bool inflation = true;          ///< judged moves go low -> high (inflation) or high -> low (deflation)
  double low = 0.0, high = 0.0;   ///< m
  std::vector<double> durations;  ///< s, strictly shrinking
  std::vector<int> judged_moves;  ///< 1-based move of each duration
  double shortest_at_most = 0.0;  ///< s
  double shortest_at_least = 0.0; ///< s: the rig's limit (its supply) must show: a shorter T passing means it did not
};

/// s: the longest run (an hour at 1 kHz: 3.6 million rows streamed to signals.csv, about 0.5 GB of frames.log).
inline constexpr double max_duration = 3600.0;

struct Scenario {
  std::string name;
  std::string file;
  std::string file_sha256; ///< of the bytes read: which text of the file this run is
  std::string description;
  std::string plant_path;       ///< the emulator's plant (resolved)
  std::string controller_path;  ///< controller file (resolved)
  std::string controller_build; ///< executable; empty: the project's pta-controller
  Target target = Target::emulator;
  Clock clock = Clock::lockstep;
  std::string rig_transport;                         ///< target rig only
  double initial_position = 0.018;                   ///< m: the emulated plant starts at rest there
  double position_noise = 0.0, pressure_noise = 0.0; ///< m, Pa
  unsigned seed = 1;
  std::map<std::string, double> effects; ///< from the start (pta-emulator --effect)
  std::vector<Injection> injections;     ///< at times
  double kill_controller_at = -1.0;      ///< s; >= 0 kills the controller build then (fault_controller_killed)
  std::vector<ScenarioMove> moves;
  std::vector<Check> checks;
  std::optional<Sweep> sweep;
  /// A testcase that must fail, and why: the scenario shows a failure (a controller killed mid-move). `run` still
  /// exits 1; the nightly counts the scenario as passing when exactly this testcase fails for this cause.
  std::string expect_failure;
  ExpectedCause expect_cause = ExpectedCause::check_failed;
  ExpectedCompensation compensation = ExpectedCompensation::none;
  bool cut_breakaways = false; ///< the loop's diagnosis cuts stick-slip breakaways out of its segments
  double duration = 0.0;       ///< s
};

/// Whether the scenario hides effects, injects faults or kills the controller.
[[nodiscard]] bool has_faults(const Scenario& scenario);
/// The scenario with its faults and hidden effects removed (emulator.effects, injections, kill_controller_at): what
/// `run --without-faults` runs. A scenario that still passes so tests nothing.
[[nodiscard]] Scenario without_faults(Scenario scenario);

/// Reads and checks a scenario file; throws file::FileError naming the file, the field and the rule.
[[nodiscard]] Scenario load_scenario(const std::string& path);

} // namespace pta::harness
