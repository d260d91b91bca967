// Plant speed: one derivative evaluation, and 10 s of rig time under the Fig. 7 feedforward valve profile at 1 kHz
// with the RK4 step that keeps |dz| under 1 um against Dormand-Prince at tight tolerances.

#include "model/file/plant_file.hpp"
#include "model/integrate.hpp"
#include "tests/support/reference_moves.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace pta;

constexpr double control_period = 1e-3; // s

const model::Plant& reference_rig() {
  static const model::Plant plant = file::load_plant(PTA_SOURCE_DIR "/scenarios/plants/pta200.yaml");
  return plant;
}

const std::vector<double>& fig7_valve() {
  static const std::vector<double> valve = [] {
    const harness::ValveProfile profile = test::feedforward_valve_profile(reference_rig(), test::paper_fig7_plan(),
                                                                          control_period, test::paper_fig7_duration);
    std::vector<double> v;
    for (int k = 0; k < std::lround(test::paper_fig7_duration / control_period); ++k)
      v.push_back(profile.at(k * control_period));
    return v;
  }();
  return valve;
}

model::PlantState fig7_start() { return reference_rig().rest_state(1.8e4); }

template <class Integrator>
std::vector<double> fig7_travel(const Integrator& integrator) {
  std::vector<double> z;
  model::PlantState x = fig7_start();
  for (const double v : fig7_valve()) {
    x = integrator.advance(reference_rig(), x, v, control_period);
    z.push_back(x.z);
  }
  return z;
}

/// Fewest RK4 sub-steps per 1 ms period with max |z - z_reference| under 1 um, and that error in m.
std::pair<int, double> substeps_for_one_micron() {
  static const std::vector<double> reference = fig7_travel(model::DormandPrince{1e-12, 1e-12});
  for (int substeps = 1;; substeps *= 2) {
    const std::vector<double> z = fig7_travel(model::Rk4{substeps});
    double worst = 0.0;
    for (size_t k = 0; k < z.size(); ++k) worst = std::max(worst, std::abs(z[k] - reference[k]));
    if (worst < 1e-6 || substeps >= 64) return {substeps, worst};
  }
}

void PlantDerivative(benchmark::State& state) {
  const model::Plant& plant = reference_rig();
  model::PlantState x{0.022, 0.003, 3.1e4};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(plant.derivative_at_valve(x, 0.37));
  }
}
BENCHMARK(PlantDerivative);

void Fig7TenSecondsAtOneKilohertz(benchmark::State& state) {
  const auto [substeps, error] = substeps_for_one_micron();
  const model::Rk4 rk4{substeps};
  const std::vector<double>& valve = fig7_valve();
  const model::Plant& plant = reference_rig();
  for (auto _ : state) {
    model::PlantState x = fig7_start();
    for (const double v : valve) x = rk4.advance(plant, x, v, control_period);
    benchmark::DoNotOptimize(x);
  }
  state.counters["substeps"] = substeps;
  state.counters["max_dz_um"] = error * 1e6;
  state.counters["simulated_s_per_wall_s"] = benchmark::Counter(
      test::paper_fig7_duration * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(Fig7TenSecondsAtOneKilohertz)->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
