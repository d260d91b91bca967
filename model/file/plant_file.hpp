#pragma once
// The plant file (YAML, SI units): maps, load, gas, valve. Fields are documented in docs/plant-file.md.

#include "model/file/strict_yaml.hpp"
#include "model/plant.hpp"

#include <string>

namespace pta::file {

/// Reads and checks a plant file; throws FileError naming the file, the field and the rule. Nothing is
/// returned half-loaded.
[[nodiscard]] model::Plant load_plant(const std::string& path);
/// The same from text in memory; `name` stands for the file in messages.
[[nodiscard]] model::Plant parse_plant(const std::string& text, const std::string& name);
/// The same from a mapping already opened (e.g. a plant embedded in another file).
[[nodiscard]] model::Plant read_plant(YamlMap& root);

} // namespace pta::file
