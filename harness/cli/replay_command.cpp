// pta-harness replay FRAMES.log: the options and the exit code around replay_into_folder
// (harness/log_replay/replay_run.hpp).

#include "common/exit_codes.hpp"
#include "harness/cli/commands.hpp"
#include "harness/log_replay/replay_run.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace pta::harness {

void add_replay_command(CLI::App& app) {
  auto options = std::make_shared<ReplayRequest>();
  CLI::App* command = app.add_subcommand(
      "replay", "feed a recorded rig log (frames.log) to a controller build in lockstep and compare its valve "
                "commands with the recorded ones: exit 0 when none differ");
  program::add_examples(
      *command, {"pta-harness run scenarios/paper_fig7.yaml", "pta-harness replay out/paper_fig7/frames.log --inproc"});
  command->add_option("log", options->log, "candump log of the rig's bus (a run's frames.log)")
      ->required()
      ->check(CLI::ExistingFile);
  command
      ->add_option("--controller-build", options->controller_build,
                   "the controller executable to replay (default: pta-controller beside pta-harness)")
      ->check(CLI::ExistingFile);
  command->add_flag("--inproc", options->inproc, "replay to the project's controller in this process");
  command
      ->add_option("--controller", options->controller,
                   "controller file (default: the one of the run whose summary.json is beside the log)")
      ->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "output folder (default: replay/ beside the log)");
  command->add_option("--tolerance", options->tolerance, "largest difference of spool position that is no difference")
      ->capture_default_str()
      ->check(program::within(0.0, 2.0, "(spool position, -1 to 1)"));
  command->callback([options] {
    options->bin_dir = std::filesystem::path(own_executable()).parent_path().string();
    const ReplayOutcome outcome = replay_into_folder(*options);
    std::printf("replay: %s; report %s/report.html\n", outcome.verdict.c_str(), outcome.out_dir.c_str());
    if (outcome.stopped) throw CLI::RuntimeError(exit_bad_input);
    if (outcome.differs) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
