// Throughput of the inproc target on the paper's Fig. 7 scenario (10 s emulated): the rig, the controller node and
// the harness's recorder on one core, frames recorded to disk, checks evaluated; the HTML report is not part of it.
// The counter `x_real_time` is emulated seconds per wall second.

#include "harness/run.hpp"
#include "harness/scenario.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

using namespace pta;

void InprocPaperFig7(benchmark::State& state) {
  harness::Scenario scenario = harness::load_scenario(PTA_SOURCE_DIR "/scenarios/paper_fig7.yaml");
  scenario.target = harness::Target::inproc;
  harness::RunOptions options;
  options.out_dir = (std::filesystem::temp_directory_path() / "pta-inproc-bench").string();
  options.progress = false;
  double emulated = 0.0;
  for (auto _ : state) {
    const harness::RunResult result = harness::run_scenario(scenario, options);
    if (!result.passed()) state.SkipWithError("paper_fig7 failed inproc");
    emulated += result.emulated;
  }
  state.counters["x_real_time"] = benchmark::Counter(emulated, benchmark::Counter::kIsRate);
}
BENCHMARK(InprocPaperFig7)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace

BENCHMARK_MAIN();
