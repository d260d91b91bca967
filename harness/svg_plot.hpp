#pragma once
// Plots for the HTML reports as inline SVG, drawn in this process: no child process, no script, and every text from
// a file or a path escaped. A line keeps at most the lowest and the highest sample of each pixel column, in their
// order, so a spike of one sample or a saturated span of one period shows as it would in full while a minute at
// 1 kHz stays a few tens of kilobytes; the full-rate data stays in the CSV beside the report.

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pta::harness::plot {

enum class Stroke { solid, dashed, dotted };
enum class Mark { line, dots, line_and_points };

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

struct Panel {
  std::string x_label, y_label;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> y_range; ///< fixed; otherwise the data's range with a 5 % margin
  std::vector<Span> moves;                          ///< shaded blue (class "move")
  std::vector<Span> alerts;                         ///< shaded red (class "alert"), e.g. saturated periods
};

struct Figure {
  std::vector<Panel> panels;
  int columns = 1;
  double width = 1000.0;       ///< px
  double panel_height = 220.0; ///< px
};

/// The figure as one <svg> element. Each panel is a <g class="panel"> whose data-x-from, data-x-to, data-y-from and
/// data-y-to attributes give its axes' ranges (for tests and scripts that read the report).
[[nodiscard]] std::string svg(const Figure& figure);

/// Tick positions of [low, high]: multiples of 1, 2 or 5 x 10^k, about `target` of them.
[[nodiscard]] std::vector<double> ticks(double low, double high, int target = 6);

} // namespace pta::harness::plot
