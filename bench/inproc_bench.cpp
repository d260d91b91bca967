// Throughput of the inproc target on the paper's Fig. 7 scenario (10 s emulated): the rig, the controller node and
// the harness's recorder on one core, frames recorded to disk, checks evaluated; the HTML report is not part of it.
// The counter `x_real_time` is emulated seconds per wall second. A run that fails ends the program with exit 1:
// Google Benchmark itself exits 0 after SkipWithError, and a smoke test that cannot fail guards nothing.

#include "harness/io/output_folder.hpp"
#include "harness/run/run.hpp"
#include "harness/scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

using namespace pta;

bool a_run_failed = false;

void InprocPaperFig7(benchmark::State& state) {
  harness::Scenario scenario = harness::load_scenario(PTA_SOURCE_DIR "/scenarios/paper_fig7.yaml");
  scenario.target = harness::Target::inproc;
  harness::RunOptions options;
  options.out_dir = (std::filesystem::temp_directory_path() / "pta-inproc-bench").string();
  options.progress = false;
  const harness::OutputFolder folder(options.out_dir);
  double emulated = 0.0;
  for (auto _ : state) {
    const harness::RunResult result = harness::run_scenario(scenario, options);
    if (!result.passed()) {
      a_run_failed = true;
      state.SkipWithError("paper_fig7 failed inproc");
      break;
    }
    emulated += result.emulated;
  }
  state.counters["x_real_time"] = benchmark::Counter(emulated, benchmark::Counter::kIsRate);
}
BENCHMARK(InprocPaperFig7)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return a_run_failed ? 1 : 0;
}
