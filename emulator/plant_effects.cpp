#include "emulator/plant_effects.hpp"

#include "common/text_digits.hpp"

namespace pta::emulator {

std::map<std::string, double> read_effects(file::YamlMap& effects, bool faults_allowed) {
  std::map<std::string, double> out;
  for (const Condition& c : conditions()) {
    const std::string key(c.name);
    if (key.empty() || !effects.has(key)) continue;
    if (c.fault() && !faults_allowed)
      effects.fail(key, "is a test-mode fault, not a property of the rig; it belongs in a scenario's emulator.effects");
    const double value = effects.number(key);
    if (!c.allows(value))
      effects.fail(key, "must lie in " + c.range_text() + " (got " + common::exact_text(value) + ")");
    out[key] = value;
  }
  effects.finish();
  return out;
}

std::map<std::string, double> plant_effects(const std::string& plant_path) {
  file::YamlMap root = file::YamlMap::load_file(plant_path);
  if (!root.has("effects")) return {};
  file::YamlMap effects = root.map("effects");
  return read_effects(effects, false);
}

void apply_effects(const std::map<std::string, double>& effects, RigConditions& conditions) {
  for (const auto& [name, value] : effects) condition_named(name)->field(conditions) = value;
}

} // namespace pta::emulator
