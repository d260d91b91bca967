// pta-harness compensate SCENARIO: run, diagnose, compensate, run again, and the gain (docs/compensation.md).

#include "common/exit_codes.hpp"
#include "diagnose/candidates.hpp"
#include "harness/cli/commands.hpp"
#include "harness/compensate/compensation_loop.hpp"
#include "harness/diagnosis/diagnosis_files.hpp"
#include "harness/io/interrupt.hpp"
#include "harness/run/run.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

namespace pta::harness {

void add_compensate_command(CLI::App& app) {
  auto request = std::make_shared<CompensateRequest>();
  CLI::App* command = app.add_subcommand(
      "compensate", "run a scenario, diagnose its recording, run it again compensating what the diagnosis found, and "
                    "show the gain: exit 1 when compensation made tracking worse");
  program::add_examples(*command, {"pta-harness compensate scenarios/compensation/load_mass.yaml --inproc"});
  command->add_option("scenario", request->scenario, "scenario file (YAML)")->required()->check(CLI::ExistingFile);
  command->add_option("--out", request->out, "output folder (default out/compensate-SCENARIO-NAME)");
  command->add_flag("--inproc", request->inproc, "both runs in this process (lockstep, the project's controller)");
  command->add_flag("--rig", request->rig, "allow a rig target: drive real hardware");
  command->add_flag("--compress", request->compress, compress_help);
  command
      ->add_option("--candidates", request->candidates,
                   "effects the diagnosis tries (default all): " + diagnose::candidate_list())
      ->delimiter(',');
  command->add_flag("--cut-breakaways", request->cut_breakaways,
                    "the diagnosis cuts stick-slip breakaways out of its segments (pta-harness diagnose)");
  command->add_flag("--reverse", request->reverse,
                    "compensate each diagnosed value's departure from nominal reversed: the wrong sign, which the "
                    "loop's check must fail");
  command->callback([request] {
    request->bin_dir = std::filesystem::path(own_executable()).parent_path().string();
    catch_interrupts();
    const CompensateOutcome o = [&] {
      try {
        return compensate(*request);
      } catch (const std::exception&) {
        if (interrupt_signal() == 0) throw;
        spdlog::error("compensate: interrupted; the runs so far are in their folders");
        throw CLI::RuntimeError(exit_interrupted);
      }
    }();
    std::printf("diagnosis: %s\n", std::string(diagnose::to_string(o.verdict)).c_str());
    for (const auto& [effect, value] : o.choice.compensated)
      std::printf("compensated: %s = %.6g %s\n", effect.c_str(), value, unit_of(effect).c_str());
    for (const auto& [effect, why] : o.choice.refused) std::printf("refused: %s: %s\n", effect.c_str(), why.c_str());
    for (const std::string& row : gain_rows(o)) std::printf("%s\n", row.c_str());
    std::printf("%s: %s; report %s/report.html\n", o.scenario.name.c_str(), o.message.c_str(), o.out_dir.c_str());
    for (const JunitCase& c : o.suite.cases)
      if (c.status == CaseStatus::failed) std::printf("FAILED: %s: %s\n", c.name.c_str(), c.message.c_str());
    if (!o.all_passed()) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
