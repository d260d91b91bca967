// pta-harness simulate PLANT --valve CSV: open-loop response to a valve profile.

#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "harness/cli/commands.hpp"
#include "harness/io/csv.hpp"
#include "harness/simulate/open_loop.hpp"
#include "model/file/plant_file.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sstream>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <utility>

namespace pta::harness {
namespace {

struct SimulateOptions {
  SimulateRequest request;
  std::string out;
};

void write_samples(std::ostream& out, const std::vector<OpenLoopSample>& samples) {
  const auto row = [&out](const auto& field) {
    const char* separator = "";
    for (const OpenLoopColumn& column : open_loop_columns) out << std::exchange(separator, ",") << field(column);
    out << '\n';
  };
  row([](const OpenLoopColumn& column) { return column.name; });
  for (const OpenLoopSample& s : samples)
    row([&s](const OpenLoopColumn& column) { return common::exact_text(column.value(s)); });
}

void print_summary(std::FILE* out, const std::vector<OpenLoopSample>& samples) {
  std::fprintf(out, "%8s %6s %10s %10s %12s %12s %9s\n", "t [s]", "v", "z [mm]", "p_rel [bar]", "mdot [g/s]", "F [N]",
               "V [ml]");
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
  const std::vector<OpenLoopSample> samples = simulate_valve_file(options.request);
  if (options.out.empty() || options.out == "-") {
    write_samples(std::cout, samples);
    print_summary(stderr, samples);
    return;
  }
  std::ostringstream out;
  write_samples(out, samples);
  common::write_file(options.out, out.str());
  print_summary(stdout, samples);
  std::printf("samples written to %s\n", options.out.c_str());
}

} // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* command = app.add_subcommand("simulate", "open-loop simulation of a plant driven by a valve profile");
  program::add_examples(
      *command, {"pta-harness simulate scenarios/plants/pta200.yaml --valve scenarios/valve/step.csv --out step.csv"});
  command->add_option("plant", options->request.plant, "plant file (YAML)")->required()->check(CLI::ExistingFile);
  command
      ->add_option("--valve", options->request.valve,
                   "valve profile CSV with columns t_s (or t) and v (-1..1), held "
                   "from each row to the next")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--out", options->out,
                      "CSV of t_s, v, z_m, z_dot_m_per_s, p_rel_Pa, mdot_kg_per_s, F_N, V_m3; "
                      "'-' or none: stdout");
  command->add_option("--period", options->request.period, "sample and valve period in s")
      ->check(program::within(1e-6, 1.0, "s"));
  // --duration and --initial-pressure: their ranges depend on the period and the plant (harness/simulate/open_loop).
  command->add_option("--duration", options->request.duration,
                      "simulated time in s (default: the profile's last time)");
  command->add_option("--initial-pressure", options->request.initial_pressure,
                      "relative pressure in Pa at the start; the mass starts at rest there (default: the lowest "
                      "pressure of the plant's maps, where they begin to hold)");
  command->add_option("--substeps", options->request.substeps, "RK4 sub-steps per period; 0: adaptive Dormand-Prince")
      ->check(program::within(0, 1000, ""));
  command->callback([options] { run(*options); });
}

} // namespace pta::harness
