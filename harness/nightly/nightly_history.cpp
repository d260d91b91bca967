#include "harness/nightly/nightly_history.hpp"

#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/junit.hpp"
#include "harness/report/plot.hpp"
#include "harness/report/readable.hpp"
#include "model/file/strict_yaml.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

/// "2026-12-18T162700Z": sorts as the nights ran.
std::string night_name(double started_at) {
  const std::time_t seconds = static_cast<std::time_t>(started_at);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H%M%SZ", &utc);
  return text;
}

/// The scale a check's values are read at: its limit, or its largest value without one.
double scale_of(const CheckHistory& h) {
  for (const std::optional<double>& bound : {h.below, h.at_most, h.at_least})
    if (bound && *bound != 0.0) return std::abs(*bound);
  double largest = 0.0;
  for (const double v : h.values) largest = std::max(largest, std::abs(v));
  return largest;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(path.string() + ": not a summary.json: " + error.what());
  }
}

} // namespace

std::string drift_of(const std::vector<double>& before, double tonight, const std::string& unit, double scale) {
  if (before.size() < nights_for_drift || !std::isfinite(tonight)) return "";
  const double n = static_cast<double>(before.size());
  const double mean = std::accumulate(before.begin(), before.end(), 0.0) / n;
  double squares = 0.0;
  for (const double v : before) squares += (v - mean) * (v - mean);
  const double deviation = std::sqrt(squares / (n - 1.0));
  const double allowed = 3.0 * deviation + 1e-9 * std::abs(mean);
  if (!std::isfinite(mean) || std::abs(tonight - mean) <= allowed) return "";
  return fmt::format("{} tonight, beyond {} +- {} (3 standard deviations of the {} nights before)",
                     readable_value(tonight, unit, scale), readable_value(mean, unit, scale),
                     readable_value(allowed, unit, scale), before.size());
}

std::vector<CheckHistory> keep_night(const std::string& dir, double started_at,
                                     const std::vector<std::pair<std::string, std::string>>& summaries) {
  // Tonight's folder is new, made at once (mkdirat): two nightlies keeping one history never share a night.
  const common::Descriptor kept = common::open_folder(dir, true);
  std::string night = night_name(started_at);
  for (int k = 2; ::mkdirat(kept.get(), night.c_str(), 0755) != 0; ++k) {
    if (errno != EEXIST) throw std::runtime_error(dir + "/" + night + ": cannot be made: " + std::strerror(errno));
    night = night_name(started_at) + "-" + std::to_string(k);
  }
  const fs::path tonight = fs::path(dir) / night;
  for (const auto& [name, summary] : summaries) {
    if (!fs::exists(summary)) continue; // a run that left none is an error testcase of tonight's JUnit already
    common::write_file((tonight / (name + ".json")).string(), file::read_file_text(summary));
  }
  std::vector<std::string> nights;
  for (const auto& item : fs::directory_iterator(dir))
    if (item.is_directory()) nights.push_back(item.path().filename().string());
  std::sort(nights.begin(), nights.end());
  std::map<std::pair<std::string, std::string>, CheckHistory> checks; // by scenario and check name
  for (const std::string& n : nights)
    for (const auto& item : fs::directory_iterator(fs::path(dir) / n)) {
      if (item.path().extension() != ".json") continue;
      const nlohmann::json summary = read_json(item.path());
      const std::string scenario = item.path().stem().string();
      for (const nlohmann::json& c : summary.value("checks", nlohmann::json::array())) {
        if (!c.contains("value") || !c.at("value").is_number() || c.value("probe", false)) continue;
        CheckHistory& h = checks[{scenario, c.at("name").get<std::string>()}];
        h.scenario = scenario;
        h.check = c.at("name").get<std::string>();
        h.unit = c.value("unit", "");
        h.nights.push_back(n);
        h.started_at.push_back(
            summary.value("started_at", std::numeric_limits<double>::quiet_NaN())); // not NAN: a float
        h.values.push_back(c.at("value").get<double>());
        const nlohmann::json limit = c.value("limit", nlohmann::json::object());
        const auto bound = [&limit](const char* key) {
          return limit.contains(key) && limit.at(key).is_number() ? std::optional(limit.at(key).get<double>())
                                                                  : std::nullopt;
        };
        h.below = bound("below");
        h.at_least = bound("at_least");
        h.at_most = bound("at_most");
      }
    }
  std::vector<CheckHistory> history;
  for (auto& [key, h] : checks) {
    h.run_tonight = h.nights.back() == night;
    if (h.run_tonight) h.drift = drift_of({h.values.begin(), h.values.end() - 1}, h.values.back(), h.unit, scale_of(h));
    history.push_back(std::move(h));
  }
  std::stable_partition(history.begin(), history.end(), [](const CheckHistory& h) { return !h.drift.empty(); });
  return history;
}

std::string history_html(const std::vector<CheckHistory>& history) {
  const auto drifting =
      std::count_if(history.begin(), history.end(), [](const CheckHistory& h) { return !h.drift.empty(); });
  std::string html =
      fmt::format("<h2>History: {} of {} checks drifting</h2>\n<p>Each check's value over the nights, its limit "
                  "dashed red; drag to zoom, double-click to reset.</p>\n<table><tr><th>scenario</th><th>check</th>"
                  "<th>value over the nights</th><th>tonight</th><th>drift</th></tr>\n",
                  drifting, history.size());
  for (const CheckHistory& h : history) {
    const double scale = scale_of(h);
    const DisplayUnit shown = display_unit(h.unit, scale);
    plot::Figure figure;
    figure.width = 420.0;
    figure.panel_height = 150.0;
    plot::Panel& panel = figure.panels.emplace_back();
    panel.x_is_date = true;
    panel.x_label = "night";
    panel.y_label = shown.name;
    std::vector<double> values;
    for (const double v : h.values) values.push_back(v * shown.factor);
    panel.series.push_back({h.check, h.started_at, values, plot::Stroke::solid, plot::Mark::line_and_points, 1.5, ""});
    for (const std::optional<double>& bound : {h.below, h.at_least, h.at_most})
      if (bound) panel.limits.push_back({NAN, NAN, *bound * shown.factor, ""});
    const double last = h.started_at.back();
    const std::string tonight = h.run_tonight ? readable_value(h.values.back(), h.unit, scale)
                                              : "not run tonight (last " + utc_text(last) + ": " +
                                                    readable_value(h.values.back(), h.unit, scale) + ")";
    html += "<tr><td>" + escape(h.scenario) + "</td><td>" + escape(h.check) + "</td><td>" + plot::html(figure) +
            "</td><td" + (h.run_tonight ? "" : " class=\"skip\"") + ">" + escape(tonight) + "</td><td class=\"" +
            (h.drift.empty() ? "pass\">" : "fail\">drift: " + escape(h.drift)) + "</td></tr>\n";
  }
  return html + "</table>\n";
}

} // namespace pta::harness
