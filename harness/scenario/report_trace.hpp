#pragma once
// The trace as the HTML report draws it, reduced as the rows come: of each of a few thousand slices of the run it
// keeps the first and the last row, the row where the controller status first appears, and the rows holding each
// plotted quantity's lowest and highest value; every saturated span is kept (gaps narrower than a slice merged). A
// plot's pixel column spans about two slices, so every peak and saturation shows as in full, and an hour's run
// holds as few rows as a minute's. The full-rate data is in signals.csv.

#include "harness/report/plot.hpp"
#include "harness/scenario/scenario.hpp"
#include "harness/scenario/trace.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

class ReportTrace final : public TraceSink {
public:
  static constexpr double slices = 4096.0; ///< over the scenario's duration

  ReportTrace() = default;
  explicit ReportTrace(double duration) : slice_(duration / slices) {}
  void add(const TraceRow& row) override;
  /// Plots like the paper's Fig. 7 (position, pressure, mass flow and valve over emulated time) and the tracking
  /// error, as one figure (harness/report/plot.hpp): each check's limit drawn where it is a level of a plotted
  /// quantity, each failed check marked where and when it failed.
  [[nodiscard]] std::string html(const Scenario& scenario, const std::vector<CheckResult>& checks) const;
  /// The kept rows, in time order (the slice being gathered included).
  [[nodiscard]] std::vector<TraceRow> rows() const;

  static constexpr size_t quantities = 11; ///< the lines of the five panels

private:
  /// The kept rows of the slice gathered in slice_rows_, appended to `out` in time order.
  void append_slice(std::vector<TraceRow>& out) const;

  double slice_ = 1.0;               ///< s of emulated time per slice
  std::vector<TraceRow> kept_;       ///< of the closed slices, in time order
  std::vector<TraceRow> slice_rows_; ///< every row of the slice being gathered (a second's at most for an hour)
  double slice_end_ = -INFINITY;     ///< s: where the slice being gathered ends
  std::vector<plot::Span> saturated_;
  bool previous_saturated_ = false;
};

} // namespace pta::harness
