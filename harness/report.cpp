#include "harness/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pta::harness {

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    default: out += c;
    }
  }
  return out;
}

std::string plot_svg(const std::string& script, const std::string& svg_path) {
  const std::string log = (std::filesystem::path(script).parent_path() / "gnuplot.log").string();
  const std::string command = "gnuplot '" + script + "' 2> '" + log + "'";
  if (std::system(command.c_str()) != 0) return {};
  std::ifstream in(svg_path);
  std::stringstream text;
  text << in.rdbuf();
  std::string svg = text.str();
  const size_t start = svg.find("<svg");
  return start == std::string::npos ? std::string() : svg.substr(start);
}

std::string plot_every(size_t rows) { return " every " + std::to_string(std::max<size_t>(1, rows / 5000)); }

namespace {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

} // namespace

JunitSuite junit_suite(const Scenario& s, const RunResult& r) {
  JunitSuite suite{s.name, r.wall_seconds, {}};
  const std::string interrupted =
      r.interrupted_by != 0 ? std::string("interrupted by ") + strsignal(r.interrupted_by) : std::string();
  suite.cases.push_back({"run completes", !r.error.empty() || r.interrupted_by != 0,
                         r.error.empty() ? interrupted : r.error});
  for (const auto& p : r.processes) suite.cases.push_back({"process " + p.name, p.failed, p.name + " " + p.ended});
  for (const auto& c : r.checks)
    if (!c.check.probe) suite.cases.push_back({c.name, !c.passed, c.message});
  return suite;
}

void write_junit(const std::string& path, const std::vector<JunitSuite>& suites) {
  std::ofstream out(path);
  size_t tests = 0, failed = 0;
  double seconds = 0.0;
  for (const JunitSuite& suite : suites) {
    tests += suite.cases.size();
    seconds += suite.seconds;
    for (const JunitCase& c : suite.cases) failed += c.failed ? 1 : 0;
  }
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites tests=\"" << tests << "\" failures=\"" << failed
      << "\" time=\"" << seconds << "\">\n";
  for (const JunitSuite& suite : suites) {
    size_t suite_failed = 0;
    for (const JunitCase& c : suite.cases) suite_failed += c.failed ? 1 : 0;
    out << "  <testsuite name=\"" << escape(suite.name) << "\" tests=\"" << suite.cases.size() << "\" failures=\""
        << suite_failed << "\" errors=\"0\" time=\"" << suite.seconds << "\">\n";
    for (const JunitCase& c : suite.cases) {
      out << "    <testcase classname=\"" << escape(suite.name) << "\" name=\"" << escape(c.name) << "\" time=\"0\">";
      if (c.failed) out << "<failure message=\"" << escape(c.message) << "\"/>";
      else if (!c.message.empty()) out << "<system-out>" << escape(c.message) << "</system-out>";
      out << "</testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
}

void write_summary_json(const std::string& path, const Scenario& s, const RunResult& r) {
  std::ofstream out(path);
  out << "{\n  \"scenario\": " << json_string(s.name) << ",\n  \"file\": " << json_string(s.file)
      << ",\n  \"verdict\": " << json_string(r.verdict())
      << ",\n  \"expect_failure\": " << json_string(s.expect_failure) << ",\n  \"error\": " << json_string(r.error)
      << ",\n  \"emulated_s\": " << json_number(r.trace.empty() ? 0.0 : r.trace.back().t)
      << ",\n  \"wall_s\": " << json_number(r.wall_seconds) << ",\n  \"frames\": " << r.frames
      << ",\n  \"emulator_overruns\": " << json_number(r.overruns) << ",\n  \"processes\": [";
  for (size_t k = 0; k < r.processes.size(); ++k) {
    const auto& p = r.processes[k];
    out << (k ? "," : "") << "\n    {\"name\": " << json_string(p.name) << ", \"ended\": " << json_string(p.ended)
        << ", \"failed\": " << (p.failed ? "true" : "false") << ", \"at_s\": " << json_number(p.at) << "}";
  }
  out << "\n  ],\n  \"checks\": [";
  for (size_t k = 0; k < r.checks.size(); ++k) {
    const auto& c = r.checks[k];
    out << (k ? "," : "") << "\n    {\"name\": " << json_string(c.name) << ", \"move\": " << c.check.move
        << ", \"value\": " << json_number(c.value) << ", \"passed\": " << (c.passed ? "true" : "false")
        << ", \"probe\": " << (c.check.probe ? "true" : "false") << ", \"message\": " << json_string(c.message) << "}";
  }
  out << "\n  ],\n  \"sweep\": [";
  const std::vector<SweepStep> steps = sweep_steps(s, r.checks, r.trace);
  for (size_t k = 0; k < steps.size(); ++k)
    out << (k ? "," : "") << "\n    {\"duration_s\": " << json_number(steps[k].duration) << ", \"move\": "
        << steps[k].move << ", \"passed\": " << (steps[k].passed ? "true" : "false") << ", \"saturated_fraction\": "
        << json_number(steps[k].saturated_fraction) << ", \"why\": " << json_string(steps[k].why) << "}";
  out << "\n  ]\n}\n";
}

void write_html_report(const std::string& folder, const Scenario& s, const RunResult& r) {
  // gnuplot reads signals.csv: t,y_d,z,x3_d,p_rel,u_ff,u_fb,u,u_min,u_max,v,integrator,saturated,watchdog
  const std::string script = folder + "/plots.gp";
  {
    const std::string every = plot_every(r.trace.size());
    std::ofstream gp(script);
    gp << "set terminal svg size 1000,900 dynamic font 'sans,11'\nset output '" << folder << "/plots.svg'\n"
       << "set datafile separator ','\nset key autotitle columnhead top left\nset grid\n"
       << "set multiplot layout 4,1\nset lmargin 12\n"
       << "sat(c) = (column(13) > 0 ? c : 1/0)\n"
       << "set ylabel 'position [mm]'\nplot '" << folder << "/signals.csv'" << every << " using 1:(sat(1e3*$3)) with impulses lc rgb '#ffd0d0' title 'saturated', "
       << "''" << every << " using 1:(1e3*$3) with lines lw 2 title 'z', ''" << every << " using 1:(1e3*$2) with lines dt 2 lw 2 title 'y_d'\n"
       << "set ylabel 'pressure [bar]'\nplot ''" << every << " using 1:($5/1e5) with lines lw 2 title 'p_{rel}', "
       << "''" << every << " using 1:(($4+$12)/1e5) with lines dt 2 lw 2 title 'p reference (x_{3,d} + k_I integral)', "
       << "''" << every << " using 1:($4/1e5) with lines dt 3 title 'x_{3,d}'\n"
       << "set ylabel 'mass flow [g/s]'\nplot ''" << every << " using 1:(1e3*$8) with lines lw 2 title 'u = u_{ff} + u_{fb}', "
       << "''" << every << " using 1:(1e3*$6) with lines title 'u_{ff}', ''" << every << " using 1:(1e3*$9) with lines dt 2 title 'u_{min}', "
       << "''" << every << " using 1:(1e3*$10) with lines dt 2 title 'u_{max}'\n"
       << "set ylabel 'valve v'\nset xlabel 't [s]'\nset yrange [-1.1:1.1]\nplot ''" << every << " using 1:11 with lines lw 2 title 'v'\n"
       << "unset multiplot\n";
  }
  const std::string svg = plot_svg(script, folder + "/plots.svg");
  const bool plotted = !svg.empty();
  std::ofstream out(folder + "/report.html");
  const std::string verdict = r.verdict();
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << escape(s.name)
      << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:4px 8px;text-align:left}.pass{color:#070}.fail{color:#b00;font-weight:bold}"
         "</style></head><body>\n<h1>" << escape(s.name) << ": <span class=\"" << (verdict == "pass" ? "pass\">PASS" : verdict == "fail" ? "fail\">FAIL" : "fail\">INTERRUPTED")
      << "</span></h1>\n<p>" << escape(s.description) << "</p>\n<p>Scenario <code>" << escape(s.file)
      << "</code>; " << (r.trace.empty() ? 0.0 : r.trace.back().t) << " s emulated in " << r.wall_seconds
      << " s; " << r.frames << " frames recorded (<a href=\"frames.log\">frames.log</a>, "
      << "<a href=\"signals.csv\">signals.csv</a>).</p>\n";
  if (r.interrupted_by != 0)
    out << "<p class=\"fail\">Run interrupted by " << escape(strsignal(r.interrupted_by))
        << ": the controller was stopped first and the rig recorded for " << safe_state_tail
        << " s more (its safe state is checked below).</p>\n";
  if (!r.error.empty()) out << "<p class=\"fail\">Run did not complete: " << escape(r.error) << "</p>\n";
  out << "<h2>Checks</h2>\n<table><tr><th>check</th><th>result</th><th>measured</th></tr>\n";
  for (const auto& c : r.checks)
    if (!c.check.probe)
      out << "<tr><td>" << escape(c.name) << "</td><td class=\"" << (c.passed ? "pass\">pass" : "fail\">FAIL")
        << "</td><td>" << escape(c.message) << "</td></tr>\n";
  out << "</table>\n";
  if (const std::vector<SweepStep> steps = sweep_steps(s, r.checks, r.trace); !steps.empty()) {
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
  if (plotted) out << "<p>Saturated periods shaded red in the position plot.</p>\n" << svg << "\n";
  else out << "<p class=\"fail\">No plots: gnuplot failed or is not installed (see gnuplot.log).</p>\n";
  out << "</body></html>\n";
}

} // namespace pta::harness
