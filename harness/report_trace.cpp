#include "harness/report_trace.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace pta::harness {
namespace {

/// A NaN where the row has no controller status yet: the line starts where the status does.
double held(const TraceRow& r, double value) { return r.has_status ? value : NAN; }

struct Quantity {
  size_t panel;
  const char* title;
  double (*value)(const TraceRow&); ///< in the panel's unit
  plot::Stroke stroke;
  double width; ///< px
};
constexpr plot::Stroke solid = plot::Stroke::solid, dashed = plot::Stroke::dashed, dotted = plot::Stroke::dotted;

/// The panels' lines: what the reduction keeps the extremes of and what svg() draws.
constexpr std::array<Quantity, ReportTrace::quantities> lines = {{
    {0, "z", [](const TraceRow& r) { return 1e3 * r.z; }, solid, 2.0},
    {0, "y_d", [](const TraceRow& r) { return held(r, 1e3 * r.y_d); }, dashed, 2.0},
    {1, "p_rel", [](const TraceRow& r) { return r.p_rel / 1e5; }, solid, 2.0},
    {1, "p reference (x3_d + k_I integral)", [](const TraceRow& r) { return held(r, (r.x3_d + r.integrator) / 1e5); },
     dashed, 2.0},
    {1, "x3_d", [](const TraceRow& r) { return held(r, r.x3_d / 1e5); }, dotted, 1.5},
    {2, "u = u_ff + u_fb", [](const TraceRow& r) { return held(r, 1e3 * (r.u_ff + r.u_fb)); }, solid, 2.0},
    {2, "u_ff", [](const TraceRow& r) { return held(r, 1e3 * r.u_ff); }, solid, 1.2},
    {2, "u_min", [](const TraceRow& r) { return held(r, 1e3 * r.u_min); }, dashed, 1.2},
    {2, "u_max", [](const TraceRow& r) { return held(r, 1e3 * r.u_max); }, dashed, 1.2},
    {3, "v", [](const TraceRow& r) { return r.v; }, solid, 2.0},
}};

/// The position axis fitted to the travel and the reference (5 % margin, at least 0.5 mm; m): from 0 the paper's
/// 18-26 mm moves filled a third of it.
std::optional<std::pair<double, double>> position_range(const std::vector<TraceRow>& rows) {
  double low = INFINITY, high = -INFINITY;
  for (const TraceRow& row : rows) {
    low = std::min(low, row.z);
    high = std::max(high, row.z);
    if (row.has_status) {
      low = std::min(low, row.y_d);
      high = std::max(high, row.y_d);
    }
  }
  if (!(low <= high)) return std::nullopt;
  const double margin = std::max(0.05 * (high - low), 0.5e-3);
  return std::pair{low - margin, high + margin};
}

/// Each move's transition (from its start for its T), numbered when `numbered`.
std::vector<plot::Span> move_windows(const Scenario& s, bool numbered) {
  std::vector<plot::Span> spans;
  for (size_t k = 0; k < s.moves.size(); ++k)
    spans.push_back({s.moves[k].at, s.moves[k].at + s.moves[k].duration, numbered ? std::to_string(k + 1) : ""});
  return spans;
}

} // namespace

void ReportTrace::add(const TraceRow& row) {
  // A saturated period lasts until the next row; spans closer than a slice are one on the plot.
  if (previous_saturated_) saturated_.back().to = row.t;
  if (row.saturated && (saturated_.empty() || saturated_.back().to < row.t - slice_))
    saturated_.push_back({row.t, row.t, ""});
  previous_saturated_ = row.saturated;
  if (!(row.t < slice_end_)) { // the next slice
    append_slice(kept_);
    slice_rows_.clear();
    slice_end_ = (std::floor(row.t / slice_) + 1.0) * slice_;
  }
  slice_rows_.push_back(row);
}

void ReportTrace::append_slice(std::vector<TraceRow>& out) const {
  if (slice_rows_.empty()) return;
  if (slice_rows_.size() <= 3 + 2 * lines.size()) { // no more rows than it would keep: all of them (a short run)
    out.insert(out.end(), slice_rows_.begin(), slice_rows_.end());
    return;
  }
  std::vector<size_t> keep = {0, slice_rows_.size() - 1};
  for (size_t k = 1; k < slice_rows_.size(); ++k)
    if (slice_rows_[k].has_status != slice_rows_[k - 1].has_status) keep.push_back(k); // where a line starts
  for (const Quantity& q : lines) {
    size_t lowest = 0, highest = 0;
    double low = INFINITY, high = -INFINITY;
    for (size_t k = 0; k < slice_rows_.size(); ++k) {
      const double value = q.value(slice_rows_[k]);
      if (value < low) low = value, lowest = k;
      if (value > high) high = value, highest = k;
    }
    keep.insert(keep.end(), {lowest, highest});
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  for (const size_t k : keep)
    if (out.empty() || slice_rows_[k].t > out.back().t) out.push_back(slice_rows_[k]);
}

std::vector<TraceRow> ReportTrace::rows() const {
  std::vector<TraceRow> rows = kept_;
  append_slice(rows);
  return rows;
}

std::string ReportTrace::svg(const Scenario& s) const {
  const std::vector<TraceRow> rows = this->rows();
  std::vector<double> t;
  t.reserve(rows.size());
  for (const TraceRow& row : rows) t.push_back(row.t);
  plot::Figure figure;
  figure.panel_height = 225.0;
  for (const char* label : {"position [mm]", "pressure [bar]", "mass flow [g/s]", "valve v"}) {
    plot::Panel& panel = figure.panels.emplace_back();
    panel.y_label = label;
    panel.moves = move_windows(s, figure.panels.size() == 1);
  }
  plot::Panel& position = figure.panels.front();
  position.alerts = saturated_;
  if (const auto range = position_range(rows)) position.y_range = std::pair{range->first * 1e3, range->second * 1e3};
  plot::Panel& valve = figure.panels.back();
  valve.x_label = "t [s]";
  valve.y_range = std::pair{-1.1, 1.1};
  for (const Quantity& q : lines) {
    std::vector<double> values;
    values.reserve(rows.size());
    for (const TraceRow& row : rows) values.push_back(q.value(row));
    figure.panels[q.panel].series.push_back({q.title, t, std::move(values), q.stroke, plot::Mark::line, q.width, ""});
  }
  return plot::svg(figure);
}

} // namespace pta::harness
