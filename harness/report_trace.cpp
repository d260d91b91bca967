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

  const long index = std::lround(std::floor(row.t / slice_));
  if (index != slice_now_.index) {
    append(slice_now_, kept_);
    slice_now_ = Slice{index, row, row, std::nullopt, {}, {}};
  }
  slice_now_.last = row;
  if (row.has_status && !previous_status_) slice_now_.status_appeared = row;
  previous_status_ = row.has_status;
  for (size_t q = 0; q < lines.size(); ++q) {
    const double value = lines[q].value(row);
    if (std::isnan(value)) continue;
    std::optional<TraceRow>& lowest = slice_now_.lowest[q];
    std::optional<TraceRow>& highest = slice_now_.highest[q];
    if (!lowest || value < lines[q].value(*lowest)) lowest = row;
    if (!highest || value > lines[q].value(*highest)) highest = row;
  }
}

void ReportTrace::append(const Slice& slice, std::vector<TraceRow>& out) const {
  if (slice.index < 0) return;
  std::vector<TraceRow> rows = {slice.first, slice.last};
  if (slice.status_appeared) rows.push_back(*slice.status_appeared);
  for (size_t q = 0; q < lines.size(); ++q)
    for (const std::optional<TraceRow>& extreme : {slice.lowest[q], slice.highest[q]})
      if (extreme) rows.push_back(*extreme);
  std::sort(rows.begin(), rows.end(), [](const TraceRow& a, const TraceRow& b) { return a.t < b.t; });
  for (const TraceRow& row : rows)
    if (out.empty() || row.t > out.back().t) out.push_back(row);
}

std::vector<TraceRow> ReportTrace::rows() const {
  std::vector<TraceRow> rows = kept_;
  append(slice_now_, rows);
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
