#pragma once
// Reports of one run in its output folder: junit.xml (one testcase per check, classname = scenario), summary.json,
// and report.html (plots like the paper's Fig. 7, the check table, the processes).

#include "harness/report/escape.hpp"
#include "harness/report/junit.hpp"
#include "harness/run/run.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace pta::harness {

/// The testcases of a run: "run completes", one per process, one per check (a sweep's probes stand behind its
/// verdict). A run cut short fails once, at its root cause (RunResult::stop_cause): the failed process or, for an
/// interrupt or an error of the run itself, "run completes"; what it made meaningless is skipped.
[[nodiscard]] JunitSuite junit_suite(const Scenario& scenario, const RunResult& result);
/// A run that could not start: one `error` testcase, "run starts", naming the cause.
[[nodiscard]] JunitSuite start_error_suite(const std::string& name, double started_at, const std::string& cause);
/// summary.json: who made it (program, version, commit, host, UTC start), the run, its checks and `testcases`, the
/// suite as junit.xml has it (the nightly merges those). `verdict` is "error" for a run that could not start.
void write_summary_json(const std::string& path, const Scenario& scenario, const RunResult& result,
                        const JunitSuite& suite, const std::string& verdict);
/// A check's limit as numbers in the unit of its kind: {"below": X}, {"at_least": L, "at_most": H}, ... (summary.json
/// and `pta.load_scenario` have it so).
[[nodiscard]] nlohmann::ordered_json limit_json(const Check& check);
/// summary.json's JSON Schema (`pta-harness schema`), with every check kind and unit of their declarations.
[[nodiscard]] nlohmann::ordered_json summary_schema();
/// report.html: the verdict, the checks, a sweep's steps, the processes and the plots (harness/report/plot).
void write_html_report(const std::string& folder, const Scenario& scenario, const RunResult& result);

} // namespace pta::harness
