#include "harness/scenario/report_trace.hpp"

#include "harness/scenario/checks.hpp"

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

enum PanelIndex : size_t { position_panel, error_panel, pressure_panel, flow_panel, valve_panel };
/// In the units the checks' messages use (mm, kPa).
constexpr std::array<const char*, 5> panel_labels = {"position [mm]", "tracking error y_d - z [mm]", "pressure [kPa]",
                                                     "mass flow [g/s]", "valve v"};

/// The panels' lines: what the reduction keeps the extremes of and what html() draws.
constexpr std::array<Quantity, ReportTrace::quantities> lines = {{
    {position_panel, "z", [](const TraceRow& r) { return 1e3 * r.z; }, solid, 2.0},
    {position_panel, "y_d", [](const TraceRow& r) { return held(r, 1e3 * r.y_d); }, dashed, 2.0},
    {error_panel, "y_d - z", [](const TraceRow& r) { return held(r, 1e3 * (r.y_d - r.z)); }, solid, 1.5},
    {pressure_panel, "p_rel", [](const TraceRow& r) { return r.p_rel / 1e3; }, solid, 2.0},
    {pressure_panel, "p reference (x3_d + k_I integral)",
     [](const TraceRow& r) { return held(r, (r.x3_d + r.integrator) / 1e3); }, dashed, 2.0},
    {pressure_panel, "x3_d", [](const TraceRow& r) { return held(r, r.x3_d / 1e3); }, dotted, 1.5},
    {flow_panel, "u = u_ff + u_fb", [](const TraceRow& r) { return held(r, 1e3 * (r.u_ff + r.u_fb)); }, solid, 2.0},
    {flow_panel, "u_ff", [](const TraceRow& r) { return held(r, 1e3 * r.u_ff); }, solid, 1.2},
    {flow_panel, "u_min", [](const TraceRow& r) { return held(r, 1e3 * r.u_min); }, dashed, 1.2},
    {flow_panel, "u_max", [](const TraceRow& r) { return held(r, 1e3 * r.u_max); }, dashed, 1.2},
    {valve_panel, "v", [](const TraceRow& r) { return r.v; }, solid, 2.0},
}};

/// The panel a check's limit and failure are drawn on, and its first line's value there.
PanelIndex panel_of(const std::string& kind) {
  for (const char* error : {"max_tracking_error", "rms_tracking_error", "steady_state_error"})
    if (kind == error) return error_panel;
  for (const char* pressure : {"max_pressure_error", "pressure_below", "integrator_mean"})
    if (kind == pressure) return pressure_panel;
  return position_panel;
}

/// Each check's limit where it is a level of a plotted quantity, over the span the check looks at: the tracking
/// error's bounds (+-), the travel's range, the target plus an overshoot's limit, the highest pressure.
void draw_limits(const Scenario& s, const std::vector<CheckResult>& checks, plot::Figure& figure) {
  for (const CheckResult& c : checks) {
    const CheckSpan span = check_span(s, c.check);
    const std::string& kind = c.check.kind;
    std::vector<plot::LimitLine>& limits = figure.panels[panel_of(kind)].limits;
    const CheckLimits& l = c.check.limits;
    if ((kind == "max_tracking_error" || kind == "rms_tracking_error") && l.below) {
      const std::string label = kind == "max_tracking_error" ? "max |e| limit" : "RMS limit";
      limits.push_back({span.from, span.to, 1e3 * *l.below, label});
      limits.push_back({span.from, span.to, -1e3 * *l.below, ""});
    } else if (kind == "travel_within" && l.at_least && l.at_most) {
      limits.push_back({span.from, span.to, 1e3 * *l.at_least, "travel limit"});
      limits.push_back({span.from, span.to, 1e3 * *l.at_most, ""});
    } else if (kind == "overshoot" && l.at_most && c.check.move > 0) {
      const auto k = static_cast<size_t>(c.check.move - 1);
      const double from = k == 0 ? s.initial_position : s.moves[k - 1].target, target = s.moves[k].target;
      const double direction = target >= from ? 1.0 : -1.0;
      limits.push_back(
          {s.moves[k].at + s.moves[k].duration, span.to, 1e3 * (target + direction * *l.at_most), "overshoot limit"});
    } else if (kind == "pressure_below" && l.below) {
      limits.push_back({span.from, span.to, *l.below / 1e3, "pressure limit"});
    }
  }
}

/// Each failed check marked where it failed: at its instant (a peak, the last row outside a band) on its panel's
/// first line, or at the end of the span it judged when no one instant holds its value (an RMS, a fraction).
void mark_failures(const Scenario& s, const std::vector<CheckResult>& checks, const std::vector<TraceRow>& rows,
                   plot::Figure& figure) {
  for (const CheckResult& c : checks) {
    if (c.passed || !c.skipped.empty() || c.check.probe || rows.empty()) continue;
    const double at = std::isfinite(c.at) ? c.at : check_span(s, c.check).to;
    const PanelIndex panel = panel_of(c.check.kind);
    const auto row =
        std::lower_bound(rows.begin(), rows.end(), at, [](const TraceRow& r, double t) { return r.t < t; });
    const Quantity& q = *std::find_if(lines.begin(), lines.end(), [&](const Quantity& l) { return l.panel == panel; });
    const double y = q.value(row == rows.end() ? rows.back() : *row);
    figure.panels[panel].markers.push_back({at, std::isfinite(y) ? y : 0.0, c.name + " fails"});
  }
}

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

/// The error axis fitted to what is judged: 2.5 times the largest limit drawn on it, widened to each failure marked;
/// the larger errors of moves no limit judges run off it (a zoom or signals.csv show them).
void fit_error_axis(plot::Panel& error) {
  double bound = 0.0; // mm
  for (const plot::LimitLine& l : error.limits) bound = std::max(bound, 2.5 * std::abs(l.value));
  if (bound == 0.0) return;
  for (const plot::Marker& m : error.markers) bound = std::max(bound, 1.2 * std::abs(m.y));
  error.y_range = std::pair{-bound, bound};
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

std::string ReportTrace::html(const Scenario& s, const std::vector<CheckResult>& checks) const {
  const std::vector<TraceRow> rows = this->rows();
  std::vector<double> t;
  t.reserve(rows.size());
  for (const TraceRow& row : rows) t.push_back(row.t);
  plot::Figure figure;
  figure.panel_height = 225.0;
  figure.shared_x = true;
  for (const char* label : panel_labels) {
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
  draw_limits(s, checks, figure);
  mark_failures(s, checks, rows, figure);
  fit_error_axis(figure.panels[error_panel]);
  return plot::html(figure);
}

} // namespace pta::harness
