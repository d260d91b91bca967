// pta-harness simulate PLANT --valve CSV: open-loop response to a valve profile.

#include "harness/commands.hpp"
#include "harness/csv.hpp"
#include "harness/open_loop.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/text_digits.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

namespace pta::harness {
namespace {

struct SimulateOptions {
  std::string plant;
  std::string valve;
  std::string out;
  double period = 1e-3;
  double duration = 0.0;
  std::optional<double> initial_pressure; ///< Pa relative; none: the lowest pressure of the plant's maps
  int substeps = 1;
};

constexpr double max_samples = 1e7; ///< beyond, the samples alone would take gigabytes

void write_samples(std::ostream& out, const std::vector<OpenLoopSample>& samples) {
  out << "t_s,v,z_m,z_dot_m_per_s,p_rel_Pa,mdot_kg_per_s,F_N,V_m3\n";
  for (const OpenLoopSample& s : samples) {
    for (const double value : {s.t, s.valve, s.state.z, s.state.z_dot, s.state.p_rel, s.outputs.mass_flow})
      out << protocol::exact_text(value) << ',';
    out << protocol::exact_text(s.outputs.force) << ',' << protocol::exact_text(s.outputs.volume) << '\n';
  }
}

void print_summary(std::FILE* out, const std::vector<OpenLoopSample>& samples) {
  std::fprintf(out, "%8s %6s %10s %10s %12s %12s %9s\n", "t [s]", "v", "z [mm]", "p_rel [bar]", "mdot [g/s]",
               "F [N]", "V [ml]");
  const size_t stride = std::max<size_t>(1, (samples.size() - 1) / 10);
  for (size_t k = 0; k < samples.size(); k += stride) {
    const OpenLoopSample& s = samples[k];
    std::fprintf(out, "%8.3f %6.2f %10.3f %10.4f %12.4f %12.1f %9.2f\n", s.t, s.valve, s.state.z * 1e3,
                 s.state.p_rel * 1e-5, s.outputs.mass_flow * 1e3, s.outputs.force, s.outputs.volume * 1e6);
  }
  size_t outside = 0;
  for (const OpenLoopSample& s : samples) outside += s.outputs.maps_in_range ? 0 : 1;
  std::fprintf(out, "%zu of %zu samples lie outside the maps' data range\n", outside, samples.size());
}

void run(const SimulateOptions& options) {
  const model::Plant plant = file::load_plant(options.plant);
  const CsvTable table = read_csv(options.valve);
  const std::vector<double> t = table.quantity("t", "s"), v = table.quantity("v", "");
  std::unique_ptr<ValveProfile> profile;
  try {
    profile = std::make_unique<ValveProfile>(t, v);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(options.valve + ": " + e.what());
  }
  const OpenLoopSettings settings{options.period, options.duration > 0.0 ? options.duration : profile->end_time(),
                                  options.substeps};
  const double ambient = plant.gas().ambient_pressure, supply = plant.valve().supply_pressure;
  const double initial_pressure = options.initial_pressure.value_or(plant.map_range().p_min);
  if (!(initial_pressure > -ambient && initial_pressure <= supply - ambient))
    throw std::invalid_argument(fmt::format("--initial-pressure {} Pa: must lie in (-{}, {}] Pa, above vacuum and at "
                                            "most the supply (relative to ambient {} Pa)",
                                            initial_pressure, ambient, supply - ambient, ambient));
  if (!(settings.duration / settings.period <= max_samples))
    throw std::invalid_argument(
        options.duration > 0.0
            ? fmt::format("--duration {} s at --period {} s: more than {} samples", settings.duration,
                          settings.period, max_samples)
            : fmt::format("{}: the profile ends at t = {} s, more than {} samples at --period {} s", options.valve,
                          settings.duration, max_samples, settings.period));
  const model::PlantState initial = plant.rest_state(initial_pressure);
  const model::PlantOutputs at_rest = plant.outputs(initial, 0.0);
  if (!(at_rest.volume > 0.0) || !std::isfinite(initial.z))
    throw std::invalid_argument(fmt::format("--initial-pressure {} Pa: the plant's maps give no rest there (z = {} m, "
                                            "volume = {} m^3)", initial_pressure, initial.z, at_rest.volume));
  const std::vector<OpenLoopSample> samples = simulate_open_loop(plant, *profile, initial, settings);
  for (const OpenLoopSample& s : samples)
    if (!std::isfinite(s.state.z) || !std::isfinite(s.state.z_dot) || !std::isfinite(s.state.p_rel))
      throw std::runtime_error(fmt::format("{}: the simulation is not finite from t = {} s (z = {} m, p_rel = {} Pa): "
                                           "check the plant's values", options.plant, s.t, s.state.z, s.state.p_rel));
  if (options.out.empty() || options.out == "-") {
    write_samples(std::cout, samples);
    print_summary(stderr, samples);
    return;
  }
  std::ofstream out(options.out);
  if (!out) throw std::runtime_error(options.out + ": cannot be written");
  write_samples(out, samples);
  print_summary(stdout, samples);
  std::printf("samples written to %s\n", options.out.c_str());
}

} // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app.add_subcommand("simulate", "open-loop simulation of a plant driven by a valve profile");
  command->add_option("plant", options->plant, "plant file (YAML)")->required()->check(CLI::ExistingFile);
  command->add_option("--valve", options->valve, "valve profile CSV with columns t_s (or t) and v (-1..1), held "
                                                 "from each row to the next")->required()->check(CLI::ExistingFile);
  command->add_option("--out", options->out, "CSV of t_s, v, z_m, z_dot_m_per_s, p_rel_Pa, mdot_kg_per_s, F_N, V_m3; "
                                             "'-' or none: stdout");
  command->add_option("--period", options->period, "sample and valve period in s")->check(CLI::PositiveNumber);
  command->add_option("--duration", options->duration, "simulated time in s (default: the profile's last time)");
  command->add_option("--initial-pressure", options->initial_pressure,
                      "relative pressure in Pa at the start; the mass starts at rest there (default: the lowest "
                      "pressure of the plant's maps, where they begin to hold)");
  command->add_option("--substeps", options->substeps, "RK4 sub-steps per period; 0: adaptive Dormand-Prince")
      ->check(CLI::NonNegativeNumber);
  command->callback([options] { run(*options); });
}

} // namespace pta::harness
