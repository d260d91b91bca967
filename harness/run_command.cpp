// pta-harness run SCENARIO: one scenario against the emulator or the rig, with its reports.

#include "harness/check_kinds.hpp"
#include "harness/commands.hpp"
#include "harness/interrupt.hpp"
#include "harness/output_folder.hpp"
#include "protocol/exit_codes.hpp"
#include "harness/report.hpp"
#include "harness/run.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <exception>
#include <optional>

namespace pta::harness {
namespace {

/// The scenario as the command line changes it: without its faults, another controller build, or in process.
template <class Options>
Scenario as_requested(Scenario scenario, const Options& options) {
  if (options.without_faults) {
    if (scenario.effects.empty() && scenario.injections.empty() && scenario.kill_controller_at < 0.0)
      throw std::runtime_error(options.scenario + ": --without-faults: the scenario has no fault or hidden effect");
    scenario = without_faults(std::move(scenario));
  }
  if (!options.controller_build.empty()) scenario.controller_build = options.controller_build;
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

/// The log lines of what went wrong, then the one-line verdict on stdout.
void report_to_terminal(const Scenario& scenario, const RunResult& result, const JunitSuite& suite,
                        const std::string& out_dir) {
  if (!result.error.empty()) spdlog::error("{}: run failed: {}", scenario.name, result.error);
  for (const auto& p : result.processes)
    if (p.failed) spdlog::error("{}: {} {} at t = {:.3f} s (log {})", scenario.name, p.name, p.ended, p.at, p.log);
  for (const auto& c : result.checks)
    if (c.check.kind == SweepShortestDuration::kind.name && c.skipped.empty())
      spdlog::info("{}: {}: {}", scenario.name, c.name, c.message);
  for (const auto& c : result.checks)
    if (!c.passed && !c.check.probe && c.skipped.empty())
      spdlog::error("{}: FAILED {}: {}", scenario.name, c.name, c.message);
  const auto checks = std::count_if(result.checks.begin(), result.checks.end(),
                                    [](const CheckResult& c) { return !c.check.probe; });
  const auto skipped = std::count_if(suite.cases.begin(), suite.cases.end(),
                                     [](const JunitCase& c) { return c.status == CaseStatus::skipped; });
  if (skipped > 0) spdlog::warn("{}: {} testcases skipped: {}", scenario.name, skipped, result.stop_cause());
  std::string verdict = result.verdict();
  std::transform(verdict.begin(), verdict.end(), verdict.begin(), [](unsigned char c) { return std::toupper(c); });
  std::printf("%s: %s (%td checks, %.1f s emulated in %.1f s); report %s/report.html\n", scenario.name.c_str(),
              verdict.c_str(), checks, result.emulated, result.wall_seconds,
              out_dir.c_str());
}

} // namespace

void add_run_command(CLI::App& app) {
  struct Options {
    std::string scenario, out, controller_build, bus;
    bool rig = false, inproc = false, without_faults = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* command = app.add_subcommand("run", "run a scenario: exit 0 when every check passes");
  command->add_option("scenario", options->scenario, "scenario file (YAML)")->required()->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "output folder (default out/SCENARIO-NAME)");
  command->add_flag("--rig", options->rig, "allow a rig target: drive real hardware");
  command->add_option("--controller-build", options->controller_build,
                      "the controller executable to accept or reject (overrides the scenario's)")
      ->check(CLI::ExistingFile);
  command->add_option("--bus", options->bus,
                      "emulator target: run on this bus instead of the one the harness serves (socketcan:vcan0, "
                      "socketcand://HOST:PORT/CHANNEL)");
  command->add_flag("--inproc", options->inproc,
                    "run an emulator scenario in this process (lockstep, the project's controller): fast sweeps");
  command->add_flag("--without-faults", options->without_faults,
                    "run the scenario with its faults and hidden effects removed (emulator.effects, injections, "
                    "kill_controller_at): a scenario that still passes tests nothing");
  command->callback([options] {
    const double started_at = epoch_now();
    // A run that cannot start still leaves junit.xml and summary.json (an `error` testcase naming the cause), so a CI
    // server shows why; the cause is logged and the exit code is 2 as for any bad input.
    Scenario scenario;
    scenario.name = std::filesystem::path(options->scenario).stem().string();
    scenario.file = options->scenario;
    std::string out_dir = options->out.empty() ? "out/" + scenario.name : options->out;
    RunResult result;
    RunOptions run;
    std::optional<OutputFolder> folder;
    try {
      scenario = load_scenario(options->scenario);
      out_dir = options->out.empty() ? "out/" + scenario.name : options->out;
      folder.emplace(out_dir);
      scenario = as_requested(std::move(scenario), *options);
      run.out_dir = out_dir;
      run.bin_dir = std::filesystem::path(own_executable()).parent_path().string();
      run.rig_allowed = options->rig;
      run.bus = options->bus;
      spdlog::info("{}: {:.1f} s against the {} ({})", scenario.name, scenario.duration,
                   scenario.target == Target::rig      ? "rig"
                   : scenario.target == Target::inproc ? "emulator in this process"
                                                       : "emulator",
                   scenario.clock == Clock::lockstep ? "lockstep" : "real time");
      catch_interrupts();
      result = run_scenario(scenario, run);
    } catch (const FolderBusy&) {
      throw; // the folder and its files are the holder's
    } catch (const std::exception& error) {
      const std::exception_ptr cause = std::current_exception();
      result.error = error.what();
      result.started_at = started_at;
      if (!folder) {
        try {
          folder.emplace(out_dir);
        } catch (const std::exception&) {
          std::rethrow_exception(cause); // nowhere of its own to write: the cause alone
        }
      }
      const JunitSuite suite = start_error_suite(scenario.name, started_at, result.error);
      write_junit(out_dir + "/junit.xml", {suite});
      write_summary_json(out_dir + "/summary.json", scenario, result, suite, "error");
      throw;
    }
    const JunitSuite suite = junit_suite(scenario, result);
    write_junit(run.out_dir + "/junit.xml", {suite});
    write_summary_json(run.out_dir + "/summary.json", scenario, result, suite, result.verdict());
    write_html_report(run.out_dir, scenario, result);
    report_to_terminal(scenario, result, suite, run.out_dir);
    if (result.interrupted_by != 0) throw CLI::RuntimeError(exit_interrupted);
    if (result.output_failed) throw CLI::RuntimeError(exit_bad_input);
    if (!result.passed()) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
