#pragma once
// The checks of a run, evaluated as its rows come (harness/scenario/check_kinds.hpp declares each kind): each check
// keeps only its own state, so an hour's run needs the memory of a second's.

#include "harness/scenario/check_kinds.hpp"
#include "harness/scenario/trace.hpp"

#include <string>
#include <vector>

namespace pta::harness {

/// A check the run needs whatever the scenario lists, with its default limit (added unless the scenario lists its
/// kind); `only_if_cut_short`: judged only when the run was cut short, its rows taken from the start all the same.
struct DefaultCheck {
  Check check;
  bool only_if_cut_short = false;
};

class CheckRunner {
public:
  /// The scenario's checks, then the defaults; `scenario` outlives the runner.
  explicit CheckRunner(const Scenario& scenario, const std::vector<DefaultCheck>& defaults = {});
  /// The next row of the trace (in time order, complete: its status and valve command in).
  void add(const TraceRow& row);
  /// The per-move checks (a sweep's probes too) whose move's window has ended by emulated time `now`.
  [[nodiscard]] std::vector<CheckResult> finished(double now) const;
  /// The progress line's account of the checks by emulated time `now`: "checks so far: 5 of 5 pass" (the first
  /// failing one named; "no per-move check has ended yet" before), or for a sweep "sweep: 4 of 10 T run, T = 0.700 s
  /// passes" (and the first T that fails, with why).
  [[nodiscard]] std::string so_far(double now) const;
  /// Every check (the cut-short ones when `cut_short`), then a sweep's verdict.
  [[nodiscard]] std::vector<CheckResult> results(const RunCounts& counts, bool cut_short) const;
  /// The sweep's judged moves, longest T first, from the evaluated checks; empty without a sweep.
  [[nodiscard]] std::vector<SweepStep> sweep_steps(const std::vector<CheckResult>& checks) const;

private:
  struct Slot {
    Check check;
    CheckKind kind;
    CheckWindow window;
    AnyCheckKind state;
    double fresh_rows = 0.0; ///< rows with this period's reference in the window (a per-move check needs one)
    bool only_if_cut_short = false;
  };
  [[nodiscard]] Slot slot(const Check& check, bool only_if_cut_short = false) const;
  [[nodiscard]] CheckResult judge(const Slot& slot, const CheckEvidence& evidence) const;

  const Scenario& scenario_;
  std::vector<Slot> slots_;
  std::vector<Slot> sweep_saturation_; ///< one per judged move of a sweep: its saturated fraction
};

/// s of emulated time a check looks at: its move's window (from the move's start to the next move's) or the whole run.
struct CheckSpan {
  double from = 0.0, to = 0.0;
};
[[nodiscard]] CheckSpan check_span(const Scenario& scenario, const Check& check);

/// Marks skipped each check whose span reaches past `cut_at` (emulated s where a run was cut short), with `cause`
/// (what cut it) in the reason; a kind that judges what follows the cut (safe_state_within) stays judged.
void skip_checks_after(const Scenario& scenario, double cut_at, const std::string& cause,
                       std::vector<CheckResult>& checks);
/// When the rig_responsive check failed, the per-move checks whose span holds the stall's end (emulated s) are
/// skipped: they would judge a stalled rig, and the stall fails once, as rig_responsive.
void skip_checks_during_stall(const Scenario& scenario, double stall_at, std::vector<CheckResult>& checks);

/// docs/scenario-file.md's tables of the check kinds a scenario may list, per move and for the whole run, in
/// Markdown from their declarations (tests/unit/harness/checks_test.cpp keeps the docs equal to it).
[[nodiscard]] std::string check_kinds_markdown();

} // namespace pta::harness
