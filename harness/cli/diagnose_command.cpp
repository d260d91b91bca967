// pta-harness diagnose RECORDING --plant PLANT: what the model gets wrong in a recording of the rig, the cause, the
// extended plant file and the gain on held-out data (docs/diagnosis.md).

#include "diagnose/candidates.hpp"
#include "harness/cli/commands.hpp"
#include "harness/diagnosis/diagnosis_files.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace pta::harness {

void add_diagnose_command(CLI::App& app) {
  auto request = std::make_shared<DiagnoseRequest>();
  CLI::App* command = app.add_subcommand(
      "diagnose", "what the model gets wrong in a recording of the rig: the cause, the extended plant file, the gain");
  program::add_examples(
      *command, {"pta-harness run scenarios/diagnosis/excitation.yaml",
                 "pta-harness diagnose out/diagnosis_excitation/frames.log --plant scenarios/plants/pta200.yaml"});
  command
      ->add_option("recording", request->recording,
                   "CSV with t_s, v, z_m, p_rel_Pa (signals.csv; bare t, z, p_rel too) or a frame log (candump, "
                   "Vector ASC, PEAK TRC)")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--plant", request->plant, "the nominal plant file")->required()->check(CLI::ExistingFile);
  command->add_option("--out", request->out, "output folder")->capture_default_str();
  command->add_option("--interface", request->interface,
                      "of a frame log with several interfaces: the one whose Sensor and ValveCommand frames to read");
  command
      ->add_option("--candidates", request->fit.candidates,
                   "effects to try (default all): " + diagnose::candidate_list())
      ->delimiter(',');
  command->add_option("--segment", request->fit.segment_duration, "s of each multiple-shooting segment")
      ->capture_default_str()
      ->check(program::within(0.02, 10.0, "s"));
  command->add_flag("--cut-breakaways", request->fit.cut_breakaways,
                    "no segment spans a stick-slip breakaway of the measured travel: for friction with a breakaway");
  command->add_option("--threads", request->fit.threads, "candidates fitted at once")
      ->capture_default_str()
      ->check(program::within(1, 64, "threads"));
  command->callback([request] {
    const DiagnosisFiles files =
        diagnose_into_folder(*request, [](const std::string& line) { spdlog::info("{}", line); });
    const diagnose::Diagnosis& d = files.diagnosis;
    if (files.frame_log) std::printf("%s\n", describe(*files.frame_log).c_str());
    if (!d.gaps.empty()) std::printf("%s\n", describe_gaps(d.gaps).c_str());
    if (d.breakaways > 0) std::printf("%s\n", describe_breakaways(d).c_str());
    if (d.blocks.size() > 1) std::printf("%s\n", describe_blocks(d.blocks).c_str());
    std::printf("verdict: %s\n", std::string(diagnose::to_string(d.verdict)).c_str());
    for (const diagnose::Cause& c : d.causes)
      std::printf("cause: %s = %.6g +- %.2g %s (explains %.0f %% of the nominal misfit)\n", c.effect.c_str(), c.value,
                  c.uncertainty, unit_of(c.effect).c_str(), 100 * c.share);
    if (!d.remains.empty()) std::printf("unexplained: %s\n", d.remains.c_str());
    std::printf("noise floor (from the recording): z %.3g um, p_rel %.3g Pa; a model fits within %.3g floors\n",
                d.floor_z * 1e6, d.floor_p, request->fit.floor_multiple);
    if (!d.ambiguous.empty()) std::printf("cannot tell apart: %s\n", d.separation.c_str());
    if (!d.next_step.empty()) std::printf("next step: %s\n", d.next_step.c_str());
    std::printf("validation RMS z %.3g um -> %.3g um, p_rel %.3g Pa -> %.3g Pa; fit z %.2f %% -> %.2f %%\n",
                d.before.rms_z * 1e6, d.after.rms_z * 1e6, d.before.rms_p, d.after.rms_p, d.before.fit_z,
                d.after.fit_z);
    std::printf("report %s/report.html\n", request->out.c_str());
  });
}

} // namespace pta::harness
