#include "harness/report/plot.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace pta::harness::plot {
namespace {

using json = nlohmann::ordered_json;

constexpr double dot_columns = 600.0, dot_rows = 150.0; ///< cells of a scatter's range that keep one dot each

struct Range {
  double low = INFINITY, high = -INFINITY;
  void add(double value) {
    if (!std::isfinite(value)) return;
    low = std::min(low, value);
    high = std::max(high, value);
  }
  /// Where `value` falls among `cells` equal cells of the range.
  [[nodiscard]] long cell(double value, double cells) const {
    return high > low ? std::lround(std::floor((value - low) / (high - low) * cells)) : 0;
  }
};

/// A number with `digits` significant digits; null for a break.
json rounded(double v, int digits) {
  return std::isfinite(v) ? json(std::stod(fmt::format("{:.{}g}", v, digits))) : json(nullptr);
}
/// A value as the cursor reads it: 5 significant digits.
json value(double v) { return rounded(v, 5); }
/// A position on the x axis: 10 significant digits, a millisecond of an hour's run or a second of a date.
json abscissa(double v) { return rounded(v, 10); }

struct Points {
  json x = json::array(), y = json::array();
  void add(double px, double py) {
    x.push_back(abscissa(px));
    y.push_back(value(py));
  }
};

/// A line's points: of each column of its x range, its lowest and highest sample and its first break (a NaN), in
/// their order: every peak and every gap shows as in full.
Points line_points(const Series& s) {
  Range range;
  for (const double value : s.x) range.add(value);
  const size_t n = std::min(s.x.size(), s.y.size());
  std::vector<size_t> kept;
  for (size_t begin = 0, end = 0; begin < n; begin = end) {
    end = begin + 1;
    if (!std::isfinite(s.x[begin])) { // a break
      kept.push_back(begin);
      while (end < n && !std::isfinite(s.x[end])) ++end;
      continue;
    }
    const long column = range.cell(s.x[begin], line_columns);
    while (end < n && std::isfinite(s.x[end]) && range.cell(s.x[end], line_columns) == column) ++end;
    size_t low = n, high = n, gap = n;
    for (size_t k = begin; k < end; ++k) {
      if (!std::isfinite(s.y[k])) {
        gap = std::min(gap, k);
        continue;
      }
      if (low == n || s.y[k] < s.y[low]) low = k;
      if (high == n || s.y[k] > s.y[high]) high = k;
    }
    for (const size_t k : {low, high, gap})
      if (k != n) kept.push_back(k);
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  Points out;
  for (const size_t k : kept) out.add(s.x[k], s.y[k]);
  return out;
}

/// A scatter's points: one per cell of its range hit.
Points dot_points(const Series& s) {
  Range x_range, y_range;
  for (const double x : s.x) x_range.add(x);
  for (const double y : s.y) y_range.add(y);
  std::set<std::pair<long, long>> hit;
  Points out;
  for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
    if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]) &&
        hit.insert({x_range.cell(s.x[k], dot_columns), y_range.cell(s.y[k], dot_rows)}).second)
      out.add(s.x[k], s.y[k]);
  return out;
}

Points all_points(const Series& s) {
  Points out;
  for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) out.add(s.x[k], s.y[k]);
  return out;
}

const char* name(Stroke stroke) {
  switch (stroke) {
  case Stroke::solid: return "solid";
  case Stroke::dashed: return "dashed";
  case Stroke::dotted: return "dotted";
  }
  return "solid";
}

const char* name(Mark mark) {
  switch (mark) {
  case Mark::line: return "line";
  case Mark::dots: return "dots";
  case Mark::line_and_points: return "line_and_points";
  }
  return "line";
}

json spans(const std::vector<Span>& list) {
  json out = json::array();
  for (const Span& s : list) out.push_back({abscissa(s.from), abscissa(s.to), s.label});
  return out;
}

json panel_json(const Panel& panel) {
  json series = json::array();
  for (const Series& s : panel.series) {
    Points points = s.mark == Mark::line ? line_points(s) : s.mark == Mark::dots ? dot_points(s) : all_points(s);
    series.push_back({{"title", s.title},
                      {"stroke", name(s.stroke)},
                      {"mark", name(s.mark)},
                      {"width", s.width},
                      {"color", s.color},
                      {"x", std::move(points.x)},
                      {"y", std::move(points.y)}});
  }
  json limits = json::array(), markers = json::array();
  for (const LimitLine& l : panel.limits) limits.push_back({abscissa(l.from), abscissa(l.to), value(l.value), l.label});
  for (const Marker& m : panel.markers) markers.push_back({abscissa(m.x), value(m.y), m.label});
  return {{"x_label", panel.x_label},
          {"y_label", panel.y_label},
          {"y_range", panel.y_range ? json{value(panel.y_range->first), value(panel.y_range->second)} : json(nullptr)},
          {"x_is_date", panel.x_is_date},
          {"moves", spans(panel.moves)},
          {"alerts", spans(panel.alerts)},
          {"limits", std::move(limits)},
          {"markers", std::move(markers)},
          {"series", std::move(series)}};
}

} // namespace

std::string html(const Figure& figure) {
  json panels = json::array();
  for (const Panel& panel : figure.panels) panels.push_back(panel_json(panel));
  const json spec = {{"columns", std::max(figure.columns, 1)},
                     {"width", figure.width},
                     {"panel_height", figure.panel_height},
                     {"shared_x", figure.shared_x},
                     {"panels", std::move(panels)}};
  // '<' only occurs inside JSON strings, where \u003c means the same and no "</script>" can end the element early.
  std::string text;
  for (const char c : spec.dump())
    if (c == '<') text += "\\u003c";
    else text += c;
  return "<div class=\"figure\"><script type=\"application/json\">" + text + "</script></div>";
}

} // namespace pta::harness::plot
