#pragma once
// Plots for the HTML reports: a figure is written as its data (JSON in the page) and drawn in the browser by uPlot
// (third_party/uplot, inlined by html_page_start with harness/report/plot.js): drag to zoom the x axis (every panel of
// a figure whose panels share it), double-click to reset, a cursor whose legend reads the values. A line keeps the
// lowest and the highest sample and the first break of each of `line_columns` columns of its x range, in their order,
// so a spike of one sample or a saturated span of one period shows as it would in full while a minute at 1 kHz stays
// a few tens of kilobytes; values are written to 5 significant digits (what a cursor reads; x to 10),, the full-rate
// data stays in the CSV beside the report.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pta::harness::plot {

enum class Stroke { solid, dashed, dotted };
enum class Mark { line, dots, line_and_points };

/// Columns of a line's x range that keep their lowest and highest sample (about a figure's pixels: a zoom spreads
/// them, signals.csv has every sample).
inline constexpr double line_columns = 1000.0;

struct Series {
  std::string title;
  std::vector<double> x, y; ///< the same length; a NaN in either breaks the line there
  Stroke stroke = Stroke::solid;
  Mark mark = Mark::line;
  double width = 1.5; ///< px
  std::string color;  ///< CSS colour; empty takes the palette's next
};

/// An interval of the x axis shaded behind the data.
struct Span {
  double from = 0.0, to = 0.0;
  std::string label; ///< written at its left edge when not empty
};

/// A limit drawn as a dashed red line at y = `value` over x in [from, to] (NaN: the axis's end), e.g. a check's limit
/// over its move.
struct LimitLine {
  double from = 0.0, to = 0.0, value = 0.0;
  std::string label;
};

/// A point marked with a red cross and labelled, e.g. where and when a check failed.
struct Marker {
  double x = 0.0, y = 0.0;
  std::string label;
};

struct Panel {
  std::string x_label{}, y_label{};
  std::vector<Series> series{};
  std::optional<std::pair<double, double>> y_range{}; ///< fixed; otherwise the data's range with a margin
  std::vector<Span> moves{};                          ///< shaded blue, e.g. each move's transition
  std::vector<Span> alerts{};                         ///< shaded red, e.g. saturated periods
  std::vector<LimitLine> limits{};
  std::vector<Marker> markers{};
  bool x_is_date = false; ///< x is s since the epoch, its axis in dates (UTC)
};

struct Figure {
  std::vector<Panel> panels{};
  int columns = 1;
  double width = 1000.0;       ///< px
  double panel_height = 220.0; ///< px
  bool shared_x = false;       ///< the panels share their x axis: a zoom or the cursor in one moves them all
};

/// The figure as a <div class="figure"> holding its JSON in a <script type="application/json">: {"columns",
/// "width", "panel_height", "shared_x", "panels": [{"x_label", "y_label", "y_range" (or null), "x_is_date",
/// "moves"/"alerts": [[from, to, label]], "limits": [[from, to, value, label]], "markers": [[x, y, label]],
/// "series": [{"title", "stroke", "mark", "width", "color", "x", "y"}]}]}, a break in a line as null. Every text
/// from a file or a path stays inside a JSON string.
[[nodiscard]] std::string html(const Figure& figure);

} // namespace pta::harness::plot
