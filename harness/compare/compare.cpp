#include "harness/compare/compare.hpp"

#include "common/file_output.hpp"
#include "harness/io/csv.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/junit.hpp"
#include "harness/report/plot.hpp"
#include "harness/report/readable.hpp"
#include "harness/run/scenario_run.hpp"
#include "model/file/input_file.hpp"
#include "protocol/log/frame_log.hpp"
#include "pta_version.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr const char* absent = "absent";

json read_json(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + ": not a summary.json (" + e.what() + ")");
  }
}

/// The array `key` of a summary, each element an object with a string "name"; throws naming the file.
const json& named_objects(const json& summary, const char* key, const fs::path& path) {
  static const json none = json::array();
  const auto it = summary.find(key);
  if (it == summary.end()) return none;
  if (!it->is_array()) throw std::runtime_error(path.string() + ": '" + key + "' is not a list");
  for (const json& element : *it)
    if (!element.is_object() || !element.contains("name") || !element["name"].is_string())
      throw std::runtime_error(path.string() + ": an element of '" + key + "' has no name");
  return *it;
}

/// A run's summary.json, which must carry its testcases: they are what is compared.
json read_summary(const fs::path& path) {
  json summary = read_json(path);
  if (!summary.is_object() || !summary.contains("testcases"))
    throw std::runtime_error(path.string() +
                             ": no 'testcases': not a summary.json that pta-harness run, nightly or compensate writes");
  return summary;
}

const json* find_named(const json& list, const std::string& name) {
  for (const json& element : list)
    if (element["name"] == name) return &element;
  return nullptr;
}

std::optional<double> number_at(const json* object, const char* key) {
  if (object == nullptr) return std::nullopt;
  const auto it = object->find(key);
  if (it == object->end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

std::string string_at(const json* object, const char* key, const std::string& otherwise) {
  if (object == nullptr) return otherwise;
  const auto it = object->find(key);
  return it != object->end() && it->is_string() ? it->get<std::string>() : otherwise;
}

/// The room a value has before its limit, and the limit's scale: below X: X - v; a range [L, H]: the nearer end.
struct Margin {
  double room, scale;
};
std::optional<Margin> margin_of(const json& limit, double value) {
  const auto bound = [&limit](const char* key) { return number_at(&limit, key); };
  if (!limit.is_object()) return std::nullopt;
  if (const auto below = bound("below")) return Margin{*below - value, std::abs(*below)};
  const auto low = bound("at_least"), high = bound("at_most");
  if (low && high) return Margin{std::min(value - *low, *high - value), *high - *low};
  if (high) return Margin{*high - value, std::abs(*high)};
  if (low) return Margin{value - *low, std::abs(*low)};
  return std::nullopt;
}

/// A fraction as a percentage of 3 significant digits, whole above 100 %: "5.2 %", "1175 %".
std::string percent(double fraction) {
  const double value = 100.0 * fraction;
  return std::abs(value) >= 100.0 ? fmt::format("{:.0f} %", value) : fmt::format("{:.3g} %", value);
}

std::string signed_percent(double fraction) {
  return fmt::format("{}{}", fraction > 0.0 ? "+" : "", percent(fraction));
}

bool judged(const std::string& status) { return status == "passed" || status == "failed" || status == "error"; }

/// Every scenario folder of a run or nightly folder, by its folder's name: the folder itself for a run folder.
std::map<std::string, fs::path> scenario_folders(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw std::runtime_error(folder.string() + ": not a folder");
  if (fs::exists(folder / "summary.json")) return {{folder.filename().string(), folder}};
  std::map<std::string, fs::path> scenarios;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder))
    if (entry.is_directory() && !entry.is_symlink() && fs::exists(entry.path() / "summary.json"))
      scenarios[entry.path().filename().string()] = entry.path();
  if (scenarios.empty())
    throw std::runtime_error(folder.string() +
                             ": neither a run folder (no summary.json) nor a nightly folder (no NAME/summary.json)");
  return scenarios;
}

/// Whether two files hold the same text, each read decompressed when it is gzip (one run may have compressed).
bool same_text(const std::string& a, const std::string& b) {
  if (!fs::exists(a) || !fs::exists(b)) return false;
  common::FileInput in_a = file::open_input(a), in_b = file::open_input(b);
  using Bytes = std::istreambuf_iterator<char>;
  return std::equal(Bytes(in_a), Bytes(), Bytes(in_b), Bytes());
}

std::string frame_text(const std::optional<protocol::LogEntry>& entry, std::int64_t first_us) {
  if (!entry) return "(the log ends)";
  const double at = static_cast<double>(entry->time_us - first_us) * 1e-6;
  return protocol::format_log_line(at, entry->interface, entry->frame);
}

/// The first frame where the two logs differ in time from their first frame, id or data (not the interface's name:
/// a rig's can0 and the emulator's vcan0 carry the same frames).
void compare_frames(ScenarioComparison& s) {
  const std::string a = recorded_path(s.folder_a, frames_log_name), b = recorded_path(s.folder_b, frames_log_name);
  if (!fs::exists(a) || !fs::exists(b)) {
    s.frames_note = fmt::format("not compared: no frames.log in {}", fs::exists(a) ? "B" : "A");
    return;
  }
  common::FileInput in_a = file::open_input(a), in_b = file::open_input(b);
  protocol::FrameLogReader log_a(in_a, a), log_b(in_b, b);
  std::int64_t first_a = 0, first_b = 0;
  for (size_t line = 1;; ++line) {
    const std::optional<protocol::LogEntry> fa = log_a.next(), fb = log_b.next();
    if (!fa && !fb) {
      s.frames_note = fmt::format("identical: {} frames", line - 1);
      return;
    }
    if (line == 1) {
      first_a = fa ? fa->time_us : 0;
      first_b = fb ? fb->time_us : 0;
    }
    const bool same =
        fa && fb && fa->time_us - first_a == fb->time_us - first_b && fa->frame == fb->frame && fa->kind == fb->kind;
    if (same) continue;
    FrameDifference d{line, fa ? static_cast<double>(fa->time_us - first_a) * 1e-6 : -1.0,
                      fb ? static_cast<double>(fb->time_us - first_b) * 1e-6 : -1.0, frame_text(fa, first_a),
                      frame_text(fb, first_b)};
    s.frames_note = fmt::format("first differ at frame {} (t = {:.3f} s)", line, fa ? d.at_a : d.at_b);
    s.frames = d;
    return;
  }
}

ScenarioComparison compare_scenario(const std::string& name, const fs::path* a, const fs::path* b, double tolerance) {
  const json summary_a = a ? read_summary(*a / "summary.json") : json::object();
  const json summary_b = b ? read_summary(*b / "summary.json") : json::object();
  // Named as its run names it (a nightly names each folder so; a run folder may have any name).
  const std::string scenario = string_at(&summary_a, "scenario", string_at(&summary_b, "scenario", name));
  ScenarioComparison s{scenario, a ? a->string() : "", b ? b->string() : "", {}, std::nullopt, "", false};
  const fs::path path_a = a ? *a / "summary.json" : fs::path(), path_b = b ? *b / "summary.json" : fs::path();
  const json& cases_a = named_objects(summary_a, "testcases", path_a);
  const json& cases_b = named_objects(summary_b, "testcases", path_b);
  const json& checks_a = named_objects(summary_a, "checks", path_a);
  const json& checks_b = named_objects(summary_b, "checks", path_b);
  for (const json& c : cases_a) {
    const std::string case_name = c["name"];
    s.cases.push_back(compare_case(&c, find_named(checks_a, case_name), find_named(cases_b, case_name),
                                   find_named(checks_b, case_name), tolerance));
  }
  for (const json& c : cases_b)
    if (find_named(cases_a, c["name"]) == nullptr)
      s.cases.push_back(compare_case(nullptr, nullptr, &c, find_named(checks_b, c["name"]), tolerance));
  if (a == nullptr || b == nullptr) {
    s.frames_note = fmt::format("not compared: no run in {}", a == nullptr ? "A" : "B");
    return s;
  }
  compare_frames(s);
  s.signals_identical =
      same_text(recorded_path(a->string(), signals_csv_name), recorded_path(b->string(), signals_csv_name));
  return s;
}

double scale_of(const CaseComparison& c) {
  return std::max(std::abs(c.value_a.value_or(0.0)), std::abs(c.value_b.value_or(0.0)));
}

JunitSuite junit_of(const ScenarioComparison& s, double started_at) {
  JunitSuite suite{s.name, 0.0, started_at, host_name(), {}, {}};
  for (const CaseComparison& c : s.cases) {
    std::string message = c.verdict;
    if (c.value_a || c.value_b) message += ": " + values_text(c);
    suite.cases.push_back({c.name, c.worse ? CaseStatus::failed : CaseStatus::passed, message, 0.0});
  }
  const std::string frames = s.frames ? s.frames_note + ": A " + s.frames->a + ", B " + s.frames->b : s.frames_note;
  suite.cases.push_back({"frames", CaseStatus::passed, frames, 0.0});
  return suite;
}

/// Position, tracking error, pressure and valve of both runs over time, in the run report's units.
std::string overlay_plots(const ScenarioComparison& s) {
  const std::vector<std::string> wanted = {"t_s", "y_d_m", "z_m", "p_rel_Pa", "v"};
  const auto keep = [&wanted](const std::string& column) {
    return std::find(wanted.begin(), wanted.end(), column) != wanted.end();
  };
  const CsvTable a = read_csv(recorded_path(s.folder_a, signals_csv_name), keep),
                 b = read_csv(recorded_path(s.folder_b, signals_csv_name), keep);
  plot::Figure figure;
  figure.panel_height = 200.0;
  figure.shared_x = true;
  for (const char* label : {"position [mm]", "tracking error y_d - z [mm]", "pressure p_rel [kPa]", "valve v"})
    figure.panels.emplace_back().y_label = label;
  figure.panels.back().x_label = "t [s]";
  const auto scaled = [](const std::vector<double>& values, double factor) {
    std::vector<double> out(values.size());
    std::transform(values.begin(), values.end(), out.begin(), [factor](double v) { return v * factor; });
    return out;
  };
  const auto error = [](const CsvTable& run) {
    const std::vector<double>&z = run.values("z_m"), &y = run.values("y_d_m");
    std::vector<double> e(z.size());
    for (size_t k = 0; k < z.size(); ++k) e[k] = (y[k] - z[k]) * 1e3;
    return e;
  };
  figure.panels[0].series.push_back({"y_d (A)", a.values("t_s"), scaled(a.values("y_d_m"), 1e3), plot::Stroke::dotted,
                                     plot::Mark::line, 1.5, "#555555"});
  for (const auto& [run, tag, color] : {std::tuple{&a, "A", "#1f5fbf"}, std::tuple{&b, "B", "#d9534f"}}) {
    const std::vector<double>& t = run->values("t_s");
    const plot::Stroke stroke = *tag == 'A' ? plot::Stroke::solid : plot::Stroke::dashed;
    const std::string title = std::string(" (") + tag + ")";
    figure.panels[0].series.push_back(
        {"z" + title, t, scaled(run->values("z_m"), 1e3), stroke, plot::Mark::line, 1.5, color});
    figure.panels[1].series.push_back({"e" + title, t, error(*run), stroke, plot::Mark::line, 1.5, color});
    figure.panels[2].series.push_back(
        {"p_rel" + title, t, scaled(run->values("p_rel_Pa"), 1e-3), stroke, plot::Mark::line, 1.5, color});
    figure.panels[3].series.push_back({"v" + title, t, run->values("v"), stroke, plot::Mark::line, 1.5, color});
  }
  return plot::html(figure);
}

std::string html_report(const Comparison& comparison) {
  std::ostringstream out;
  out << html_page_start("compare") << "<h1>compare: <span class=\""
      << (comparison.worse() ? "fail\">B WORSE" : "pass\">B NOT WORSE") << "</span></h1>\n<p>A <code>"
      << escape(comparison.a) << "</code>, B <code>" << escape(comparison.b) << "</code>; tolerance "
      << 100.0 * comparison.tolerance << " % of each check's limit.</p>\n";
  for (const ScenarioComparison& s : comparison.scenarios) {
    out << "<h2>" << escape(s.name) << ": <span class=\"" << (s.worse() ? "fail\">worse" : "pass\">not worse")
        << "</span></h2>\n<p>Frames: " << escape(s.frames_note);
    if (s.frames)
      out << "<br>A: <code>" << escape(s.frames->a) << "</code><br>B: <code>" << escape(s.frames->b) << "</code>";
    out << "</p>\n<table class=\"numbers\"><tr><th>testcase</th><th>A</th><th>B</th><th>B - A</th>"
           "<th>toward the limit</th><th>verdict</th></tr>\n";
    for (const CaseComparison& c : s.cases) {
      const double scale = scale_of(c);
      const auto value = [&](const std::optional<double>& v, const std::string& status) {
        return escape(status) + (v ? " " + readable_value(*v, c.unit, scale) : "");
      };
      out << "<tr><td>" << escape(c.name) << "</td><td>" << value(c.value_a, c.status_a) << "</td><td>"
          << value(c.value_b, c.status_b) << "</td><td>"
          << (c.value_a && c.value_b ? signed_readable(*c.value_b - *c.value_a, c.unit, scale) : "") << "</td><td>"
          << (c.toward_limit ? signed_percent(*c.toward_limit) : "") << "</td><td class=\""
          << (c.worse ? "fail" : "pass") << "\">" << escape(c.verdict) << "</td></tr>\n";
    }
    out << "</table>\n";
    if (s.signals_identical) out << "<p>signals.csv identical.</p>\n";
    else if (!s.folder_a.empty() && !s.folder_b.empty() && fs::exists(recorded_path(s.folder_a, signals_csv_name)) &&
             fs::exists(recorded_path(s.folder_b, signals_csv_name)))
      out << "<p>Signals of A (solid) and B (dashed).</p>\n" << overlay_plots(s) << "\n";
  }
  out << html_page_end;
  return out.str();
}

/// The scenario run on one build into OUT/NAME: the run's folder, or "" when interrupted.
std::string run_build(const CompareRequest& request, const std::string& build, const std::string& name) {
  RunRequest run;
  run.scenario = request.scenario;
  run.out = request.out + "/" + name;
  run.controller_build = build;
  run.bin_dir = request.bin_dir;
  const RunOutcome outcome = run_and_report(run);
  spdlog::info("{}: {} on {}: {}", name, outcome.scenario.name, build, outcome.result.verdict());
  return outcome.result.interrupted_by != 0 ? "" : outcome.out_dir;
}

} // namespace

CompareOutcome compare_into_folder(const CompareRequest& request) {
  const bool builds = fs::is_regular_file(request.a) && fs::is_regular_file(request.b);
  if (builds && request.scenario.empty())
    throw std::runtime_error("compare: A and B are files, so controller builds: a scenario to run them on is needed "
                             "(--scenario)");
  if (!builds && !request.scenario.empty())
    throw std::runtime_error("compare: a scenario runs two controller builds, but A and B are not both files");
  const OutputFolder folder(request.out, {request.a, request.b, request.scenario});
  CompareOutcome outcome;
  const std::string a = builds ? run_build(request, request.a, "a") : request.a;
  const std::string b = builds && !a.empty() ? run_build(request, request.b, "b") : request.b;
  if (a.empty() || b.empty()) {
    outcome.interrupted = true;
    return outcome;
  }
  outcome.comparison = compare_folders(a, b, request.tolerance);
  write_comparison(request.out, outcome.comparison);
  return outcome;
}

bool ScenarioComparison::worse() const {
  return std::any_of(cases.begin(), cases.end(), [](const CaseComparison& c) { return c.worse; });
}

bool Comparison::worse() const {
  return std::any_of(scenarios.begin(), scenarios.end(), [](const ScenarioComparison& s) { return s.worse(); });
}

CaseComparison compare_case(const json* case_a, const json* check_a, const json* case_b, const json* check_b,
                            double tolerance) {
  CaseComparison c;
  c.name = string_at(case_a != nullptr ? case_a : case_b, "name", "");
  c.status_a = string_at(case_a, "status", absent);
  c.status_b = string_at(case_b, "status", absent);
  c.value_a = number_at(check_a, "value");
  c.value_b = number_at(check_b, "value");
  c.unit = string_at(check_a != nullptr ? check_a : check_b, "unit", "");
  const json* with_limit = check_a != nullptr ? check_a : check_b;
  if (with_limit != nullptr && with_limit->contains("limit")) c.limit = (*with_limit)["limit"];
  if (c.value_a && c.value_b)
    if (const auto room_a = margin_of(c.limit, *c.value_a), room_b = margin_of(c.limit, *c.value_b); room_a && room_b) {
      double scale = room_a->scale;
      if (!(scale > 0.0)) scale = std::max(std::abs(*c.value_a), std::abs(*c.value_b));
      c.toward_limit = scale > 0.0 ? (room_a->room - room_b->room) / scale : 0.0;
    }
  const auto say = [&c](bool worse, std::string verdict) {
    c.worse = worse;
    c.verdict = std::move(verdict);
  };
  const double toward = c.toward_limit.value_or(0.0);
  const std::string moved = percent(std::abs(toward)) + " of its limit";
  if (c.status_a == absent) say(false, "new in B");
  else if (c.status_b == absent) say(judged(c.status_a), c.status_a + " in A, absent in B");
  else if (c.status_a == "passed" && c.status_b != "passed") say(true, "worse: passed in A, " + c.status_b + " in B");
  else if (c.status_a != "passed" && c.status_b == "passed") say(false, "better: " + c.status_a + " in A, passed in B");
  else if (toward > tolerance) say(true, "worse: " + moved + " toward it (tolerance " + percent(tolerance) + ")");
  else if (toward > 0.0) say(false, "within tolerance: " + moved + " toward it");
  else if (toward < 0.0) say(false, "better: " + moved + " away from it");
  else if (c.status_a != c.status_b) say(false, c.status_a + " in A, " + c.status_b + " in B");
  else if (c.value_a != c.value_b) say(false, "changed");
  else say(false, "unchanged");
  return c;
}

Comparison compare_folders(const std::string& a, const std::string& b, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw std::runtime_error(fmt::format("--tolerance {}: must be a fraction of 0 or more", tolerance));
  const std::map<std::string, fs::path> runs_a = scenario_folders(a), runs_b = scenario_folders(b);
  const bool run_a = fs::exists(fs::path(a) / "summary.json"), run_b = fs::exists(fs::path(b) / "summary.json");
  if (run_a != run_b)
    throw std::runtime_error(fmt::format("{} is a {} folder but {} a {} folder: compare two of one kind", a,
                                         run_a ? "run" : "nightly", b, run_b ? "run" : "nightly"));
  Comparison comparison{a, b, tolerance, {}};
  if (run_a) {
    // Two runs are compared whatever their scenarios are named: the question is what changed between them.
    comparison.scenarios.push_back(
        compare_scenario(runs_a.begin()->first, &runs_a.begin()->second, &runs_b.begin()->second, tolerance));
    return comparison;
  }
  for (const auto& [name, folder] : runs_a) {
    const auto in_b = runs_b.find(name);
    comparison.scenarios.push_back(
        compare_scenario(name, &folder, in_b == runs_b.end() ? nullptr : &in_b->second, tolerance));
  }
  for (const auto& [name, folder] : runs_b)
    if (!runs_a.contains(name)) comparison.scenarios.push_back(compare_scenario(name, nullptr, &folder, tolerance));
  return comparison;
}

nlohmann::ordered_json comparison_json(const Comparison& comparison) {
  using ojson = json;
  const auto optional_number = [](const std::optional<double>& v) { return v ? ojson(*v) : ojson(nullptr); };
  ojson scenarios = ojson::array();
  for (const ScenarioComparison& s : comparison.scenarios) {
    ojson cases = ojson::array();
    for (const CaseComparison& c : s.cases)
      cases.push_back({{"name", c.name},
                       {"status_a", c.status_a},
                       {"status_b", c.status_b},
                       {"value_a", optional_number(c.value_a)},
                       {"value_b", optional_number(c.value_b)},
                       {"unit", c.unit},
                       {"limit", c.limit},
                       {"toward_limit", optional_number(c.toward_limit)},
                       {"worse", c.worse},
                       {"verdict", c.verdict}});
    ojson frames = {{"identical", s.frames_note.starts_with("identical")}, {"note", s.frames_note}};
    if (s.frames)
      frames.update({{"frame", s.frames->line},
                     {"at_a_s", s.frames->at_a},
                     {"at_b_s", s.frames->at_b},
                     {"a", s.frames->a},
                     {"b", s.frames->b}});
    scenarios.push_back({{"name", s.name},
                         {"folder_a", s.folder_a},
                         {"folder_b", s.folder_b},
                         {"worse", s.worse()},
                         {"signals_identical", s.signals_identical},
                         {"frames", frames},
                         {"testcases", cases}});
  }
  return {{"program", "pta-harness compare"},
          {"version", PTA_VERSION},
          {"commit", PTA_GIT_COMMIT},
          {"host", host_name()},
          {"a", comparison.a},
          {"b", comparison.b},
          {"tolerance", comparison.tolerance},
          {"verdict", comparison.worse() ? "worse" : "not worse"},
          {"scenarios", scenarios}};
}

void write_comparison(const std::string& folder, const Comparison& comparison) {
  const double now = static_cast<double>(std::time(nullptr));
  std::vector<JunitSuite> suites;
  for (const ScenarioComparison& s : comparison.scenarios) suites.push_back(junit_of(s, now));
  write_junit(folder + "/junit.xml", suites);
  nlohmann::ordered_json summary = comparison_json(comparison);
  summary["started_utc"] = utc_text(now);
  common::write_file(folder + "/summary.json", summary.dump(2) + "\n");
  common::write_file(folder + "/report.html", html_report(comparison));
}

std::string values_text(const CaseComparison& c) {
  const double scale = scale_of(c);
  const auto value = [&](const std::optional<double>& v) { return v ? readable_value(*v, c.unit, scale) : "-"; };
  std::string text = value(c.value_a) + " -> " + value(c.value_b);
  if (c.value_a && c.value_b) text += " (" + signed_readable(*c.value_b - *c.value_a, c.unit, scale) + ")";
  return text;
}

} // namespace pta::harness
