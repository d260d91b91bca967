#pragma once
// Reports of one run in its output folder: junit.xml (one testcase per check, classname = scenario), summary.json,
// and report.html (plots like the paper's Fig. 7 as inline SVG from gnuplot, the check table, the processes).

#include "harness/run.hpp"

#include <string>

namespace pta::harness {

void write_junit(const std::string& path, const Scenario& scenario, const RunResult& result);
void write_summary_json(const std::string& path, const Scenario& scenario, const RunResult& result);
/// Needs gnuplot for the plots; without it the report says so and still lists the checks.
void write_html_report(const std::string& folder, const Scenario& scenario, const RunResult& result);

} // namespace pta::harness
