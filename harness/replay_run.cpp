#include "harness/replay_run.hpp"

#include "common/text_digits.hpp"
#include "controller/file/controller_file.hpp"
#include "controller/node.hpp"
#include "harness/child_process.hpp"
#include "harness/html_page.hpp"
#include "harness/log_replay.hpp"
#include "harness/output_folder.hpp"
#include "harness/report.hpp"
#include "harness/scenario.hpp"
#include "harness/svg_plot.hpp"
#include "model/file/plant_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;
using common::exact_text;

constexpr double answer_timeout = 5.0; // s of wall time for the controller's answer to one sensor frame
constexpr int table_rows = 20;         // differences listed in the report

/// The controller file of the run that recorded `log_path`: its summary.json names the scenario, which names it.
std::string controller_of_recording(const std::string& log_path) {
  const std::string summary_path = (fs::path(log_path).parent_path() / "summary.json").string();
  std::ifstream in(summary_path);
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (!in || summary.is_discarded() || !summary.contains("file"))
    throw std::runtime_error(log_path + ": no summary.json of a pta-harness run beside it names the controller: give "
                                        "--controller FILE");
  // The scenario's path as the run was given it, relative to the folder the run was started in (its "cwd").
  const fs::path scenario = summary["file"].get<std::string>();
  if (scenario.is_relative() && !summary.contains("cwd"))
    throw std::runtime_error(summary_path + ": names the scenario " + scenario.string() +
                             " relative to a folder it "
                             "does not name (a run before \"cwd\" was recorded): give --controller FILE");
  return load_scenario(scenario.is_relative() ? (fs::path(summary["cwd"].get<std::string>()) / scenario).string()
                                              : scenario.string())
      .controller_path;
}

void write_csv(const std::string& path, const ReplayResult& r) {
  std::ofstream out(path);
  out << "t_s,sensor_counter,z_m,p_rel_Pa,v_recorded,v_replayed,v_difference\n";
  for (const ReplayedSample& s : r.samples)
    out << exact_text(s.t) << ',' << s.sensor_counter << ',' << exact_text(s.z) << ',' << exact_text(s.p_rel) << ','
        << (s.recorded ? exact_text(*s.recorded) : "") << ',' << (s.replayed ? exact_text(*s.replayed) : "") << ','
        << (s.recorded && s.replayed ? exact_text(*s.replayed - *s.recorded) : "") << '\n';
  expect_written(out, path);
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
  figure.panels.push_back({"t [s]", "valve v", {recorded, replayed}, std::nullopt, {}, {}});
  const std::string svg = plot::svg(figure);
  std::ofstream out(out_dir + "/report.html");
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
  out << svg << "\n" << html_page_end;
  expect_written(out, out_dir + "/report.html");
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
  const std::string controller_file =
      request.controller.empty() ? controller_of_recording(request.log) : request.controller;
  const std::string out_dir =
      request.out.empty() ? (fs::path(request.log).parent_path() / "replay").string() : request.out;
  const OutputFolder folder(out_dir);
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
                                    {build, controller_file, "--transport", served.spec, "--test-mode"},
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
