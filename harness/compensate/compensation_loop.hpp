#pragma once
// The loop from a diagnosis back to control (docs/compensation.md): the scenario run, its recording diagnosed against
// the controller's model, a controller file compensating what the diagnosis is sure of, the scenario run again with
// it, and the gain per move. What `pta-harness compensate` does.

#include "diagnose/diagnose.hpp"
#include "harness/report/junit.hpp"
#include "harness/scenario/scenario.hpp"

#include <string>
#include <utility>
#include <vector>

namespace pta::harness {

struct CompensateRequest {
  std::string scenario;                ///< file
  std::string out;                     ///< output folder; empty: out/compensate-NAME
  std::string bin_dir;                 ///< where pta-emulator and pta-controller are
  bool inproc = false;                 ///< both runs in this process
  bool rig = false;                    ///< a rig target may drive real hardware
  bool compress = false;               ///< each run's frames.log and signals.csv gzip-compressed
  std::vector<std::string> candidates; ///< for the diagnosis; empty: all
  bool cut_breakaways = false;         ///< for the diagnosis: no segment spans a stick-slip breakaway
  /// Each compensated value's departure from nominal reversed: the wrong sign forced, which the loop's check must
  /// catch (docs/compensation.md).
  bool reverse = false;
};

/// How one move was tracked, from a run's signals.csv over the move's window (from its start to the next move's).
struct MoveTracking {
  double max_error = 0.0;       ///< m: max |y_d - z|
  double rms_error = 0.0;       ///< m
  double saturated = 0.0;       ///< s the valve saturated
  double integrator_peak = 0.0; ///< Pa: max |k_I integral|
  size_t samples = 0;
};
/// What the diagnosis found of the position sensor, where compensated: the travel judged is the reading less the
/// offset, its lag undone (z = r - offset + lag dr/dt, the rate from a centred least-squares line over 51 samples).
struct PositionSensorFound {
  double offset = 0.0; ///< m
  double lag = 0.0;    ///< s
};
/// Per move of the scenario, in order, on the travel the diagnosis found.
[[nodiscard]] std::vector<MoveTracking> move_tracking(const Scenario& scenario, const std::string& signals_csv,
                                                      const PositionSensorFound& sensor);

/// What the controller is given of a diagnosis, and what it is not, with why.
struct CompensationChoice {
  std::vector<std::pair<std::string, double>> compensated;  ///< effect, value in its unit
  std::vector<std::pair<std::string, std::string>> refused; ///< effect, why
};
/// The causes of a diagnosis the controller can compensate and the diagnosis is sure of: none when it is
/// `unexplained` (what remains could be anything, the named causes' values with it), none of those it left
/// `ambiguous`, none the controller cannot compensate. `reverse`: each value's departure from nominal reversed.
[[nodiscard]] CompensationChoice choose_compensation(const diagnose::Diagnosis& diagnosis, bool reverse);

struct CompensateOutcome {
  Scenario scenario;
  std::string out_dir;
  diagnose::Verdict verdict = diagnose::Verdict::none;
  CompensationChoice choice;
  std::vector<MoveTracking> before, after; ///< after: empty when nothing was compensated
  /// Against the emulator, the same scenario without its hidden effects and faults: what compensation can reach.
  std::vector<MoveTracking> clean;
  double rms_before = 0.0, rms_after = 0.0, rms_clean = 0.0; ///< m: over every move
  /// The loop's check: compensated, the RMS error over the moves rises by no more than 20 % and no move's max error
  /// by more than 20 % or 2 um (what the noise moves them by), and the scenario's checks pass.
  bool passed = true;
  /// Against the emulator: the RMS error at least halved or within 1.5 times the clean run's (docs/compensation.md).
  bool gained = false;
  std::string message;
  /// The loop's testcases, as a run's: `compensation_gain` (skipped when nothing was compensated) and, where the
  /// scenario names what it expects (`compensation: gain` or `refused`), `compensation expected`.
  JunitSuite suite;
  /// No testcase failed: exit 0.
  [[nodiscard]] bool all_passed() const;
};

/// The gain table's rows for the terminal: move, then before -> after of each measure.
[[nodiscard]] std::vector<std::string> gain_rows(const CompensateOutcome& outcome);

/// Runs the loop into request.out (before/, diagnosis/, plant.yaml, controller.yaml, clean/, after/, summary.json,
/// junit.xml, report.html), which this process holds meanwhile. Throws on bad input, as `run` and `diagnose` do.
[[nodiscard]] CompensateOutcome compensate(const CompensateRequest& request);

} // namespace pta::harness
