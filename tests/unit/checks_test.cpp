// Checks on a recorded trace (harness/checks): the progress lines' "checks so far" look only at moves that have
// ended, and a sweep's verdict is the shortest T before the first failing one.

#include "harness/trace.hpp"

#include <gtest/gtest.h>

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
      c.threshold = 2e-4;
      scenario.checks.push_back(c);
    }
    for (int k = 1; k <= 4000; ++k) {
      TraceRow row;
      row.t = k * 1e-3;
      row.y_d = 0.02;
      row.z = row.t < 2.05 ? 0.02 : 0.021; // windows include both ends
      row.has_status = true;
      trace.push_back(row);
    }
  }
};

TEST(Checks, ChecksSoFarLookOnlyAtMovesThatHaveEnded) {
  const TwoMoves run;
  EXPECT_TRUE(evaluate_finished_checks(run.scenario, run.trace, 1.9).empty()); // move 1's window ends at 2.0 s
  const auto after_first = evaluate_finished_checks(run.scenario, run.trace, 2.5);
  ASSERT_EQ(after_first.size(), 1U);
  EXPECT_TRUE(after_first[0].passed);
  const auto all = evaluate_finished_checks(run.scenario, run.trace, 4.0);
  ASSERT_EQ(all.size(), 2U);
  EXPECT_FALSE(all[1].passed);
  EXPECT_NEAR(all[1].value, 1e-3, 1e-12);
}

TEST(Checks, SweepVerdictIsTheShortestTBeforeTheFirstFailure) {
  TwoMoves run;
  for (Check& c : run.scenario.checks) c.probe = true;
  run.scenario.sweep = Sweep{true, 0.018, 0.026, {1.0, 0.8}, {1, 2}, 0.9};
  const auto results = evaluate_checks(run.scenario, run.trace, 0.0);
  ASSERT_EQ(results.size(), 3U);
  const CheckResult& verdict = results.back();
  EXPECT_EQ(verdict.check.kind, "sweep_shortest_duration");
  EXPECT_DOUBLE_EQ(verdict.value, 1.0); // T = 0.8 s (move 2) fails
  EXPECT_FALSE(verdict.passed);          // 1.0 s is above the 0.9 s required
  EXPECT_NE(verdict.message.find("T = 0.800 s fails"), std::string::npos) << verdict.message;
  EXPECT_NE(verdict.message.find("max |e| 1.000 mm"), std::string::npos) << verdict.message;
}

} // namespace
} // namespace pta::harness
