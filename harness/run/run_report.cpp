#include "harness/run/run_report.hpp"
#include "common/file_output.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/report/html_page.hpp"
#include "harness/scenario/check_kinds.hpp"
#include "harness/scenario/checks.hpp"

#include "common/text_digits.hpp"
#include "pta_version.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>

namespace pta::harness {

JunitSuite junit_suite(const Scenario& s, const RunResult& r) {
  JunitSuite suite{s.name, r.wall_seconds, r.started_at, host_name(), {}, {}};
  suite.properties = {{"version", PTA_VERSION},        {"commit", PTA_GIT_COMMIT},
                      {"scenario_file", s.file},       {"scenario_sha256", s.file_sha256},
                      {"target", to_string(s.target)}, {"clock", to_string(s.clock)},
                      {"seed", std::to_string(s.seed)}};
  // The root cause of a run cut short: the first process that failed, or the run's own error or interrupt.
  const ProcessReport* root = nullptr;
  for (const ProcessReport& p : r.processes)
    if (p.failed && (root == nullptr || p.at < root->at)) root = &p;
  JunitCase run{"run completes", CaseStatus::passed, "", r.wall_seconds};
  if (r.interrupted_by != 0) {
    run.status = CaseStatus::error;
    run.message = r.stop_cause() + (r.cut_at >= 0.0 ? fmt::format(" at t = {:.3f} s", r.cut_at) : "");
  } else if (r.cut_short && root != nullptr) {
    run.status = CaseStatus::skipped;
    run.message = "cut short by its root cause, testcase 'process " + root->name + "': " + r.stop_cause();
  } else if (!r.error.empty()) {
    run.status = CaseStatus::error;
    run.message = r.error;
  }
  suite.cases.push_back(run);
  if (r.senders == RunResult::Senders::attributed)
    suite.cases.push_back({"frames from their own senders",
                           r.foreign_frames.empty() ? CaseStatus::passed : CaseStatus::failed,
                           r.foreign_frames.empty() ? "every frame came from one client per node, as the DBC gives it"
                                                    : "foreign frames on the run's bus: " + r.foreign_frames,
                           0.0});
  else if (r.senders == RunResult::Senders::shared_bus)
    suite.cases.push_back({"frames from their own senders", CaseStatus::skipped,
                           "a shared bus: no frame can be attributed to its sender, so a forged one goes unseen", 0.0});
  for (const ProcessReport& p : r.processes) {
    JunitCase c{"process " + p.name, CaseStatus::passed, p.name + " " + p.ended, r.wall_between(0.0, p.at)};
    if (p.failed && r.cut_short && &p != root) {
      c.status = CaseStatus::skipped;
      c.message = "ended after the root cause (" + r.stop_cause() + "): " + c.message;
    } else if (p.failed) {
      // The build under test failing is a failure; the harness's own processes failing keep it from judging.
      c.status = p.name == controller_process_name ? CaseStatus::failed : CaseStatus::error;
    }
    suite.cases.push_back(c);
  }
  for (const CheckResult& c : r.checks) {
    if (c.check.probe) continue;
    const CheckSpan span = check_span(s, c.check);
    const CaseStatus status = !c.skipped.empty() ? CaseStatus::skipped
                              : c.passed         ? CaseStatus::passed
                                                 : CaseStatus::failed;
    suite.cases.push_back({c.name, status, c.skipped.empty() ? c.message : c.skipped,
                           status == CaseStatus::skipped ? 0.0 : r.wall_between(span.from, span.to)});
  }
  return suite;
}

JunitSuite start_error_suite(const std::string& name, double started_at, const std::string& cause) {
  return {name, 0.0, started_at, host_name(), {{"run starts", CaseStatus::error, cause, 0.0}}, {}};
}

nlohmann::ordered_json limit_json(const Check& c) {
  nlohmann::ordered_json limit = nlohmann::ordered_json::object();
  if (c.limits.below) limit["below"] = *c.limits.below;
  if (c.limits.at_least) limit["at_least"] = *c.limits.at_least;
  if (c.limits.at_most) limit["at_most"] = *c.limits.at_most;
  if (c.limits.expected) limit["expected"] = *c.limits.expected;
  return limit;
}

namespace run_assets {
extern const std::string_view summary_schema;
} // namespace run_assets

nlohmann::ordered_json summary_schema() {
  nlohmann::ordered_json schema = nlohmann::ordered_json::parse(run_assets::summary_schema);
  nlohmann::ordered_json& check = schema.at("properties").at("checks").at("items").at("properties");
  for (const CheckKind& kind : check_kinds) {
    check.at("kind").at("enum").push_back(std::string(kind.name));
    nlohmann::ordered_json& units = check.at("unit").at("enum");
    const std::string unit(kind.unit);
    if (std::find(units.begin(), units.end(), unit) == units.end()) units.push_back(unit);
  }
  return schema;
}

void write_summary_json(const std::string& path, const Scenario& s, const RunResult& r, const JunitSuite& suite,
                        const std::string& verdict) {
  using json = nlohmann::ordered_json;
  json summary = {{"program", "pta-harness"},
                  {"version", PTA_VERSION},
                  {"commit", PTA_GIT_COMMIT},
                  {"host", suite.host},
                  {"started_utc", utc_text(r.started_at)},
                  {"started_at", r.started_at},
                  {"scenario", s.name},
                  {"file", s.file},
                  {"cwd", std::filesystem::current_path().string()},
                  {"target", to_string(s.target)},
                  {"clock", to_string(s.clock)},
                  {"verdict", verdict},
                  {"expect_failure", s.expect_failure},
                  {"expect_failure_cause", s.expect_failure.empty() ? "" : to_string(s.expect_cause)},
                  {"properties", json::object()},
                  {"error", r.error},
                  {"emulated_s", r.emulated},
                  {"wall_s", r.wall_seconds},
                  {"frames", r.frames},
                  {"emulator_overruns", r.overruns}};
  json processes = json::array();
  for (const ProcessReport& p : r.processes)
    processes.push_back(
        {{"name", p.name}, {"ended", p.ended}, {"failed", p.failed}, {"at_s", p.at}, {"by_scenario", p.by_scenario}});
  summary["processes"] = processes;
  for (const auto& [name, value] : suite.properties) summary["properties"][name] = value;
  json checks = json::array();
  for (const CheckResult& c : r.checks)
    checks.push_back({{"name", c.name},
                      {"kind", c.check.kind},
                      {"move", c.check.move},
                      {"value", c.value},
                      {"at_s", c.at},
                      {"unit", check_kind(c.check.kind)->unit},
                      {"limit", limit_json(c.check)},
                      {"passed", c.passed},
                      {"skipped", c.skipped},
                      {"probe", c.check.probe},
                      {"message", c.message}});
  summary["checks"] = checks;
  json sweep = json::array();
  for (const SweepStep& step : r.sweep)
    sweep.push_back({{"duration_s", step.duration},
                     {"move", step.move},
                     {"passed", step.passed},
                     {"saturated_fraction", step.saturated_fraction},
                     {"why", step.why}});
  summary["sweep"] = sweep;
  json cases = json::array();
  for (const JunitCase& c : suite.cases)
    cases.push_back({{"name", c.name}, {"status", to_string(c.status)}, {"message", c.message}, {"time_s", c.seconds}});
  summary["testcases"] = cases;
  std::ostringstream out;
  out << summary.dump(2) << "\n";
  common::write_file(path, out.str());
}

void write_html_report(const std::string& folder, const Scenario& s, const RunResult& r) {
  const std::string plots = r.report_trace.html(s, r.checks);
  std::ostringstream out;
  const std::string verdict = r.verdict();
  out << html_page_start(s.name) << "<h1>" << escape(s.name) << ": <span class=\""
      << (verdict == "pass"   ? "pass\">PASS"
          : verdict == "fail" ? "fail\">FAIL"
                              : "fail\">INTERRUPTED")
      << "</span></h1>\n<p>" << escape(s.description) << "</p>\n<p>Scenario <code>" << escape(s.file) << "</code>; "
      << fmt::format("{:.4g} s emulated in {:.3g} s", r.emulated, r.wall_seconds) << "; " << r.frames
      << " frames recorded (<a href=\"" << escape(r.frames_file) << "\">" << escape(r.frames_file) << "</a>, <a href=\""
      << escape(r.signals_file) << "\">" << escape(r.signals_file) << "</a>).</p>\n";
  if (r.interrupted_by != 0)
    out << "<p class=\"fail\">Run interrupted by " << escape(strsignal(r.interrupted_by))
        << ": the controller was stopped first and the rig recorded for " << safe_state_tail
        << " s more (its safe state is checked below).</p>\n";
  if (!r.error.empty()) out << "<p class=\"fail\">Run did not complete: " << escape(r.error) << "</p>\n";
  if (!r.foreign_frames.empty())
    out << "<p class=\"fail\">Foreign frames on the run's bus: " << escape(r.foreign_frames) << "</p>\n";
  if (r.senders == RunResult::Senders::shared_bus)
    out << "<p>A shared bus: no frame could be attributed to its sender, so a forged one would go unseen.</p>\n";
  out << "<h2>Checks</h2>\n<table><tr><th>check</th><th>result</th><th>measured</th></tr>\n";
  for (const auto& c : r.checks)
    if (!c.check.probe)
      out << "<tr><td>" << escape(c.name) << "</td><td class=\""
          << (!c.skipped.empty() ? "skip\">skipped"
              : c.passed         ? "pass\">pass"
                                 : "fail\">FAIL")
          << "</td><td>" << escape(c.skipped.empty() ? c.message : c.skipped) << "</td></tr>\n";
  out << "</table>\n";
  if (const std::vector<SweepStep>& steps = r.sweep; !steps.empty()) {
    out << "<h2>Sweep</h2>\n<p>Each T is judged by the sweep's per-move checks; the verdict above is the shortest T "
           "before the first failure.</p>\n<table><tr><th>T [s]</th><th>move</th><th>result</th><th>saturated</th>"
           "<th>why it fails</th></tr>\n";
    for (const SweepStep& step : steps)
      out << "<tr><td>" << step.duration << "</td><td>" << step.move << "</td><td class=\""
          << (step.passed ? "pass\">pass" : "fail\">FAIL") << "</td><td>" << std::lround(100 * step.saturated_fraction)
          << " %</td><td>" << escape(step.why) << "</td></tr>\n";
    out << "</table>\n";
  }
  out << "<h2>Processes</h2>\n<table><tr><th>process</th><th>ended</th></tr>\n";
  for (const auto& p : r.processes)
    out << "<tr><td>" << escape(p.name) << "</td><td class=\"" << (p.failed ? "fail\">" : "pass\">") << escape(p.ended)
        << " (t = " << p.at << " s)</td></tr>\n";
  out << "</table>\n<h2>Signals</h2>\n";
  out << "<p>Each move's transition shaded blue and numbered; saturated periods red in the position plot; the checks' "
         "limits dashed red, each failure marked with a cross. Drag to zoom, double-click to reset; "
      << escape(r.signals_file) << " has every period.</p>\n"
      << plots << "\n";
  out << html_page_end;
  common::write_file(folder + "/report.html", out.str());
}

} // namespace pta::harness
