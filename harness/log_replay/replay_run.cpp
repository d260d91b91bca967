#include "harness/log_replay/replay_run.hpp"
#include "common/file_output.hpp"

#include "common/text_digits.hpp"
#include "controller/file/controller_file.hpp"
#include "controller/node.hpp"
#include "harness/io/child_process.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/log_replay/log_replay.hpp"
#include "harness/report/escape.hpp"
#include "harness/report/html_page.hpp"
#include "harness/report/plot.hpp"
#include "harness/scenario/scenario.hpp"
#include "model/file/plant_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sstream>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;
using common::exact_text;

constexpr double answer_timeout = 5.0; // s of wall time for the controller's answer to one sensor frame
constexpr int table_rows = 20;         // differences listed in the report

/// What the run that recorded a log says of itself (its summary.json beside the log): what the log must cover.
struct RecordingRun {
  std::string summary_path;
  std::string controller_path;   ///< the controller file of its scenario
  double emulated = 0.0;         ///< s the run recorded
  size_t moves = 0;              ///< of its scenario that started before the run ended
  double controller_until = 0.0; ///< s: until when the controller answered (its end, if it ended early)
};

/// The run beside `log_path`; nullopt without a summary.json there and with --controller given, else an error.
std::optional<RecordingRun> run_of_recording(const std::string& log_path, bool controller_given) {
  RecordingRun run;
  run.summary_path = (fs::path(log_path).parent_path() / "summary.json").string();
  std::ifstream in(run.summary_path);
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (!in || summary.is_discarded() || !summary.contains("file")) {
    if (controller_given) return std::nullopt;
    throw std::runtime_error(log_path + ": no summary.json of a pta-harness run beside it names the controller: give "
                                        "--controller FILE");
  }
  const std::string& summary_path = run.summary_path;
  // The scenario's path as the run was given it, relative to the folder the run was started in (its "cwd").
  const fs::path scenario = summary["file"].get<std::string>();
  if (scenario.is_relative() && !summary.contains("cwd"))
    throw std::runtime_error(summary_path + ": names the scenario " + scenario.string() +
                             " relative to a folder it "
                             "does not name (a run before \"cwd\" was recorded): give --controller FILE");
  const Scenario s = load_scenario(
      scenario.is_relative() ? (fs::path(summary["cwd"].get<std::string>()) / scenario).string() : scenario.string());
  run.controller_path = s.controller_path;
  run.emulated = summary.value("emulated_s", 0.0);
  run.moves = static_cast<size_t>(
      std::count_if(s.moves.begin(), s.moves.end(), [&](const ScenarioMove& m) { return m.at < run.emulated; }));
  run.controller_until = run.emulated;
  for (const auto& process : summary.value("processes", nlohmann::json::array()))
    if (process.value("name", "") == controller_process_name && process.value("at_s", run.emulated) < run.emulated)
      run.controller_until = process.value("at_s", run.emulated);
  return run;
}

/// A replay judges a whole run or nothing: refuses a log that holds less than 90 % of the run's periods, fewer of
/// its moves, or valve commands for less than 90 % of the sensor frames the controller was there to answer.
void check_coverage(const RecordedLog& log, const std::optional<RecordingRun>& run) {
  constexpr double enough = 0.9;
  const double period =
      log.sensor_time.size() > 1 ? log.sensor_time.back() / static_cast<double>(log.sensor_time.size() - 1) : 0.0;
  const size_t sensors = log.sensor_time.size();
  if (run && period > 0.0 && static_cast<double>(sensors) < enough * run->emulated / period)
    throw std::runtime_error(fmt::format("{}: {} sensor frames, {:.0f} % of the {:.0f} periods its run recorded ({}): "
                                         "a replay of part of a run judges part of a build",
                                         log.path, sensors,
                                         100.0 * static_cast<double>(sensors) * period / run->emulated,
                                         run->emulated / period, run->summary_path));
  const size_t moves = static_cast<size_t>(std::count_if(log.inputs.begin(), log.inputs.end(), [](const auto& f) {
    return f.id == protocol::Message<protocol::MotionCommand>::spec.id;
  }));
  if (run && moves < run->moves)
    throw std::runtime_error(fmt::format("{}: {} MotionCommand frames, its run sent {} ({})", log.path, moves,
                                         run->moves, run->summary_path));
  const double until = run ? run->controller_until : log.sensor_time.back();
  size_t due = 0, answered = 0;
  for (size_t k = 0; k < sensors && log.sensor_time[k] <= until; ++k) {
    ++due;
    answered += log.recorded_valve[k].has_value() ? 1 : 0;
  }
  if (static_cast<double>(answered) < enough * static_cast<double>(due))
    throw std::runtime_error(fmt::format("{}: valve commands answer {} of the {} sensor frames the controller was "
                                         "there for: less than {:.0f} %, nothing to judge a build on",
                                         log.path, answered, due, 100.0 * enough));
}

void write_csv(const std::string& path, const ReplayResult& r) {
  std::ostringstream out;
  out << "t_s,sensor_counter,z_m,p_rel_Pa,v_recorded,v_replayed,v_difference\n";
  for (const ReplayedSample& s : r.samples)
    out << exact_text(s.t) << ',' << s.sensor_counter << ',' << exact_text(s.z) << ',' << exact_text(s.p_rel) << ','
        << (s.recorded ? exact_text(*s.recorded) : "") << ',' << (s.replayed ? exact_text(*s.replayed) : "") << ','
        << (s.recorded && s.replayed ? exact_text(*s.replayed - *s.recorded) : "") << '\n';
  common::write_file(path, out.str());
}

std::string verdict_text(const ReplayResult& r, const std::string& build) {
  if (!r.first_divergence)
    return fmt::format("{}: no difference in {} valve commands (of {} sensor frames)", build, r.compared,
                       r.samples.size());
  const ReplayedSample& first = r.samples[*r.first_divergence];
  return fmt::format("{}: first divergence at t = {:.3f} s (sensor frame {}, counter {}): recorded v = {:.6f}, "
                     "replayed v = {:.6f}; {} of {} valve commands differ, max |dv| = {:.6f}",
                     build, first.t, *r.first_divergence + 1, first.sensor_counter, *first.recorded, *first.replayed,
                     r.differing, r.compared, r.max_difference);
}

void write_report(const std::string& out_dir, const RecordedLog& log, const ReplayResult& r, const std::string& verdict,
                  double tolerance) {
  plot::Series recorded{"recorded", {}, {}, plot::Stroke::solid, plot::Mark::line, 2.0, ""};
  plot::Series replayed{"replayed", {}, {}, plot::Stroke::dashed, plot::Mark::line, 2.0, ""};
  for (const ReplayedSample& sample : r.samples) {
    recorded.x.push_back(sample.t);
    recorded.y.push_back(sample.recorded.value_or(NAN));
    replayed.x.push_back(sample.t);
    replayed.y.push_back(sample.replayed.value_or(NAN));
  }
  plot::Figure figure;
  figure.panel_height = 420.0;
  figure.panels.push_back({.x_label = "t [s]", .y_label = "valve v", .series = {recorded, replayed}});
  const std::string plots = plot::html(figure);
  std::ostringstream out;
  out << html_page_start("replay of " + log.path) << "<h1>Replay of " << escape(log.path) << "</h1>\n<p class=\""
      << (r.first_divergence || !r.error.empty() ? "fail" : "pass") << "\">" << escape(verdict) << "</p>\n";
  if (!r.error.empty()) out << "<p class=\"fail\">Stopped: " << escape(r.error) << "</p>\n";
  out << "<p>Tolerance " << tolerance << " (spool position); <a href=\"replay.csv\">replay.csv</a>.</p>\n";
  if (r.first_divergence) {
    out << "<h2>First differences</h2>\n<table><tr><th>t [s]</th><th>sensor counter</th><th>z [mm]</th>"
           "<th>p_rel [Pa]</th><th>v recorded</th><th>v replayed</th></tr>\n";
    int rows = 0;
    for (size_t k = *r.first_divergence; k < r.samples.size() && rows < table_rows; ++k) {
      const ReplayedSample& s = r.samples[k];
      if (!s.recorded || !s.replayed || std::abs(*s.replayed - *s.recorded) <= tolerance) continue;
      out << fmt::format("<tr><td>{:.3f}</td><td>{}</td><td>{:.3f}</td><td>{:.0f}</td><td>{:.6f}</td><td>{:.6f}</td>"
                         "</tr>\n",
                         s.t, s.sensor_counter, s.z * 1e3, s.p_rel, *s.recorded, *s.replayed);
      ++rows;
    }
    out << "</table>\n";
  }
  out << plots << "\n" << html_page_end;
  common::write_file(out_dir + "/report.html", out.str());
}

} // namespace

ReplayOutcome replay_into_folder(const ReplayRequest& request) {
  if (request.inproc && !request.controller_build.empty())
    throw std::runtime_error("--inproc replays the project's controller, not " + request.controller_build);
  const RecordedLog log = read_recorded_log(request.log);
  const auto recorded = std::count_if(log.recorded_valve.begin(), log.recorded_valve.end(),
                                      [](const std::optional<double>& v) { return v.has_value(); });
  if (recorded == 0)
    throw std::runtime_error(request.log + ": no ValveCommand frame answers a Sensor frame: nothing to compare a "
                                           "replay with");
  if (!std::isfinite(request.tolerance) || request.tolerance < 0.0)
    throw std::runtime_error("--tolerance " + exact_text(request.tolerance) + ": must be a finite number, 0 or more");
  const std::optional<RecordingRun> run = run_of_recording(request.log, !request.controller.empty());
  check_coverage(log, run);
  const std::string controller_file = request.controller.empty() ? run->controller_path : request.controller;
  const std::string out_dir =
      request.out.empty() ? (fs::path(request.log).parent_path() / "replay").string() : request.out;
  const OutputFolder folder(out_dir, {request.log, controller_file});
  const std::string build = request.inproc                     ? std::string("the project's controller (in process)")
                            : request.controller_build.empty() ? request.bin_dir + "/pta-controller"
                                                               : fs::absolute(request.controller_build).string();
  spdlog::info("replay: {} sensor frames of {} to {} ({})", log.sensor_inputs.size(), request.log, build,
               controller_file);
  ReplayResult result;
  if (request.inproc) {
    const file::ControllerFile file = file::load_controller(controller_file);
    const model::Plant model = file::load_plant(file.model_path);
    const controller::Controller controller(model, file.settings);
    const std::string bus_name = "inproc:replay-" + std::to_string(::getpid());
    const auto harness_bus = protocol::open_transport(bus_name);
    const auto controller_bus = protocol::open_transport(bus_name);
    controller::ControllerNode node(controller, *controller_bus, true);
    result = replay_log(
        log, *harness_bus,
        [&] {
          if (node.should_announce()) node.announce();
          while (const auto frame = controller_bus->receive(std::chrono::nanoseconds(0))) node.handle(*frame);
        },
        request.tolerance, answer_timeout);
  } else {
    const ServedBus served =
        serve_bus_for_children(out_dir + "/bus.port", protocol::HostedBus::Serving::callers_thread);
    // The build follows the replay's lockstep (TestControl), as against the emulator: --test-mode.
    ChildProcess controller_process(controller_process_name,
                                    {build, "--transport", served.spec, "--test-mode", "--", controller_file},
                                    out_dir + "/controller.log", 0, SIGTERM);
    try {
      result = replay_log(
          log, *served.bus,
          [&] {
            if (!controller_process.running())
              throw std::runtime_error(std::string(controller_process_name) + " " + controller_process.how_it_ended() +
                                       " (log " + out_dir + "/controller.log)");
          },
          request.tolerance, answer_timeout);
    } catch (const std::runtime_error& error) {
      result.error = error.what();
    }
  }
  if (result.error.empty() && result.compared == 0)
    result.error = "no valve command was compared: the build answered none of the " +
                   std::to_string(result.samples.size()) + " sensor frames with one the log also holds";
  write_csv(out_dir + "/replay.csv", result);
  const std::string verdict = verdict_text(result, build);
  write_report(out_dir, log, result, verdict, request.tolerance);
  if (!result.error.empty())
    spdlog::error("replay stopped after {} sensor frames: {}", result.samples.size(), result.error);
  return {out_dir, verdict, !result.error.empty(), result.first_divergence.has_value()};
}

} // namespace pta::harness
