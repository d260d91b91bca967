#include "model/file/plant_file.hpp"

#include "model/maps/geometry_map.hpp"
#include "model/maps/polynomial_map.hpp"
#include "model/quantities.hpp"

#include <fmt/format.h>

#include <array>
#include <string_view>
#include <tuple>
#include <utility>

namespace pta::file {
namespace {

model::PolynomialSurface read_surface(YamlMap& map) {
  model::PolynomialSurface surface;
  const std::vector<std::vector<double>> rows = map.matrix("coefficients");
  if (rows.empty() || rows.front().empty()) map.fail("coefficients", "must have at least one row and column");
  for (const auto& row : rows)
    if (row.size() != rows.front().size()) map.fail("coefficients", "every row (power of z) needs the same length");
  surface.degree_z = static_cast<int>(rows.size()) - 1;
  surface.degree_p = static_cast<int>(rows.front().size()) - 1;
  if (surface.degree_z > model::max_polynomial_degree || surface.degree_p > model::max_polynomial_degree)
    map.fail("coefficients", "degrees above " + std::to_string(model::max_polynomial_degree) + " are not accepted");
  for (const auto& row : rows) surface.coefficients.insert(surface.coefficients.end(), row.begin(), row.end());
  std::tie(surface.range.z_min, surface.range.z_max) = map.interval("z_range");
  std::tie(surface.range.p_min, surface.range.p_max) = map.interval("p_rel_range");
  map.finish();
  return surface;
}

/// Checks a polynomial surface on a fine grid of its range: the value must keep its sign rule there.
void require_on_range(YamlMap& maps, const std::string& key, const model::PolynomialSurface& surface,
                      bool strictly_positive) {
  constexpr int steps = 64;
  const model::MapRange& r = surface.range;
  for (int i = 0; i <= steps; ++i)
    for (int j = 0; j <= steps; ++j) {
      const double z = r.z_min + (r.z_max - r.z_min) * i / steps;
      const double p = r.p_min + (r.p_max - r.p_min) * j / steps;
      const double value = surface.evaluate(z, p).value;
      if (strictly_positive ? !(value > 0.0) : value < 0.0)
        maps.fail(key, std::string(strictly_positive ? "volume must be positive" : "force must not be negative") +
                           " inside its range (" + show_number(value) + " at z = " + show_number(z) +
                           " m, p_rel = " + show_number(p) + " Pa)");
    }
}

std::shared_ptr<const model::ChamberMaps> read_polynomial_maps(YamlMap& maps) {
  YamlMap force_map = maps.map("force");
  model::PolynomialSurface force = read_surface(force_map);
  YamlMap volume_map = maps.map("volume");
  model::PolynomialSurface volume = read_surface(volume_map);
  require_on_range(maps, "force", force, false);
  require_on_range(maps, "volume", volume, true);
  maps.finish();
  return std::make_shared<model::PolynomialMaps>(std::move(force), std::move(volume));
}

std::shared_ptr<const model::ChamberMaps> read_geometry_maps(YamlMap& maps) {
  model::ChamberGeometry geometry;
  geometry.width = maps.positive("width");
  geometry.length = maps.positive("length");
  geometry.chambers = maps.integer("chambers", 1);
  if (geometry.chambers < 1) maps.fail("chambers", "must be at least 1");
  geometry.strain = maps.not_negative("strain");
  geometry.dead_volume = maps.positive("dead_volume");
  geometry.max_pressure = maps.positive("max_pressure");
  maps.finish();
  return std::make_shared<model::GeometryMap>(geometry);
}

/// Each `maps.kind` with its reader: a fitted polynomial pair, or maps from the chamber's geometry.
constexpr std::array<std::pair<std::string_view, std::shared_ptr<const model::ChamberMaps> (*)(YamlMap&)>, 2>
    maps_readers{{{"polynomial", read_polynomial_maps}, {"geometry", read_geometry_maps}}};

std::shared_ptr<const model::ChamberMaps> read_maps(YamlMap& maps) {
  const std::string kind = maps.text("kind");
  for (const auto& [name, read] : maps_readers)
    if (name == kind) return read(maps);
  maps.fail("kind", "must be polynomial or geometry (got '" + kind + "')");
}

/// A plant file quantity (model/quantities.hpp) from its section: "load.mass" is `mass` of `load`, required.
double read(YamlMap& section, const model::Quantity& q) {
  return section.within(std::string(q.name.substr(q.name.find('.') + 1)), q.lowest, q.highest);
}
/// The same where the key may be left out: its nominal value then.
double read_optional(YamlMap& section, const model::Quantity& q) {
  return section.within(std::string(q.name.substr(q.name.find('.') + 1)), q.lowest, q.highest, q.nominal);
}

model::Load read_load(YamlMap& map) {
  model::Load load;
  // Bounds of physical sense: a mass of 1e308 kg ran and wrote NaN.
  load.mass = read(map, model::quantity("load.mass"));
  load.stiffness = read(map, model::quantity("load.stiffness"));
  load.damping = read(map, model::quantity("load.damping"));
  map.finish();
  return load;
}

model::Gas read_gas(YamlMap& map) {
  model::Gas gas;
  gas.polytropic_exponent = read(map, model::quantity("gas.polytropic_exponent"));
  gas.temperature = read(map, model::quantity("gas.temperature"));
  gas.ambient_pressure = read(map, model::quantity("gas.ambient_pressure"));
  gas.ambient_density = read(map, model::quantity("gas.ambient_density"));
  gas.gas_constant = read_optional(map, model::quantity("gas.gas_constant"));
  map.finish();
  return gas;
}

model::Valve read_valve(YamlMap& map, const model::Gas& gas) {
  model::FlowFunction psi;
  psi.critical_ratio = read(map, model::quantity("valve.critical_ratio"));
  psi.subsonic_index = read_optional(map, model::quantity("valve.subsonic_index"));
  psi.laminar_ratio = read_optional(map, model::quantity("valve.laminar_ratio"));
  if (!(psi.laminar_ratio > psi.critical_ratio)) map.fail("laminar_ratio", "must lie above critical_ratio");
  const double supply = read(map, model::quantity("valve.supply_pressure"));
  if (!(supply > gas.ambient_pressure))
    map.fail("supply_pressure", "must be above gas.ambient_pressure (" + show_number(gas.ambient_pressure) +
                                    " Pa: it is absolute; got " + show_number(supply) + ")");
  YamlMap table = map.map("conductance");
  std::vector<double> position = table.numbers("position");
  std::vector<double> value = table.numbers("value");
  table.finish();
  map.finish();
  try {
    return {model::ConductanceTable(std::move(position), std::move(value)), psi, supply};
  } catch (const std::invalid_argument& e) {
    map.fail("conductance", e.what());
  }
}

} // namespace

model::Plant read_plant(YamlMap& root) {
  YamlMap maps_map = root.map("maps");
  auto maps = read_maps(maps_map);
  YamlMap load_map = root.map("load");
  const model::Load load = read_load(load_map);
  YamlMap gas_map = root.map("gas");
  const model::Gas gas = read_gas(gas_map);
  YamlMap valve_map = root.map("valve");
  model::Valve valve = read_valve(valve_map, gas);
  // The rig's effects (docs/plant-file.md) are the emulator's to run (emulator/plant_effects); the nominal model,
  // which a controller uses, is without them.
  if (root.has("effects")) (void)root.map("effects");
  return model::Plant(std::move(maps), load, gas, std::move(valve));
}

model::Plant parse_plant(const std::string& text, const std::string& name) {
  YamlMap root = YamlMap::load_text(text, name);
  model::Plant plant = read_plant(root);
  root.finish();
  return plant;
}

model::Plant load_plant(const std::string& path) {
  YamlMap root = YamlMap::load_file(path);
  model::Plant plant = read_plant(root);
  root.finish();
  return plant;
}

std::string polynomial_maps_text(const model::PolynomialSurface& force, const model::PolynomialSurface& volume) {
  std::string text = "maps:\n  kind: polynomial\n";
  for (const auto& [name, unit, s] : {std::tuple{"force", "N", &force}, std::tuple{"volume", "m^3", &volume}}) {
    std::string rows;
    for (int i = 0; i <= s->degree_z; ++i) {
      rows += "      - [";
      for (int j = 0; j <= s->degree_p; ++j) rows += fmt::format("{}{}", j ? ", " : "", s->coefficient(i, j));
      rows += "]\n";
    }
    const model::MapRange& r = s->range;
    text += fmt::format("  {}:\n    # row i holds the coefficients of z^i; column j those of p_rel^j; {} / (m^i Pa^j)\n"
                        "    coefficients:\n{}    z_range: [{}, {}]  # m\n"
                        "    p_rel_range: [{}, {}]  # Pa\n",
                        name, unit, rows, r.z_min, r.z_max, r.p_min, r.p_max);
  }
  return text;
}

} // namespace pta::file
