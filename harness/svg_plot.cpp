#include "harness/svg_plot.hpp"

#include "harness/escape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace pta::harness::plot {
namespace {

constexpr const char* palette[] = {"#1f5fbf", "#d9534f", "#2e8b3e", "#8a5bbf", "#e08a1e", "#3aa6b9"};
constexpr double margin_left = 72.0, margin_right = 16.0, margin_top = 24.0, margin_bottom = 38.0; // px
constexpr double character_width = 6.8;                                                            // px at 11 px

struct Range {
  double low = INFINITY, high = -INFINITY;
  void add(double value) {
    if (!std::isfinite(value)) return;
    low = std::min(low, value);
    high = std::max(high, value);
  }
  [[nodiscard]] Range padded(double share) const {
    if (!(low <= high)) return {0.0, 1.0};
    const double margin = high > low ? share * (high - low) : std::max(0.5 * std::abs(low), 0.5);
    return {low - margin, high + margin};
  }
};

/// Maps data to the pixels of one panel's plot area.
struct Frame {
  double left, top, width, height;
  Range x, y;
  [[nodiscard]] double px(double value) const {
    return left + std::clamp((value - x.low) / (x.high - x.low), 0.0, 1.0) * width;
  }
  [[nodiscard]] double py(double value) const {
    return top + (1.0 - std::clamp((value - y.low) / (y.high - y.low), 0.0, 1.0)) * height;
  }
};

std::string number(double value) { return fmt::format("{:.1f}", value); }

/// A tick's label: as many decimals as the step needs, and never "-0".
std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text.find_first_not_of("-0.") == std::string::npos) text = "0";
  return text;
}

const char* dash_array(Stroke stroke) {
  switch (stroke) {
  case Stroke::solid: return "";
  case Stroke::dashed: return " stroke-dasharray=\"6 4\"";
  case Stroke::dotted: return " stroke-dasharray=\"1.5 3\"";
  }
  return "";
}

/// The path of a line, at most the lowest and the highest sample of each pixel column, in the order they came.
std::string line_path(const Series& s, const Frame& f) {
  std::string d;
  bool pen_down = false;
  long column = 0;
  double low = 0.0, high = 0.0, column_x = 0.0;
  bool low_first = true, open = false;
  const auto flush = [&] {
    if (!open) return;
    const double first = low_first ? low : high, second = low_first ? high : low;
    d += fmt::format("{}{} {}", pen_down ? "L" : "M", number(column_x), number(f.py(first)));
    if (second != first) d += fmt::format("L{} {}", number(column_x), number(f.py(second)));
    pen_down = true;
    open = false;
  };
  for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
    if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
      flush();
      pen_down = false;
      continue;
    }
    const double x = f.px(s.x[k]);
    const long c = std::lround(x);
    if (open && c == column) {
      if (s.y[k] < low) low = s.y[k], low_first = false;
      if (s.y[k] > high) high = s.y[k], low_first = true;
      continue;
    }
    flush();
    column = c;
    column_x = x;
    low = high = s.y[k];
    low_first = true;
    open = true;
  }
  flush();
  return d;
}

/// The path of a scatter: one dot per 2 x 2 pixel cell hit.
std::string dots_path(const Series& s, const Frame& f) {
  std::set<std::pair<long, long>> hit;
  std::string d;
  for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
    if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
    const long x = 2 * std::lround(f.px(s.x[k]) / 2), y = 2 * std::lround(f.py(s.y[k]) / 2);
    if (hit.insert({x, y}).second) d += fmt::format("M{} {}h1", x, y);
  }
  return d;
}

void shade(std::string& out, const std::vector<Span>& spans, const Frame& f, const char* kind, const char* color) {
  for (const Span& span : spans) {
    const double from = f.px(span.from), to = f.px(span.to);
    out += fmt::format("<rect class=\"{}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>", kind,
                       number(from), number(f.top), number(std::max(to - from, 0.5)), number(f.height), color);
    if (!span.label.empty())
      out += fmt::format("<text class=\"{}-label\" x=\"{}\" y=\"{}\" fill=\"#556\" font-size=\"9\">{}</text>", kind,
                         number(from + 2.0), number(f.top + f.height - 4.0), escape(span.label));
  }
}

void draw_panel(std::string& out, const Panel& panel, double left, double top, double width, double height) {
  Range x, y;
  for (const Series& s : panel.series) {
    for (const double value : s.x) x.add(value);
    for (const double value : s.y) y.add(value);
  }
  Frame f{left + margin_left,
          top + margin_top,
          width - margin_left - margin_right,
          height - margin_top - margin_bottom,
          x.low < x.high ? x : x.padded(0.05),
          panel.y_range ? Range{panel.y_range->first, panel.y_range->second} : y.padded(0.05)};
  out += fmt::format("<g class=\"panel\" data-x-from=\"{}\" data-x-to=\"{}\" data-y-from=\"{}\" data-y-to=\"{}\" "
                     "data-y-label=\"{}\">",
                     f.x.low, f.x.high, f.y.low, f.y.high, escape(panel.y_label));
  out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" stroke=\"#999\"/>",
                     number(f.left), number(f.top), number(f.width), number(f.height));
  shade(out, panel.moves, f, "move", "#e6ecfa");
  shade(out, panel.alerts, f, "alert", "#ffd0d0");
  const std::vector<double> x_ticks = ticks(f.x.low, f.x.high), y_ticks = ticks(f.y.low, f.y.high);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : 1.0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : 1.0;
  for (const double t : x_ticks)
    out += fmt::format("<path d=\"M{0} {1}V{2}\" stroke=\"#ddd\"/><text x=\"{0}\" y=\"{3}\" text-anchor=\"middle\">{4}"
                       "</text>",
                       number(f.px(t)), number(f.top), number(f.top + f.height), number(f.top + f.height + 14.0),
                       tick_label(t, x_step));
  for (const double t : y_ticks)
    out += fmt::format("<path d=\"M{0} {1}H{2}\" stroke=\"#ddd\"/><text x=\"{3}\" y=\"{4}\" text-anchor=\"end\">{5}"
                       "</text>",
                       number(f.left), number(f.py(t)), number(f.left + f.width), number(f.left - 5.0),
                       number(f.py(t) + 4.0), tick_label(t, y_step));
  if (!panel.x_label.empty())
    out += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", number(f.left + f.width / 2),
                       number(f.top + f.height + 30.0), escape(panel.x_label));
  const double label_x = left + 16.0, label_y = f.top + f.height / 2;
  out += fmt::format("<text x=\"{0}\" y=\"{1}\" text-anchor=\"middle\" transform=\"rotate(-90 {0} {1})\">{2}</text>",
                     number(label_x), number(label_y), escape(panel.y_label));
  double legend_x = f.left + 8.0;
  size_t colour = 0;
  for (const Series& s : panel.series) {
    const std::string color = s.color.empty() ? palette[colour++ % std::size(palette)] : s.color;
    const bool dots = s.mark == Mark::dots;
    const std::string d = dots ? dots_path(s, f) : line_path(s, f);
    out += fmt::format("<path class=\"series\" data-title=\"{}\" d=\"{}\" fill=\"none\" stroke=\"{}\" "
                       "stroke-width=\"{}\"{}{}/>",
                       escape(s.title), d, color, dots ? 2.0 : s.width, dash_array(s.stroke),
                       dots ? " stroke-linecap=\"square\"" : " stroke-linejoin=\"round\"");
    if (s.mark == Mark::line_and_points)
      for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k)
        if (std::isfinite(s.x[k]) && std::isfinite(s.y[k]))
          out += fmt::format("<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{}\"/>", number(f.px(s.x[k])),
                             number(f.py(s.y[k])), color);
    if (s.title.empty()) continue;
    const double entry = 26.0 + character_width * static_cast<double>(s.title.size());
    out += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"16\" fill=\"#fff\" fill-opacity=\"0.85\"/>"
                       "<path d=\"M{} {}h18\" stroke=\"{}\" stroke-width=\"{}\"{}/>"
                       "<text x=\"{}\" y=\"{}\">{}</text>",
                       number(legend_x - 2.0), number(top + 2.0), number(entry), number(legend_x), number(top + 11.0),
                       color, dots ? 3.0 : s.width, dash_array(s.stroke), number(legend_x + 22.0), number(top + 15.0),
                       escape(s.title));
    legend_x += entry + 6.0;
  }
  out += "</g>";
}

} // namespace

std::vector<double> ticks(double low, double high, int target) {
  if (!(high > low) || !std::isfinite(high - low)) return {low};
  const double raw = (high - low) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * magnitude;
  for (const double m : {1.0, 2.0, 5.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  std::vector<double> out;
  for (double k = std::ceil(low / step - 1e-9); k * step <= high + 1e-9 * step; k += 1.0) out.push_back(k * step);
  return out;
}

std::string svg(const Figure& figure) {
  const int columns = std::max(figure.columns, 1);
  const auto rows =
      static_cast<int>((figure.panels.size() + static_cast<size_t>(columns) - 1) / static_cast<size_t>(columns));
  const double panel_width = figure.width / columns, height = rows * figure.panel_height;
  std::string out = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"{0}\" "
                                "height=\"{1}\" viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\" font-size=\"11\">",
                                figure.width, height);
  for (size_t k = 0; k < figure.panels.size(); ++k)
    draw_panel(out, figure.panels[k], static_cast<double>(k % static_cast<size_t>(columns)) * panel_width,
               static_cast<double>(k / static_cast<size_t>(columns)) * figure.panel_height, panel_width,
               figure.panel_height);
  return out + "</svg>";
}

} // namespace pta::harness::plot
