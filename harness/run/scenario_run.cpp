#include "harness/run/scenario_run.hpp"

#include "harness/io/output_folder.hpp"
#include "harness/report/escape.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <filesystem>
#include <optional>

namespace pta::harness {
namespace {

/// The scenario as the command line changes it: without its faults, another controller build, or in process.
Scenario as_requested(Scenario scenario, const RunRequest& options) {
  if (options.without_faults) {
    if (!has_faults(scenario))
      throw std::runtime_error(options.scenario + ": --without-faults: the scenario has no fault or hidden effect");
    scenario = without_faults(std::move(scenario));
  }
  if (!options.controller_build.empty()) scenario.controller_build = options.controller_build;
  if (!options.controller_file.empty()) scenario.controller_path = options.controller_file;
  if (options.inproc) {
    if (scenario.target == Target::rig) throw std::runtime_error(options.scenario + ": a rig cannot run inproc");
    if (!scenario.controller_build.empty())
      throw std::runtime_error(options.scenario + ": --inproc links the project's controller in, not " +
                               scenario.controller_build);
    if (scenario.clock == Clock::real_time)
      throw std::runtime_error(options.scenario + ": a real-time scenario (clock: real_time) cannot run inproc");
    scenario.target = Target::inproc;
  }
  return scenario;
}

} // namespace

RunOutcome run_and_report(const RunRequest& request) {
  const double started_at = epoch_now();
  // A run that cannot start still leaves junit.xml and summary.json (an `error` testcase naming the cause), so a CI
  // server shows why; the caller logs the cause (exit code 2 as for any bad input).
  RunOutcome outcome;
  Scenario& scenario = outcome.scenario;
  RunResult& result = outcome.result;
  scenario.name = std::filesystem::path(request.scenario).stem().string();
  scenario.file = request.scenario;
  outcome.out_dir = request.out.empty() ? "out/" + scenario.name : request.out;
  std::optional<OutputFolder> folder;
  try {
    scenario = load_scenario(request.scenario);
    outcome.out_dir = request.out.empty() ? "out/" + scenario.name : request.out;
    folder.emplace(outcome.out_dir, std::vector<std::string>{scenario.file, scenario.plant_path,
                                                             scenario.controller_path, request.controller_file});
    scenario = as_requested(std::move(scenario), request);
    RunOptions run;
    run.out_dir = outcome.out_dir;
    run.bin_dir = request.bin_dir;
    run.rig_allowed = request.rig;
    run.bus = request.bus;
    run.progress = request.progress;
    run.compress = request.compress;
    spdlog::info("{}: {:.1f} s against the {} ({})", scenario.name, scenario.duration,
                 scenario.target == Target::rig      ? "rig"
                 : scenario.target == Target::inproc ? "emulator in this process"
                                                     : "emulator",
                 scenario.clock == Clock::lockstep ? "lockstep" : "real time");
    result = run_scenario(scenario, run);
  } catch (const FolderBusy&) {
    throw; // the folder and its files are the holder's
  } catch (const std::exception& error) {
    const std::exception_ptr cause = std::current_exception();
    result.error = error.what();
    result.started_at = started_at;
    // Before the file is read the folder's name is the file's stem: a folder only when it is a plain name
    // ("...yaml" would write into out/..).
    const bool named_folder =
        !request.out.empty() || is_plain_name(std::filesystem::path(outcome.out_dir).filename().string());
    if (!folder && !named_folder) throw;
    if (!folder) {
      try {
        folder.emplace(outcome.out_dir);
      } catch (const std::exception&) {
        std::rethrow_exception(cause); // nowhere of its own to write: the cause alone
      }
    }
    const JunitSuite suite = start_error_suite(scenario.name, started_at, result.error);
    write_junit(outcome.out_dir + "/junit.xml", {suite});
    write_summary_json(outcome.out_dir + "/summary.json", scenario, result, suite, "error");
    throw;
  }
  outcome.suite = junit_suite(scenario, result);
  write_junit(outcome.out_dir + "/junit.xml", {outcome.suite});
  write_summary_json(outcome.out_dir + "/summary.json", scenario, result, outcome.suite, result.verdict());
  write_html_report(outcome.out_dir, scenario, result);
  return outcome;
}

} // namespace pta::harness
