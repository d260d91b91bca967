// Checks on a recorded trace (harness/scenario/checks): the progress lines' "checks so far" (a sweep's T run so far)
// look only at moves that have ended, and a sweep's verdict is the shortest T before the first failing one.

#include "harness/run/run_report.hpp"
#include "harness/scenario/check_kinds.hpp"
#include "harness/scenario/checks.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>

namespace pta::harness {
namespace {

/// Two moves of 1 s each from 18 mm, a trace that tracks the first exactly and misses the second by 1 mm.
struct TwoMoves {
  Scenario scenario;
  std::vector<TraceRow> trace;
  TwoMoves() {
    scenario.duration = 4.0;
    scenario.moves = {{0.5, 0.026, 1.0}, {2.0, 0.018, 1.0}};
    for (int move = 1; move <= 2; ++move) {
      Check c;
      c.kind = "max_tracking_error";
      c.move = move;
      c.limits.below = 2e-4;
      scenario.checks.push_back(c);
    }
    for (int k = 1; k <= 4000; ++k) {
      TraceRow row;
      row.t = k * 1e-3;
      row.y_d = 0.02;
      row.z = row.t < 2.05 ? 0.02 : 0.021; // windows include both ends
      row.has_status = row.reference_fresh = true;
      trace.push_back(row);
    }
  }
};

/// The checks of `scenario` on the rows of `trace` up to `now` (s), fed one by one as a run feeds them.
CheckRunner runner_on(const Scenario& scenario, const std::vector<TraceRow>& trace, double now = INFINITY) {
  CheckRunner runner(scenario);
  for (const TraceRow& row : trace)
    if (row.t <= now) runner.add(row);
  return runner;
}

std::vector<CheckResult> evaluate_checks(const Scenario& scenario, const std::vector<TraceRow>& trace,
                                         const RunCounts& counts) {
  return runner_on(scenario, trace).results(counts, false);
}

std::string checks_so_far(const Scenario& scenario, const std::vector<TraceRow>& trace, double now) {
  return runner_on(scenario, trace, now).so_far(now);
}

// docs/scenario-file.md's check tables list the kinds a scenario may write, each with the unit summary.json gives it.
TEST(Checks, TheDocsTablesOfCheckKindsAreTheGeneratedOnes) {
  test::expect_generated_docs("docs/scenario-file.md", "harness::check_kinds_markdown()", check_kinds_markdown(),
                              "harness_test");
}

// The schema dashboards validate summary.json against (pta-harness schema) lists every kind and unit.
TEST(Checks, TheSummarySchemaListsEveryKindAndUnit) {
  const nlohmann::json schema = summary_schema();
  const nlohmann::json& check = schema.at("properties").at("checks").at("items").at("properties");
  std::vector<std::string> kinds, units;
  for (const CheckKind& kind : check_kinds) {
    kinds.emplace_back(kind.name);
    if (std::find(units.begin(), units.end(), kind.unit) == units.end()) units.emplace_back(kind.unit);
  }
  EXPECT_EQ(check.at("kind").at("enum").get<std::vector<std::string>>(), kinds);
  std::vector<std::string> schema_units = check.at("unit").at("enum").get<std::vector<std::string>>();
  std::sort(schema_units.begin(), schema_units.end());
  std::sort(units.begin(), units.end());
  EXPECT_EQ(schema_units, units);
}

TEST(Checks, ChecksSoFarLookOnlyAtMovesThatHaveEnded) {
  const TwoMoves run;
  EXPECT_TRUE(runner_on(run.scenario, run.trace, 1.9).finished(1.9).empty()); // move 1's window ends at 2.0 s
  const auto after_first = runner_on(run.scenario, run.trace, 2.5).finished(2.5);
  ASSERT_EQ(after_first.size(), 1U);
  EXPECT_TRUE(after_first[0].passed);
  const auto all = runner_on(run.scenario, run.trace, 4.0).finished(4.0);
  ASSERT_EQ(all.size(), 2U);
  EXPECT_FALSE(all[1].passed);
  EXPECT_NEAR(all[1].value, 1e-3, 1e-12);
}

TEST(Checks, SweepVerdictIsTheShortestTBeforeTheFirstFailure) {
  TwoMoves run;
  for (Check& c : run.scenario.checks) c.probe = true;
  run.scenario.sweep = Sweep{true, 0.018, 0.026, {1.0, 0.8}, {1, 2}, 0.9};
  const auto results = evaluate_checks(run.scenario, run.trace, {});
  ASSERT_EQ(results.size(), 3U);
  const CheckResult& verdict = results.back();
  EXPECT_EQ(verdict.check.kind, "sweep_shortest_duration");
  EXPECT_DOUBLE_EQ(verdict.value, 1.0); // T = 0.8 s (move 2) fails
  EXPECT_FALSE(verdict.passed);         // 1.0 s is above the 0.9 s required
  EXPECT_NE(verdict.message.find("T = 0.800 s fails"), std::string::npos) << verdict.message;
  EXPECT_NE(verdict.message.find("max |e| 1.000 mm"), std::string::npos) << verdict.message;
}

TEST(Checks, ProgressCountsTheChecksOrTheSweepsSteps) {
  TwoMoves run;
  EXPECT_EQ(checks_so_far(run.scenario, run.trace, 1.9), "no per-move check has ended yet"); // it read "0 of 0 pass"
  EXPECT_EQ(checks_so_far(run.scenario, run.trace, 2.5), "checks so far: 1 of 1 pass");
  EXPECT_NE(checks_so_far(run.scenario, run.trace, 4.0).find("checks so far: 1 of 2 pass (move 2: max_tracking_error"),
            std::string::npos);
  // As a sweep the checks are probes: the line counts the T run so far (it read "checks so far: 0 of 0 pass").
  for (Check& c : run.scenario.checks) c.probe = true;
  run.scenario.sweep = Sweep{true, 0.018, 0.026, {1.0, 0.8}, {1, 2}, 0.9};
  EXPECT_EQ(checks_so_far(run.scenario, run.trace, 1.9), "sweep: 0 of 2 T run");
  EXPECT_EQ(checks_so_far(run.scenario, run.trace, 2.5), "sweep: 1 of 2 T run, T = 1.000 s passes");
  const std::string done = checks_so_far(run.scenario, run.trace, 4.0);
  EXPECT_EQ(done.rfind("sweep: 2 of 2 T run, T = 1.000 s passes, T = 0.800 s fails (max_tracking_error: ", 0), 0U)
      << done;
}

/// One move of 1 s at 0.5 s from 18 to 26 mm in a 3 s run, traced at 1 kHz as the recorder does: the reference of
/// eq (25) arrives in every other period (status A), the rows between hold it. `z` tracks it with `error` (m).
struct OneMove {
  Scenario scenario;
  std::vector<TraceRow> trace;
  explicit OneMove(double error = 0.0) {
    scenario.duration = 3.0;
    scenario.initial_position = 0.018;
    scenario.moves = {{0.5, 0.026, 1.0}};
    for (int k = 1; k <= 3000; ++k) {
      TraceRow row;
      row.t = k * 1e-3;
      const double s = std::clamp((row.t - 0.5) / 1.0, 0.0, 1.0);
      const double y = 0.018 + 0.008 * std::pow(s, 4) * (35 - 84 * s + 70 * s * s - 20 * s * s * s);
      row.reference_fresh = k % 2 == 1; // the first row has its status
      row.y_d = row.reference_fresh ? y : trace.back().y_d;
      row.x3_d = row.reference_fresh ? 3e4 * (y - 0.018) / 0.008 + 2.7e4 : trace.back().x3_d;
      row.p_rel = 3e4 * (y - 0.018) / 0.008 + 2.7e4;
      row.z = y + error;
      row.has_status = true;
      trace.push_back(row);
    }
  }
  /// The one check of this kind on this trace.
  CheckResult evaluate(Check c, const RunCounts& counts = {}) {
    scenario.checks = {c};
    return evaluate_checks(scenario, trace, counts).front();
  }
};

/// A check of `kind` whose limit is `limit` as its kind writes `below: X` (or the upper end of its range).
Check check(const std::string& kind, double limit, int move = 1) {
  Check c;
  c.kind = kind;
  c.move = move;
  switch (check_kind(kind)->limit) {
  case CheckLimit::below: c.limits.below = limit; break;
  case CheckLimit::at_most:
  case CheckLimit::range:
  case CheckLimit::below_or_above: c.limits.at_most = limit; break;
  case CheckLimit::expected: c.limits.expected = true; break;
  }
  return c;
}

Check range(const std::string& kind, double lower, double upper, int move = 0) {
  Check c = check(kind, upper, move);
  c.limits.at_least = lower;
  return c;
}

TEST(Checks, TrackingErrorPairsTheReferenceWithTheMeasurementOfItsPeriod) {
  // Exact tracking: 0. Pairing the held reference with the next period's z would report |y_d'| x 1 ms = 15 um.
  OneMove exact;
  EXPECT_EQ(exact.evaluate(check("max_tracking_error", 1e-6)).value, 0.0);
  for (TraceRow& row : exact.trace) row.reference_fresh = true; // as if every held row were fresh
  EXPECT_GT(exact.evaluate(check("max_tracking_error", 1e-6)).value, 1e-5);
}

TEST(Checks, MaxTrackingErrorPassesBelowItsLimitAndFailsAbove) {
  EXPECT_TRUE(OneMove(5e-5).evaluate(check("max_tracking_error", 1e-4)).passed);
  EXPECT_FALSE(OneMove(2e-4).evaluate(check("max_tracking_error", 1e-4)).passed);
}

TEST(Checks, RmsTrackingErrorPassesBelowItsLimitAndFailsAbove) {
  const CheckResult small = OneMove(5e-5).evaluate(check("rms_tracking_error", 1e-4));
  EXPECT_TRUE(small.passed);
  EXPECT_NEAR(small.value, 5e-5, 1e-15);
  EXPECT_FALSE(OneMove(2e-4).evaluate(check("rms_tracking_error", 1e-4)).passed);
}

TEST(Checks, MaxPressureErrorComparesTheReferenceWithItsIntegrator) {
  OneMove run;
  EXPECT_TRUE(run.evaluate(check("max_pressure_error", 100.0)).passed);
  for (TraceRow& row : run.trace) row.integrator = 150.0; // p_ref = x3_d + integrator, 150 Pa above p
  const CheckResult off = run.evaluate(check("max_pressure_error", 100.0));
  EXPECT_FALSE(off.passed);
  EXPECT_DOUBLE_EQ(off.value, 150.0);
}

TEST(Checks, SaturatedCountsTheTransitionsSaturatedPeriods) {
  OneMove run;
  Check expected = check("saturated", 0.0);
  Check not_expected = expected;
  not_expected.limits.expected = false;
  EXPECT_FALSE(run.evaluate(expected).passed);
  EXPECT_TRUE(run.evaluate(not_expected).passed);
  for (TraceRow& row : run.trace) row.saturated = row.t > 1.0 && row.t <= 1.25;
  const CheckResult saturated = run.evaluate(expected);
  EXPECT_TRUE(saturated.passed);
  EXPECT_NEAR(saturated.value, 0.25, 0.002);
  EXPECT_FALSE(run.evaluate(not_expected).passed);
}

TEST(Checks, OvershootBelowAndAbove) {
  OneMove run;
  for (TraceRow& row : run.trace)
    if (row.t > 1.6 && row.t < 1.8) row.z = 0.0263; // 0.3 mm beyond the target after the transition
  Check below = check("overshoot", 1e-4), above = check("overshoot", 0.0);
  above.limits = CheckLimits{};
  above.limits.at_least = 2e-4;
  EXPECT_FALSE(run.evaluate(below).passed);
  EXPECT_TRUE(run.evaluate(above).passed);
  EXPECT_NEAR(run.evaluate(below).value, 3e-4, 1e-12);
  EXPECT_TRUE(OneMove().evaluate(below).passed);
  EXPECT_FALSE(OneMove().evaluate(above).passed);
}

TEST(Checks, SettleTimeIsTheLastExitFromTheBand) {
  OneMove run;
  Check settle = check("settle_time", 0.1);
  settle.band = 2e-5;
  EXPECT_TRUE(run.evaluate(settle).passed);
  for (TraceRow& row : run.trace)
    if (row.t > 1.5 && row.t <= 1.7) row.z = 0.02605;
  const CheckResult late = run.evaluate(settle);
  EXPECT_FALSE(late.passed);
  EXPECT_NEAR(late.value, 0.2, 1e-9);
}

TEST(Checks, IntegratorMeanAfterTheMoveLiesInItsRange) {
  OneMove run;
  const Check holds = range("integrator_mean", 15.0, 60.0, 1);
  EXPECT_FALSE(run.evaluate(holds).passed); // nothing held: no leak
  for (TraceRow& row : run.trace) row.integrator = row.t > 1.4 ? 30.0 : 0.0;
  const CheckResult held = run.evaluate(holds);
  EXPECT_TRUE(held.passed);
  EXPECT_DOUBLE_EQ(held.value, 30.0);
  for (TraceRow& row : run.trace) row.integrator = 90.0;
  EXPECT_FALSE(run.evaluate(holds).passed);
}

TEST(Checks, SteadyStateErrorIsTheOffsetLeftAtRest) {
  EXPECT_TRUE(OneMove().evaluate(check("steady_state_error", 1e-6)).passed);
  OneMove low(-3e-5); // rests 30 um short of the target
  const CheckResult offset = low.evaluate(check("steady_state_error", 1e-5));
  EXPECT_FALSE(offset.passed);
  EXPECT_NEAR(offset.value, 3e-5, 1e-12);
  for (TraceRow& row : low.trace) // 1 mm beyond for 0.1 s of the 1.5 s rest weighs in by its share: 67 um
    if (row.t > 1.5 && row.t <= 1.6) row.z += 1e-3;
  EXPECT_NEAR(low.evaluate(check("steady_state_error", 1e-5)).value, std::abs(-3e-5 + 1e-3 * 0.1 / 1.5), 1e-7);
}

TEST(Checks, TravelWithinAndPressureBelowLookAtEveryReading) {
  OneMove run;
  EXPECT_TRUE(run.evaluate(range("travel_within", 0.0179, 0.0261)).passed);
  EXPECT_TRUE(run.evaluate(check("pressure_below", 6e4, 0)).passed);
  run.trace[2000].z = 0.0262;
  run.trace[2000].p_rel = 6e4;
  EXPECT_FALSE(run.evaluate(range("travel_within", 0.0179, 0.0261)).passed);
  EXPECT_FALSE(run.evaluate(check("pressure_below", 6e4, 0)).passed);
}

TEST(Checks, CountsOfTheRunAgainstTheirLimits) {
  OneMove run;
  EXPECT_TRUE(run.evaluate(check("deadline_misses", 2.0, 0), {2.0, 0.0}).passed);
  EXPECT_FALSE(run.evaluate(check("deadline_misses", 2.0, 0), {3.0, 0.0}).passed);
  const Check lost = range("sensor_frames_lost", 100.0, 600.0);
  EXPECT_TRUE(run.evaluate(lost, {0.0, 300.0}).passed);
  EXPECT_FALSE(run.evaluate(lost, {0.0, 0.0}).passed);   // the fault did not act
  EXPECT_FALSE(run.evaluate(lost, {0.0, 900.0}).passed); // far more than it should
}

TEST(Checks, RigResponsiveNamesTheStallsLengthAndTime) {
  OneMove run;
  RunCounts counts;
  counts.longest_sensor_gap = 0.004;
  counts.longest_sensor_gap_at = 2.5;
  EXPECT_TRUE(run.evaluate(check("rig_responsive", 0.25, 0), counts).passed);
  counts.longest_sensor_gap = 2.013;
  const CheckResult stalled = run.evaluate(check("rig_responsive", 0.25, 0), counts);
  EXPECT_FALSE(stalled.passed);
  EXPECT_NE(stalled.message.find("no sensor frame for 2.013 s of wall time before t = 2.500 s"), std::string::npos)
      << stalled.message;
}

TEST(Checks, ControllerResponsiveNamesAStallUntilTheControllerStopped) {
  OneMove run;
  const Check responsive = check("controller_responsive", 0.25, 0);
  for (TraceRow& row : run.trace) row.valve_answered = row.t > 0.01; // start-up: not the controller's stall
  const CheckResult answered = run.evaluate(responsive);
  EXPECT_TRUE(answered.passed) << answered.message;
  EXPECT_EQ(answered.value, 0.0);
  for (TraceRow& row : run.trace) row.valve_answered = row.valve_answered && !(row.t > 1.0 && row.t <= 1.5);
  const CheckResult stalled = run.evaluate(responsive);
  EXPECT_FALSE(stalled.passed);
  EXPECT_NEAR(stalled.value, 0.5, 1e-9);
  EXPECT_NE(stalled.message.find("no valve command for 0.500 s of sensor frames from t = 1.001 s"), std::string::npos)
      << stalled.message;
  for (TraceRow& row : run.trace) row.valve_answered = row.t <= 1.5 || (row.t > 1.7 && row.t < 1.71);
  RunCounts killed;
  killed.controller_stopped_at = 1.5; // killed: what follows is not its to answer
  EXPECT_TRUE(run.evaluate(responsive, killed).passed);
  killed.controller_stopped_at = 2.0; // silent but for 1.701-1.709 s, then stopped
  const CheckResult then_stopped = run.evaluate(responsive, killed);
  EXPECT_FALSE(then_stopped.passed) << then_stopped.message;
  EXPECT_NEAR(then_stopped.value, 0.29, 1e-9); // the longer of 1.501-1.700 s and 1.710 s to the stop
  for (TraceRow& row : run.trace) row.valve_answered = false;
  EXPECT_FALSE(run.evaluate(responsive).passed); // never answered at all
}

TEST(Checks, AStallSkipsTheChecksOfTheMoveItHitAndFailsOnce) {
  OneMove run(1e-3); // misses by 1 mm: the tracking check fails whenever it is judged
  run.scenario.checks = {check("max_tracking_error", 2e-4), check("rig_responsive", 0.25, 0)};
  RunCounts counts;
  counts.longest_sensor_gap = 2.0;
  counts.longest_sensor_gap_at = run.scenario.moves[0].at + 0.1;
  std::vector<CheckResult> results = evaluate_checks(run.scenario, run.trace, counts);
  skip_checks_during_stall(run.scenario, counts.longest_sensor_gap_at, results);
  ASSERT_EQ(results.size(), 2u);
  EXPECT_NE(results[0].skipped.find("the rig stalled during the span"), std::string::npos) << results[0].skipped;
  EXPECT_TRUE(results[1].skipped.empty());
  EXPECT_FALSE(results[1].passed);
  counts.longest_sensor_gap = 0.01; // no stall: the tracking check is judged, and fails
  results = evaluate_checks(run.scenario, run.trace, counts);
  skip_checks_during_stall(run.scenario, counts.longest_sensor_gap_at, results);
  EXPECT_TRUE(results[0].skipped.empty());
  EXPECT_FALSE(results[0].passed);
}

TEST(Checks, SafeStateWithinMeasuresTheWatchdogFromTheControllersStop) {
  OneMove run;
  const Check safe = check("safe_state_within", 0.06, 0);
  EXPECT_FALSE(run.evaluate(safe).passed); // the controller never stopped: the fault did not act
  RunCounts stopped;
  stopped.controller_stopped_at = 1.5;
  EXPECT_FALSE(run.evaluate(safe, stopped).passed); // the watchdog never tripped
  for (TraceRow& row : run.trace) row.watchdog = row.t > 1.551;
  const CheckResult tripped = run.evaluate(safe, stopped);
  EXPECT_TRUE(tripped.passed);
  EXPECT_NEAR(tripped.value, 0.052, 1e-9);
  for (TraceRow& row : run.trace) row.watchdog = row.t > 1.6 || row.t < 1.0; // a trip before the stop is not it
  EXPECT_FALSE(run.evaluate(safe, stopped).passed);
}

TEST(Checks, SweepVerdictCanRequireTheRigsLimitToShow) {
  TwoMoves run;
  for (Check& c : run.scenario.checks) c.probe = true;
  run.scenario.sweep = Sweep{true, 0.018, 0.026, {1.0, 0.8}, {1, 2}, 1.0, 0.9};
  EXPECT_TRUE(evaluate_checks(run.scenario, run.trace, {}).back().passed); // 1.0 s passes, 0.8 s fails
  for (TraceRow& row : run.trace) row.z = 0.02; // now 0.8 s passes too: the limit did not show
  EXPECT_FALSE(evaluate_checks(run.scenario, run.trace, {}).back().passed);
}

} // namespace
} // namespace pta::harness
