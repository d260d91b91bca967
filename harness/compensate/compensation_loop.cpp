#include "harness/compensate/compensation_loop.hpp"

#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "controller/file/controller_file.hpp"
#include "emulator/plant_effects.hpp"
#include "harness/diagnosis/diagnosis_files.hpp"
#include "harness/io/csv.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/run/run.hpp"
#include "harness/run/scenario_run.hpp"
#include "harness/scenario/checks.hpp"
#include "pta_version.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>

namespace pta::harness {
namespace {

/// How far the errors may rise before the loop's check fails: what the noise moves them by from run to run.
constexpr double rise_tolerance = 0.2;       // of the error before
constexpr double max_error_tolerance = 2e-6; // m: two standard deviations of a 1 um sensor

double rms_over(const std::vector<MoveTracking>& moves) {
  double sum = 0.0;
  size_t samples = 0;
  for (const MoveTracking& m : moves) {
    sum += m.rms_error * m.rms_error * static_cast<double>(m.samples);
    samples += m.samples;
  }
  return samples > 0 ? std::sqrt(sum / static_cast<double>(samples)) : 0.0;
}

nlohmann::json tracking_json(const MoveTracking& m) {
  return {{"max_error_m", m.max_error},
          {"rms_error_m", m.rms_error},
          {"saturated_s", m.saturated},
          {"integrator_peak_Pa", m.integrator_peak}};
}

void write_summary(const std::string& path, const CompensateOutcome& o) {
  nlohmann::json compensated = nlohmann::json::array(), refused = nlohmann::json::array(),
                 moves = nlohmann::json::array();
  for (const auto& [effect, value] : o.choice.compensated)
    compensated.push_back({{"effect", effect}, {"value", value}, {"unit", unit_of(effect)}});
  for (const auto& [effect, why] : o.choice.refused) refused.push_back({{"effect", effect}, {"why", why}});
  for (size_t k = 0; k < o.before.size(); ++k)
    moves.push_back({{"move", k + 1},
                     {"before", tracking_json(o.before[k])},
                     {"after", k < o.after.size() ? tracking_json(o.after[k]) : nlohmann::json(nullptr)},
                     {"clean", k < o.clean.size() ? tracking_json(o.clean[k]) : nlohmann::json(nullptr)}});
  nlohmann::json cases = nlohmann::json::array(), properties = nlohmann::json::object();
  for (const JunitCase& c : o.suite.cases)
    cases.push_back({{"name", c.name}, {"status", to_string(c.status)}, {"message", c.message}, {"time_s", c.seconds}});
  for (const auto& [name, value] : o.suite.properties) properties[name] = value;
  const nlohmann::json summary = {
      {"program", "pta-harness compensate"},
      {"version", PTA_VERSION},
      {"commit", PTA_GIT_COMMIT},
      {"host", o.suite.host},
      {"started_utc", utc_text(o.suite.started_at)},
      {"started_at", o.suite.started_at},
      {"wall_s", o.suite.seconds},
      {"properties", properties},
      {"scenario", o.scenario.name},
      {"compensation_expected", to_string(o.scenario.compensation)},
      {"diagnosis_verdict", std::string(diagnose::to_string(o.verdict))},
      {"compensated", compensated},
      {"refused", refused},
      {"moves", moves},
      {"rms_error_m",
       {{"before", o.rms_before},
        {"after", o.after.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.rms_after)},
        {"clean", o.clean.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.rms_clean)}}},
      {"gained", o.gained},
      // The night's history follows the RMS error compensated (harness/nightly/nightly_history).
      {"checks",
       {{{"name", "compensation_gain"},
         {"value", o.after.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.rms_after)},
         {"unit", "m"},
         {"passed", o.passed},
         {"message", o.message}}}},
      {"testcases", cases},
  };
  common::write_file(path, summary.dump(2) + "\n");
}

void write_report(const std::string& path, const CompensateOutcome& o) {
  std::string page = html_page_start("compensation: " + o.scenario.name);
  page += "<h1>Compensation: " + escape(o.scenario.name) + "</h1>\n<p>" + escape(o.message) + "</p>\n";
  page += "<p>Diagnosis: " + escape(std::string(diagnose::to_string(o.verdict))) +
          " (<a href=\"diagnosis/report.html\">report</a>). Runs: <a href=\"before/report.html\">before</a>";
  if (!o.after.empty()) page += ", <a href=\"after/report.html\">after</a>";
  page += "; the compensating <a href=\"controller.yaml\">controller.yaml</a>.</p>\n";
  page += "<h2>Compensated</h2>\n<table><tr><th>effect</th><th>value</th><th>unit</th></tr>\n";
  for (const auto& [effect, value] : o.choice.compensated)
    page += "<tr><td>" + escape(effect) + "</td><td>" + common::exact_text(value) + "</td><td>" +
            escape(unit_of(effect)) + "</td></tr>\n";
  page += "</table>\n<h2>Refused</h2>\n<table><tr><th>effect</th><th>why</th></tr>\n";
  for (const auto& [effect, why] : o.choice.refused)
    page += "<tr><td>" + escape(effect) + "</td><td>" + escape(why) + "</td></tr>\n";
  page += "</table>\n<h2>Gain per move</h2>\n<table><tr><th>move</th><th>max |e| [um]</th><th>RMS e [um]</th>"
          "<th>saturated [s]</th><th>integrator peak [Pa]</th></tr>\n";
  for (size_t k = 0; k < o.before.size(); ++k) {
    const MoveTracking& b = o.before[k];
    const MoveTracking a = k < o.after.size() ? o.after[k] : b;
    page += fmt::format("<tr><td>{}</td><td>{:.1f} &rarr; {:.1f}</td><td>{:.2f} &rarr; {:.2f}</td><td>{:.3f} &rarr; "
                        "{:.3f}</td><td>{:.0f} &rarr; {:.0f}</td></tr>\n",
                        k + 1, b.max_error * 1e6, a.max_error * 1e6, b.rms_error * 1e6, a.rms_error * 1e6, b.saturated,
                        a.saturated, b.integrator_peak, a.integrator_peak);
  }
  page += "</table>\n";
  page += html_page_end;
  common::write_file(path, page);
}

/// The travel a lagging reading r (m) at times t (s) stands for: r + lag dr/dt, the rate the slope of a least-squares
/// line through the readings within 25 samples either side (fewer at the ends): its noise is a twentieth of a
/// difference quotient's, and it is exact for the moves' polynomials to their cubic term.
std::vector<double> travel_from_reading(const std::vector<double>& t, const std::vector<double>& r, double lag) {
  if (lag == 0.0) return r;
  constexpr size_t half_window = 25;
  std::vector<double> out(r.size());
  for (size_t k = 0; k < r.size(); ++k) {
    const size_t from = k > half_window ? k - half_window : 0, to = std::min(r.size(), k + half_window + 1);
    double t_mean = 0.0, r_mean = 0.0;
    for (size_t i = from; i < to; ++i) {
      t_mean += t[i];
      r_mean += r[i];
    }
    t_mean /= static_cast<double>(to - from);
    r_mean /= static_cast<double>(to - from);
    double covariance = 0.0, variance = 0.0;
    for (size_t i = from; i < to; ++i) {
      covariance += (t[i] - t_mean) * (r[i] - r_mean);
      variance += (t[i] - t_mean) * (t[i] - t_mean);
    }
    out[k] = r[k] + (variance > 0.0 ? lag * covariance / variance : 0.0);
  }
  return out;
}

/// What the scenario expects of the loop, judged: "" when it holds, else why not.
std::string expectation_missed(const CompensateOutcome& o) {
  if (o.scenario.compensation == ExpectedCompensation::refused)
    return o.choice.compensated.empty() && !o.choice.refused.empty()
               ? ""
               : "expected every cause refused; " + std::to_string(o.choice.compensated.size()) + " compensated, " +
                     std::to_string(o.choice.refused.size()) + " refused";
  if (o.choice.compensated.empty()) return "expected a gain; nothing was compensated";
  return o.gained ? "" : "expected a gain: " + o.message;
}

JunitSuite loop_suite(const CompensateOutcome& o, const JunitSuite& before, double started_at, double seconds) {
  JunitSuite suite{o.scenario.name, seconds, started_at, before.host, {}, before.properties};
  suite.properties.emplace_back("loop", "compensate");
  suite.cases.push_back(
      o.choice.compensated.empty()
          ? JunitCase{"compensation_gain", CaseStatus::skipped, o.message, seconds}
          : JunitCase{"compensation_gain", o.passed ? CaseStatus::passed : CaseStatus::failed, o.message, seconds});
  if (o.scenario.compensation == ExpectedCompensation::none) return suite;
  const std::string name = std::string("compensation expected: ") + to_string(o.scenario.compensation);
  if (o.scenario.compensation == ExpectedCompensation::gain && o.clean.empty())
    suite.cases.push_back({name, CaseStatus::skipped, "against the rig: no clean run to judge the gain by", 0.0});
  else if (const std::string missed = expectation_missed(o); !missed.empty())
    suite.cases.push_back({name, CaseStatus::failed, missed, seconds});
  else suite.cases.push_back({name, CaseStatus::passed, o.message, seconds});
  return suite;
}

} // namespace

bool CompensateOutcome::all_passed() const {
  return std::ranges::none_of(
      suite.cases, [](const JunitCase& c) { return c.status == CaseStatus::failed || c.status == CaseStatus::error; });
}

std::vector<std::string> gain_rows(const CompensateOutcome& o) {
  std::vector<std::string> rows;
  for (size_t k = 0; k < o.before.size(); ++k) {
    const MoveTracking& b = o.before[k];
    const MoveTracking a = k < o.after.size() ? o.after[k] : b;
    rows.push_back(fmt::format("move {}: max |e| {:.1f} -> {:.1f} um, RMS {:.2f} -> {:.2f} um, saturated {:.3f} -> "
                               "{:.3f} s, integrator peak {:.0f} -> {:.0f} Pa",
                               k + 1, b.max_error * 1e6, a.max_error * 1e6, b.rms_error * 1e6, a.rms_error * 1e6,
                               b.saturated, a.saturated, b.integrator_peak, a.integrator_peak));
  }
  return rows;
}

std::vector<MoveTracking> move_tracking(const Scenario& scenario, const std::string& signals_csv,
                                        const PositionSensorFound& sensor) {
  const std::set<std::string> used{"t_s", "y_d_m", "z_m", "integrator_Pa", "saturated"};
  const CsvTable table = read_csv(signals_csv, [&](const std::string& name) { return used.contains(name); });
  const std::vector<double>&t = table.values("t_s"), &y_d = table.values("y_d_m"),
        &integrator = table.values("integrator_Pa"), &saturated = table.values("saturated");
  const std::vector<double> z = travel_from_reading(t, table.values("z_m"), sensor.lag);
  std::vector<MoveTracking> out;
  for (size_t move = 1; move <= scenario.moves.size(); ++move) {
    Check check;
    check.move = static_cast<int>(move);
    const CheckSpan span = check_span(scenario, check);
    MoveTracking m;
    double previous = span.from;
    for (size_t k = 0; k < t.size(); ++k) {
      if (t[k] < span.from || t[k] > span.to) continue;
      const double error = y_d[k] - (z[k] - sensor.offset);
      m.max_error = std::max(m.max_error, std::abs(error));
      m.rms_error += error * error;
      m.integrator_peak = std::max(m.integrator_peak, std::abs(integrator[k]));
      if (saturated[k] != 0.0) m.saturated += t[k] - previous;
      previous = t[k];
      ++m.samples;
    }
    if (m.samples > 0) m.rms_error = std::sqrt(m.rms_error / static_cast<double>(m.samples));
    out.push_back(m);
  }
  return out;
}

CompensationChoice choose_compensation(const diagnose::Diagnosis& d, bool reverse) {
  CompensationChoice out;
  std::set<std::string> unsure(d.ambiguous.begin(), d.ambiguous.end());
  for (const diagnose::Alternative& a : d.alternatives) unsure.insert(a.replaces);
  for (const diagnose::Cause& c : d.causes) {
    if (d.verdict == diagnose::Verdict::unexplained)
      out.refused.emplace_back(c.effect, "the diagnosis is unexplained: " + d.remains);
    else if (unsure.contains(c.effect))
      out.refused.emplace_back(c.effect, "the diagnosis cannot tell it from another candidate (ambiguous)");
    else if (!file::is_compensable(c.effect))
      out.refused.emplace_back(c.effect, "the controller cannot compensate it (docs/compensation.md)");
    else if (!reverse) out.compensated.emplace_back(c.effect, c.value);
    else {
      const emulator::Condition& condition = *emulator::condition_named(c.effect);
      const double reversed = 2.0 * condition.disabled() - c.value;
      if (condition.allows(reversed)) out.compensated.emplace_back(c.effect, reversed);
      else out.refused.emplace_back(c.effect, "reversed, " + common::exact_text(reversed) + " is out of its range");
    }
  }
  return out;
}

namespace {

/// What the diagnosis found of the position sensor and the loop compensates: every run is judged on the travel, the
/// reading less that offset, that lag undone.
PositionSensorFound position_sensor_found(const diagnose::Diagnosis& diagnosis, const CompensationChoice& choice) {
  PositionSensorFound sensor;
  const auto compensated = [&](const std::string& name) {
    return std::ranges::any_of(choice.compensated, [&](const auto& e) { return e.first == name; });
  };
  for (const diagnose::Cause& c : diagnosis.causes) {
    if (c.effect == "position_offset" && compensated(c.effect)) sensor.offset = c.value;
    if (c.effect == "position_sensor_lag" && compensated(c.effect)) sensor.lag = c.value;
  }
  return sensor;
}

/// The controller's model with the compensated effects (OUT/plant.yaml) and its controller file naming them
/// (OUT/controller.yaml, returned).
std::string write_compensating_controller(const CompensateOutcome& o, const file::ControllerFile& controller,
                                          bool reverse) {
  std::map<std::string, double> effects = emulator::plant_effects(controller.model_path);
  std::vector<std::string> names;
  for (const auto& [effect, value] : o.choice.compensated) {
    effects[effect] = value;
    names.push_back(effect);
  }
  common::write_file(o.out_dir + "/plant.yaml",
                     extended_plant_text(controller.model_path, effects,
                                         std::string("Compensated by pta-harness compensate: the causes of "
                                                     "diagnosis/ it takes") +
                                             (reverse ? ", each reversed (--reverse)" : "")));
  const std::string controller_path = o.out_dir + "/controller.yaml";
  common::write_file(controller_path,
                     file::controller_text(controller.settings, "plant.yaml", names,
                                           "Written by pta-harness compensate: " + o.scenario.controller_path +
                                               " compensating what diagnosis/ found (docs/compensation.md)"));
  return controller_path;
}

/// Passed and gained, and the message saying why, from the tracking before and after (and without the effects).
void judge_the_gain(CompensateOutcome& o, bool after_passed) {
  std::vector<size_t> raised;
  for (size_t k = 0; k < o.before.size(); ++k)
    if (o.after[k].max_error >
        o.before[k].max_error + std::max(rise_tolerance * o.before[k].max_error, max_error_tolerance))
      raised.push_back(k + 1);
  const bool worse = o.rms_after > (1.0 + rise_tolerance) * o.rms_before;
  o.passed = !worse && raised.empty() && after_passed;
  o.gained = !o.clean.empty() && (o.rms_after <= 0.5 * o.rms_before || o.rms_after <= 1.5 * o.rms_clean);
  o.message =
      fmt::format("RMS tracking error over the moves {:.2f} -> {:.2f} um", o.rms_before * 1e6, o.rms_after * 1e6);
  if (!o.clean.empty())
    o.message += fmt::format(" ({:.2f} um without the hidden effects: {})", o.rms_clean * 1e6,
                             o.gained ? "halved or within 1.5 times it" : "neither halved nor within 1.5 times it");
  if (worse) o.message += "; compensation made tracking worse";
  if (!raised.empty())
    o.message += fmt::format("; max error raised beyond the noise in move(s) {}", fmt::join(raised, ", "));
  if (!after_passed) o.message += "; the scenario's checks fail with compensation (after/report.html)";
}

} // namespace

CompensateOutcome compensate(const CompensateRequest& request) {
  const double started_at = epoch_now(); // s since the epoch
  const auto start = std::chrono::steady_clock::now();
  CompensateOutcome o;
  o.scenario = load_scenario(request.scenario);
  const Scenario& s = o.scenario;
  o.out_dir = request.out.empty() ? "out/compensate-" + s.name : request.out;
  const OutputFolder folder(o.out_dir, {s.file, s.plant_path, s.controller_path});
  const file::ControllerFile controller = file::load_controller(s.controller_path);

  RunRequest run;
  run.scenario = request.scenario;
  run.bin_dir = request.bin_dir;
  run.inproc = request.inproc;
  run.rig = request.rig;
  run.compress = request.compress;
  // Each run into its folder, whole: a run cut short judges nothing.
  const auto run_into = [&](const std::string& name, const std::string& what) {
    run.out = o.out_dir + "/" + name;
    RunOutcome outcome = run_and_report(run);
    if (!outcome.result.error.empty() || outcome.result.cut_short)
      throw std::runtime_error(run.out + ": the run " + what + " did not complete: " + outcome.result.stop_cause());
    return outcome;
  };
  const JunitSuite before_suite = run_into("before", "before compensation").suite;

  DiagnoseRequest diagnosis;
  diagnosis.recording = recorded_path(o.out_dir + "/before", signals_csv_name);
  diagnosis.plant = controller.model_path;
  diagnosis.out = o.out_dir + "/diagnosis";
  diagnosis.fit.candidates = request.candidates;
  diagnosis.fit.cut_breakaways = request.cut_breakaways || s.cut_breakaways;
  const DiagnosisFiles diagnosed =
      diagnose_into_folder(diagnosis, [](const std::string& line) { spdlog::info("{}", line); });
  o.verdict = diagnosed.diagnosis.verdict;
  o.choice = choose_compensation(diagnosed.diagnosis, request.reverse);

  // Every run is judged on the travel the diagnosis found: the reading less the offset it found, its lag undone, where
  // compensated.
  const PositionSensorFound sensor = position_sensor_found(diagnosed.diagnosis, o.choice);
  o.before = move_tracking(s, recorded_path(o.out_dir + "/before", signals_csv_name), sensor);
  o.rms_before = rms_over(o.before);
  if (s.target != Target::rig && has_faults(s)) {
    run.without_faults = true;
    (void)run_into("clean", "without the hidden effects");
    run.without_faults = false;
    o.clean = move_tracking(s, recorded_path(o.out_dir + "/clean", signals_csv_name), {});
  } else if (s.target != Target::rig) {
    o.clean = move_tracking(s, recorded_path(o.out_dir + "/before", signals_csv_name),
                            {}); // it hides nothing: the run was clean
  }
  o.rms_clean = rms_over(o.clean);

  if (o.choice.compensated.empty()) {
    o.message = "nothing compensated: " +
                (o.choice.refused.empty() ? std::string("the diagnosis found no cause") : "every cause refused");
  } else {
    run.controller_file = write_compensating_controller(o, controller, request.reverse);
    const RunOutcome after = run_into("after", "with compensation");
    o.after = move_tracking(s, recorded_path(o.out_dir + "/after", signals_csv_name), sensor);
    o.rms_after = rms_over(o.after);
    judge_the_gain(o, after.result.passed());
  }
  o.suite = loop_suite(o, before_suite, started_at,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  write_junit(o.out_dir + "/junit.xml", {o.suite});
  write_summary(o.out_dir + "/summary.json", o);
  write_report(o.out_dir + "/report.html", o);
  return o;
}

} // namespace pta::harness
