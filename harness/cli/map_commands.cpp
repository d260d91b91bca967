// pta-harness sample-map and fit-maps: grids of F and V, and the least-squares fit of eq (1) to them.

#include "common/file_output.hpp"
#include "common/text_digits.hpp"
#include "harness/cli/commands.hpp"
#include "harness/io/csv.hpp"
#include "model/file/plant_file.hpp"
#include "model/maps/map_fit.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace pta::harness {
namespace {

/// "MIN,MAX,COUNT" on the command line.
struct Axis {
  double min = 0.0, max = 0.0;
  int count = 0;
  [[nodiscard]] double at(int k) const { return count == 1 ? min : min + (max - min) * k / (count - 1); }
};

Axis parse_axis(const std::string& text, const std::string& option) {
  Axis axis;
  char comma1 = 0, comma2 = 0;
  std::istringstream in(text);
  if (!(in >> axis.min >> comma1 >> axis.max >> comma2 >> axis.count) || comma1 != ',' || comma2 != ',' ||
      !(in >> std::ws).eof() || axis.count < 1 || axis.max < axis.min)
    throw std::runtime_error(option + " '" + text + "': expected MIN,MAX,COUNT with MIN <= MAX and COUNT >= 1");
  return axis;
}

std::pair<int, int> parse_degrees(const std::string& text, const std::string& option) {
  int z = -1, p = -1;
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> z >> comma >> p) || comma != ',' || !(in >> std::ws).eof() || z < 0 || p < 0)
    throw std::runtime_error(option + " '" + text + "': expected DEGREE_Z,DEGREE_P, both whole numbers >= 0");
  return {z, p};
}

struct SampleOptions {
  std::string plant, z_axis, p_axis, out;
};

void sample(const SampleOptions& options) {
  const model::Plant plant = file::load_plant(options.plant);
  const Axis z = parse_axis(options.z_axis, "--z"), p = parse_axis(options.p_axis, "--p");
  std::ostringstream file;
  std::ostream& out = options.out.empty() ? std::cout : file;
  // The header is the first line, where csv readers and pandas look for it; where the grid came from goes to the log.
  spdlog::info("sampled from {} by pta-harness sample-map --z {} --p {}", options.plant, options.z_axis,
               options.p_axis);
  out << "z_m,p_rel_Pa,F_N,V_m3\n";
  int outside = 0;
  for (int i = 0; i < z.count; ++i)
    for (int j = 0; j < p.count; ++j) {
      const model::ChamberSample s = plant.maps().evaluate(z.at(i), p.at(j));
      outside += s.force.in_range ? 0 : 1;
      out << common::exact_text(z.at(i)) << ',' << common::exact_text(p.at(j)) << ','
          << common::exact_text(s.force.value) << ',' << common::exact_text(s.volume.value) << '\n';
    }
  if (!options.out.empty()) common::write_file(options.out, file.str());
  if (outside > 0) spdlog::warn("{} of {} grid points lie outside the maps' range", outside, z.count * p.count);
}

struct FitOptions {
  std::string grid, out;
  std::string force_degrees = "4,2", volume_degrees = "2,1";
  std::vector<std::string> regions;
  int split = 3;
};

model::MapRange parse_region(const std::string& text) {
  model::MapRange r;
  char c1 = 0, c2 = 0, c3 = 0;
  std::istringstream in(text);
  if (!(in >> r.z_min >> c1 >> r.z_max >> c2 >> r.p_min >> c3 >> r.p_max) || c1 != ',' || c2 != ',' || c3 != ',' ||
      !(in >> std::ws).eof() || r.z_max < r.z_min || r.p_max < r.p_min)
    throw std::runtime_error("--region '" + text + "': expected Z_MIN,Z_MAX,P_MIN,P_MAX (m, Pa)");
  return r;
}

std::string describe_region(const model::MapRange& r) {
  return fmt::format("z [{:.4f}, {:.4f}] m x p_rel [{:.0f}, {:.0f}] Pa", r.z_min, r.z_max, r.p_min, r.p_max);
}

void fit(const FitOptions& options) {
  const CsvTable table = read_csv(options.grid);
  const std::vector<double> z = table.quantity("z", "m"), p = table.quantity("p_rel", "Pa"),
                            force = table.quantity("F", "N"), volume = table.quantity("V", "m3");
  std::vector<model::MapPoint> grid;
  for (size_t k = 0; k < z.size(); ++k) grid.push_back({z[k], p[k], force[k], volume[k]});
  // Bounds of physical sense (docs/plant-file.md): one value of 1e300 was fitted to "residual RMS inf".
  const auto check = [&](size_t row, const char* column, double value, double lo, double hi, const char* unit) {
    if (!(value >= lo && value <= hi))
      throw std::runtime_error(fmt::format("{}: data row {}: {} = {} {} lies outside [{}, {}] {}", options.grid,
                                           row + 1, column, value, unit, lo, hi, unit));
  };
  for (size_t k = 0; k < grid.size(); ++k) {
    check(k, "z", grid[k].z, -1.0, 1.0, "m");
    check(k, "p_rel", grid[k].p_rel, -1e5, 1e8, "Pa");
    check(k, "F", grid[k].force, -1e7, 1e7, "N");
    check(k, "V", grid[k].volume, 0.0, 10.0, "m^3");
  }
  const auto [fz, fp] = parse_degrees(options.force_degrees, "--force-degrees");
  const auto [vz, vp] = parse_degrees(options.volume_degrees, "--volume-degrees");
  std::vector<model::MapRange> regions;
  for (const std::string& text : options.regions) regions.push_back(parse_region(text));

  std::string header = fmt::format("# Written by: pta-harness fit-maps {} --force-degrees {} --volume-degrees {}\n",
                                   options.grid, options.force_degrees, options.volume_degrees);
  model::PolynomialSurface surfaces[2]; // force, volume
  for (const bool volume : {false, true}) {
    const char* name = volume ? "volume" : "force";
    model::SurfaceFit result;
    try {
      result = model::fit_surface(grid, volume ? vz : fz, volume ? vp : fp, volume);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(options.grid + ": " + name + ": " + e.what());
    }
    for (const std::string& warning : result.warnings) spdlog::warn("{}: {}: {}", options.grid, name, warning);
    const double scale = volume ? 1e6 : 1.0; // report volume in ml
    const char* shown = volume ? "ml" : "N";
    header += fmt::format("# {}: residual RMS {:.4g} {} ({:.3f} % of full scale {:.5g} {}), condition number {:.4g}\n",
                          name, result.residual_rms * scale, shown, 100.0 * result.residual_rms / result.full_scale,
                          result.full_scale * scale, shown, result.condition_number);
    std::vector<model::MapRange> all = model::split_range(result.surface.range, options.split, options.split);
    all.insert(all.end(), regions.begin(), regions.end());
    header += fmt::format("# {} error per region (max |fit - data|):\n", name);
    for (const model::RegionError& e : model::region_errors(grid, result, volume, all))
      header += fmt::format("#   {}: {:.4g} {} = {:.2f} % of full scale ({} points)\n", describe_region(e.region),
                            e.max_abs * scale, shown, e.max_percent_of_full_scale, e.points);
    surfaces[volume ? 1 : 0] = result.surface;
  }
  const std::string body = file::polynomial_maps_text(surfaces[0], surfaces[1]);
  // The fit's quality for the terminal, unless the YAML on stdout, which carries it, is shown there already.
  if (!options.out.empty() || ::isatty(STDOUT_FILENO) == 0) std::cerr << header;
  if (options.out.empty()) {
    std::cout << header << body;
    return;
  }
  common::write_file(options.out, header + body);
}

} // namespace

void add_map_commands(CLI::App& app) {
  auto sample_options = std::make_shared<SampleOptions>();
  CLI::App* sample_command = app.add_subcommand("sample-map", "sample a plant's force and volume maps on a grid");
  program::add_examples(
      *sample_command,
      {"pta-harness sample-map scenarios/plants/pta200.yaml --z 0.012,0.05,20 --p 15000,80000,20 --out grid.csv"});
  sample_command->add_option("plant", sample_options->plant, "plant file (YAML)")->required()->check(CLI::ExistingFile);
  sample_command->add_option("--z", sample_options->z_axis, "travel axis MIN,MAX,COUNT in m")->required();
  sample_command->add_option("--p", sample_options->p_axis, "relative pressure axis MIN,MAX,COUNT in Pa")->required();
  sample_command->add_option("--out", sample_options->out, "CSV of z_m, p_rel_Pa, F_N, V_m3 (default stdout)");
  sample_command->callback([sample_options] { sample(*sample_options); });

  auto fit_options = std::make_shared<FitOptions>();
  CLI::App* fit_command =
      app.add_subcommand("fit-maps", "fit the polynomial maps of eq (1) to a grid of z, p_rel, F, V");
  program::add_examples(*fit_command, {"pta-harness fit-maps scenarios/grids/pta200-operating.csv --force-degrees 4,2 "
                                       "--volume-degrees 2,1 --out maps.yaml"});
  fit_command
      ->add_option("grid", fit_options->grid,
                   "CSV with columns z_m, p_rel_Pa, F_N, V_m3 (as sample-map writes them; bare z, p_rel, F, V "
                   "too)")
      ->required()
      ->check(CLI::ExistingFile);
  fit_command->add_option("--force-degrees", fit_options->force_degrees, "degrees in z and p of F (paper: 4,2)");
  fit_command->add_option("--volume-degrees", fit_options->volume_degrees, "degrees in z and p of V (paper: 2,1)");
  fit_command->add_option("--region", fit_options->regions,
                          "extra region Z_MIN,Z_MAX,P_MIN,P_MAX (m, Pa) to report the fit error on; repeatable");
  fit_command->add_option("--split", fit_options->split, "report errors on an N x N split of the data range")
      ->check(program::within(1, 10, ""));
  fit_command->add_option("--out", fit_options->out, "YAML with the maps block of a plant file (default stdout)");
  fit_command->callback([fit_options] { fit(*fit_options); });
}

} // namespace pta::harness
