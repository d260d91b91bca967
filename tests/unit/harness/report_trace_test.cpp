// The report's reduced trace (harness/scenario/report_trace): an hour's run keeps as few rows as a minute's, and a
// one-period spike or saturation still shows.

#include "harness/scenario/report_trace.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace pta::harness {
namespace {

nlohmann::json figure_json(const std::string& html) {
  const std::string open = "<script type=\"application/json\">";
  const size_t from = html.find(open) + open.size();
  return nlohmann::json::parse(html.substr(from, html.find("</script>", from) - from));
}

TEST(ReportTrace, AnHoursRunKeepsBoundedRowsWithEveryPeakAndSaturation) {
  for (const double duration : {60.0, 3600.0}) {
    ReportTrace trace(duration);
    const auto periods = static_cast<long>(duration * 1000);
    const long spike = periods / 3, saturated = 2 * periods / 3;
    for (long k = 1; k <= periods; ++k) {
      TraceRow row;
      row.t = static_cast<double>(k) * 1e-3;
      row.z = 0.02 + 1e-4 * std::sin(row.t) + (k == spike ? 5e-3 : 0.0); // m
      row.has_status = true;
      row.saturated = k == saturated;
      trace.add(row);
    }
    const std::vector<TraceRow> rows = trace.rows();
    EXPECT_LE(static_cast<double>(rows.size()), 24 * ReportTrace::slices) << duration << " s";
    EXPECT_DOUBLE_EQ(rows.front().t, 1e-3);
    EXPECT_DOUBLE_EQ(rows.back().t, static_cast<double>(periods) * 1e-3) << "the x axis ends where the run does";
    EXPECT_TRUE(std::any_of(rows.begin(), rows.end(), [&](const TraceRow& r) { return r.z > 0.024; }))
        << duration << " s: the one-period spike is gone";
    const nlohmann::json position = figure_json(trace.html(Scenario{}, {}))["panels"][0];
    ASSERT_EQ(position["alerts"].size(), 1u) << duration << " s: the one-period saturation is gone";
    EXPECT_DOUBLE_EQ(position["alerts"][0][0].get<double>(), static_cast<double>(saturated) * 1e-3);
  }
}

TEST(ReportTrace, EachLimitIsDrawnOverItsMoveAndEachFailureMarkedWhenItFailed) {
  Scenario s;
  s.duration = 4.0;
  s.moves = {{0.5, 0.020, 1.0}, {2.0, 0.018, 1.0}};
  ReportTrace trace(s.duration);
  for (int k = 1; k <= 4000; ++k) {
    TraceRow row;
    row.t = k * 1e-3;
    row.has_status = true;
    row.y_d = 0.02;
    row.z = 0.02 - (k == 2500 ? 30e-6 : 1e-6); // m: the error peaks in move 2
    trace.add(row);
  }
  const auto result = [](int move, double value, double at) {
    CheckResult r;
    r.name = "move " + std::to_string(move) + ": max_tracking_error";
    r.check.kind = "max_tracking_error";
    r.check.move = move;
    r.check.limits.below = 20e-6; // m
    r.value = value;
    r.passed = value < 20e-6;
    r.at = at;
    return r;
  };
  const CheckResult passed = result(1, 1e-6, 1.0), failed = result(2, 30e-6, 2.5);
  const nlohmann::json error = figure_json(trace.html(s, {passed, failed}))["panels"][1];
  EXPECT_EQ(error["y_label"], "tracking error y_d - z [mm]");
  EXPECT_EQ(error["limits"], nlohmann::json::parse(R"([[0.5, 2.0, 0.02, "max |e| limit"], [0.5, 2.0, -0.02, ""],
                                                     [2.0, 4.0, 0.02, "max |e| limit"], [2.0, 4.0, -0.02, ""]])"))
      << "mm, over each move's window";
  ASSERT_EQ(error["markers"].size(), 1u) << "the failure alone";
  EXPECT_EQ(error["markers"][0], nlohmann::json::parse(R"([2.5, 0.03, "move 2: max_tracking_error fails"])"))
      << "at its time, on the error's line";
}

} // namespace
} // namespace pta::harness
