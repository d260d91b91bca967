// Controller step time: trajectory, feedforward with the inversion of F, feedback, valve inversion, anti-windup and
// safety, on the samples of a closed-loop Fig. 7 run of pta200 (so saturated and free steps both occur).

#include "controller/controller.hpp"
#include "model/file/plant_file.hpp"
#include "tests/support/closed_loop.hpp"
#include "tests/support/reference_moves.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace {

using namespace pta;

const model::Plant& reference_rig() {
  static const model::Plant plant = file::load_plant(PTA_SOURCE_DIR "/scenarios/plants/pta200.yaml");
  return plant;
}

const std::vector<test::ClosedLoopSample>& fig7_samples() {
  static const std::vector<test::ClosedLoopSample> trace = [] {
    const controller::Controller controller(reference_rig(), controller::ControllerSettings{});
    const model::PlantState start =
        controller::feedforward(reference_rig(), controller::Reference{0.018, 0.0, 0.0, 0.0}).x_d;
    return test::simulate_closed_loop(reference_rig(), controller, test::paper_fig7_plan(), start,
                                      test::paper_fig7_duration);
  }();
  return trace;
}

void ControllerStep(benchmark::State& state) {
  controller::ControllerSettings settings;
  settings.anti_windup.mode = static_cast<controller::AntiWindupMode>(state.range(0));
  const controller::Controller controller(reference_rig(), settings);
  const controller::MotionPlan plan = test::paper_fig7_plan();
  const auto& samples = fig7_samples();
  std::vector<double> nanoseconds;
  nanoseconds.reserve(1 << 20);
  controller::ControllerState controller_state;
  size_t k = 0;
  for (auto _ : state) {
    const test::ClosedLoopSample& s = samples[k];
    const auto begin = std::chrono::steady_clock::now();
    const controller::ControllerOutput out =
        controller.step(controller_state, s.t, plan, {s.state.z, s.state.p_rel, true}, false);
    benchmark::DoNotOptimize(out);
    const auto end = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(end - begin).count();
    state.SetIterationTime(elapsed);
    if (nanoseconds.size() < nanoseconds.capacity()) nanoseconds.push_back(elapsed * 1e9);
    if (++k == samples.size()) {
      k = 0;
      controller_state = {};
    }
  }
  std::sort(nanoseconds.begin(), nanoseconds.end());
  const auto percentile = [&](double q) { return nanoseconds[static_cast<size_t>(q * (nanoseconds.size() - 1))]; };
  state.counters["p50_ns"] = percentile(0.5);
  state.counters["p99_ns"] = percentile(0.99);
  state.counters["max_ns"] = nanoseconds.back();
}
BENCHMARK(ControllerStep)
    ->ArgName("anti_windup")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kNanosecond);

} // namespace

BENCHMARK_MAIN();
