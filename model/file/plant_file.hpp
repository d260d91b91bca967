#pragma once
// The plant file (YAML, SI units): maps, load, gas, valve. Fields are documented in docs/plant-file.md.

#include "model/file/strict_yaml.hpp"
#include "model/maps/polynomial_map.hpp"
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

/// A plant file's `maps:` block of kind polynomial (what `pta-harness fit-maps` writes): each surface's coefficients
/// in shortest exact text, row i those of z^i, with their ranges; the reader above takes it back to the same surfaces.
[[nodiscard]] std::string polynomial_maps_text(const model::PolynomialSurface& force,
                                               const model::PolynomialSurface& volume);

} // namespace pta::file
