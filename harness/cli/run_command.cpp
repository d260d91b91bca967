// pta-harness run SCENARIO: one scenario against the emulator or the rig, with its reports.

#include "common/exit_codes.hpp"
#include "harness/cli/commands.hpp"
#include "harness/io/interrupt.hpp"
#include "harness/io/output_folder.hpp"
#include "harness/run/run.hpp"
#include "harness/run/run_report.hpp"
#include "harness/run/scenario_run.hpp"
#include "harness/scenario/check_kinds.hpp"
#include "protocol/transport.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <optional>

namespace pta::harness {
namespace {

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
  const auto checks =
      std::count_if(result.checks.begin(), result.checks.end(), [](const CheckResult& c) { return !c.check.probe; });
  const auto skipped = std::count_if(suite.cases.begin(), suite.cases.end(),
                                     [](const JunitCase& c) { return c.status == CaseStatus::skipped; });
  if (skipped > 0) spdlog::warn("{}: {} testcases skipped: {}", scenario.name, skipped, result.stop_cause());
  std::string verdict = result.verdict();
  std::transform(verdict.begin(), verdict.end(), verdict.begin(), [](unsigned char c) { return std::toupper(c); });
  std::printf("%s: %s (%td checks, %.1f s emulated in %.1f s); report %s/report.html\n", scenario.name.c_str(),
              verdict.c_str(), checks, result.emulated, result.wall_seconds, out_dir.c_str());
}

} // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunRequest>();
  CLI::App* command = app.add_subcommand("run", "run a scenario: exit 0 when every check passes");
  program::add_examples(
      *command,
      {"pta-harness run scenarios/paper_fig7.yaml",
       "pta-harness run scenarios/paper_fig7.yaml --controller-build build/ci/bin/pta-controller-wrong-sign"});
  command->add_option("scenario", options->scenario, "scenario file (YAML)")->required()->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "output folder (default out/SCENARIO-NAME)");
  command->add_flag("--rig", options->rig, "allow a rig target: drive real hardware");
  command
      ->add_option("--controller-build", options->controller_build,
                   "the controller executable to accept or reject (overrides the scenario's)")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--controller", options->controller_file,
                   "controller file to run the scenario with (overrides the scenario's controller)")
      ->check(CLI::ExistingFile);
  command->add_option("--bus", options->bus,
                      "emulator target: run on this bus instead of the one the harness serves (" +
                          protocol::transport_syntax(true) + ")");
  command->add_flag("--inproc", options->inproc,
                    "run an emulator scenario in this process (lockstep, the project's controller): fast sweeps");
  command->add_flag("--without-faults", options->without_faults,
                    "run the scenario with its faults and hidden effects removed (emulator.effects, injections, "
                    "kill_controller_at): a scenario that still passes tests nothing");
  command->add_flag("--compress", options->compress, compress_help);
  command->callback([options] {
    options->bin_dir = std::filesystem::path(own_executable()).parent_path().string();
    catch_interrupts();
    const RunOutcome run = run_and_report(*options);
    report_to_terminal(run.scenario, run.result, run.suite, run.out_dir);
    if (run.result.interrupted_by != 0) throw CLI::RuntimeError(exit_interrupted);
    if (run.result.output_failed) throw CLI::RuntimeError(exit_bad_input);
    if (!run.result.passed()) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
