// The report's reduced trace (harness/report_trace): an hour's run keeps as few rows as a minute's, and a one-period
// spike or saturation still shows.

#include "harness/report_trace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace pta::harness {
namespace {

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
    const std::string svg = trace.svg(Scenario{});
    EXPECT_NE(svg.find("class=\"alert\""), std::string::npos) << duration << " s: the one-period saturation is gone";
  }
}

} // namespace
} // namespace pta::harness
