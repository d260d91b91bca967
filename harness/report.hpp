#pragma once
// Reports of one run in its output folder: junit.xml (one testcase per check, classname = scenario), summary.json,
// and report.html (plots like the paper's Fig. 7 as inline SVG from gnuplot, the check table, the processes).

#include "harness/run.hpp"

#include <string>
#include <vector>

namespace pta::harness {

/// Text for HTML and XML: &, <, > and " escaped.
[[nodiscard]] std::string escape(const std::string& text);
/// Runs gnuplot on `script`, its errors to gnuplot.log beside it; the SVG it wrote (from its <svg tag on), or empty
/// when gnuplot failed or is not installed.
[[nodiscard]] std::string plot_svg(const std::string& script, const std::string& svg_path);
/// gnuplot's " every N" that plots at most about 5000 of `rows` points a line: a minute at 1 kHz in full is a page of
/// megabytes that takes gnuplot seconds, more than the run it shows.
[[nodiscard]] std::string plot_every(size_t rows);

/// JUnit XML as CI servers read it: one testsuite per scenario, classname = scenario.
struct JunitCase {
  std::string name;
  bool failed = false;
  std::string message; ///< the failure's message, or what passed
};
struct JunitSuite {
  std::string name;
  double seconds = 0.0; ///< wall time
  std::vector<JunitCase> cases;
};
/// The testcases of a run: "run completes", one per process, one per check (a sweep's probes stand behind its verdict).
[[nodiscard]] JunitSuite junit_suite(const Scenario& scenario, const RunResult& result);
void write_junit(const std::string& path, const std::vector<JunitSuite>& suites);
void write_summary_json(const std::string& path, const Scenario& scenario, const RunResult& result);
/// Needs gnuplot for the plots; without it the report says so and still lists the checks.
void write_html_report(const std::string& folder, const Scenario& scenario, const RunResult& result);

} // namespace pta::harness
