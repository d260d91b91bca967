#pragma once
// Reports of one run in its output folder: junit.xml (one testcase per check, classname = scenario), summary.json,
// and report.html (plots like the paper's Fig. 7 as inline SVG, the check table, the processes).

#include "harness/report/escape.hpp"
#include "harness/run.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace pta::harness {

/// A testcase's outcome as CI servers show it. A failure is the build under test failing (a check, the controller
/// build ending); an error is a run that could not judge it (it could not start, the harness's own processes or the
/// machine failed, an interrupt); skipped is a check the one root cause made meaningless, with why.
enum class CaseStatus { passed, failed, error, skipped };
[[nodiscard]] const char* to_string(CaseStatus status);

/// JUnit XML as CI servers read it (tests/junit/junit.xsd): one testsuite per scenario, classname = scenario.
struct JunitCase {
  std::string name;
  CaseStatus status = CaseStatus::passed;
  std::string message;  ///< why it failed, erred or was skipped, or what passed
  double seconds = 0.0; ///< wall time of the span of the run it judges
};
struct JunitSuite {
  std::string name;
  double seconds = 0.0;    ///< wall time
  double started_at = 0.0; ///< s since the epoch (UTC)
  std::string host;
  std::vector<JunitCase> cases;
  /// <properties> of the suite, for a CI server's filters: the build (version, commit) and the run (scenario file,
  /// target, clock, seed), as summary.json's "properties" has them.
  std::vector<std::pair<std::string, std::string>> properties;
};
/// The testcases of a run: "run completes", one per process, one per check (a sweep's probes stand behind its
/// verdict). A run cut short fails once, at its root cause (RunResult::stop_cause): the failed process or, for an
/// interrupt or an error of the run itself, "run completes"; what it made meaningless is skipped.
[[nodiscard]] JunitSuite junit_suite(const Scenario& scenario, const RunResult& result);
/// A run that could not start: one `error` testcase, "run starts", naming the cause.
[[nodiscard]] JunitSuite start_error_suite(const std::string& name, double started_at, const std::string& cause);
void write_junit(const std::string& path, const std::vector<JunitSuite>& suites);
/// summary.json: who made it (program, version, commit, host, UTC start), the run, its checks and `testcases`, the
/// suite as junit.xml has it (the nightly merges those). `verdict` is "error" for a run that could not start.
void write_summary_json(const std::string& path, const Scenario& scenario, const RunResult& result,
                        const JunitSuite& suite, const std::string& verdict);
/// A check's limit as numbers in the unit of its kind: {"below": X}, {"at_least": L, "at_most": H}, ... (summary.json
/// and `pta.load_scenario` have it so).
[[nodiscard]] nlohmann::ordered_json limit_json(const Check& check);
/// The name of this host, for reports.
[[nodiscard]] std::string host_name();
/// "2026-12-17T06:55:17Z" of s since the epoch.
[[nodiscard]] std::string utc_text(double epoch_seconds);
/// report.html: the verdict, the checks, a sweep's steps, the processes and the plots (harness/svg_plot).
void write_html_report(const std::string& folder, const Scenario& scenario, const RunResult& result);

} // namespace pta::harness
