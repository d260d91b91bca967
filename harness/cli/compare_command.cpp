// pta-harness compare A B: two runs, two nightlies, or two controller builds on one scenario (docs/compare.md).

#include "common/exit_codes.hpp"
#include "harness/cli/commands.hpp"
#include "harness/compare/compare.hpp"
#include "harness/io/interrupt.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

void report_to_terminal(const Comparison& comparison, const std::string& out) {
  size_t worse = 0, cases = 0;
  for (const ScenarioComparison& s : comparison.scenarios) {
    std::printf("%s: frames %s\n", s.name.c_str(), s.frames_note.c_str());
    if (s.frames) std::printf("  A %s\n  B %s\n", s.frames->a.c_str(), s.frames->b.c_str());
    for (const CaseComparison& c : s.cases) {
      ++cases;
      worse += c.worse ? 1 : 0;
      if (c.verdict == "unchanged") continue;
      const std::string values = c.value_a || c.value_b ? ": " + values_text(c) : "";
      std::printf("  %s %s%s: %s\n", c.worse ? "WORSE" : "     ", c.name.c_str(), values.c_str(), c.verdict.c_str());
    }
  }
  std::printf("compare: %s: %zu of %zu testcases worse in B (tolerance %.3g %% of each limit); report %s/report.html\n",
              worse > 0 ? "WORSE" : "NOT WORSE", worse, cases, 100.0 * comparison.tolerance, out.c_str());
}

} // namespace

void add_compare_command(CLI::App& app) {
  auto options = std::make_shared<CompareRequest>();
  CLI::App* command = app.add_subcommand(
      "compare", "compare two runs, two nightlies or two controller builds: exit 1 when a check got worse in B");
  program::add_examples(*command, {"pta-harness compare out/nightly-monday out/nightly-tuesday --tolerance 0.05",
                                   "pta-harness compare build/ci/bin/pta-controller "
                                   "build/ci/bin/pta-controller-wrong-sign --scenario scenarios/paper_fig7.yaml"});
  command
      ->add_option("a", options->a,
                   "run folder, nightly folder, or controller build (with --scenario): A, the "
                   "reference")
      ->required()
      ->check(CLI::ExistingPath);
  command->add_option("b", options->b, "the same kind as A: B, the one judged against it")
      ->required()
      ->check(CLI::ExistingPath);
  command
      ->add_option("--scenario", options->scenario,
                   "scenario file to run on each of two controller builds A and B (into OUT/a and OUT/b)")
      ->check(CLI::ExistingFile);
  command
      ->add_option("--tolerance", options->tolerance,
                   "fraction of a check's limit (its width for a range) that B's value may move toward it before "
                   "the check counts as worse")
      ->capture_default_str()
      ->check(program::within(0.0, 1e3, "(a fraction of the limit)"));
  command->add_option("--out", options->out, "output folder: report.html, junit.xml, summary.json")
      ->capture_default_str();
  command->callback([options] {
    options->bin_dir = fs::path(own_executable()).parent_path().string();
    catch_interrupts();
    const CompareOutcome outcome = compare_into_folder(*options);
    if (outcome.interrupted) throw CLI::RuntimeError(exit_interrupted);
    report_to_terminal(outcome.comparison, options->out);
    if (outcome.comparison.worse()) throw CLI::RuntimeError(exit_check_failed);
  });
}

} // namespace pta::harness
