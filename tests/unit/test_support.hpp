#pragma once
// Shared by the unit tests: where the project's files are, and the reference rig.

#include "model/file/plant_file.hpp"

#include <string>

namespace pta::test {

inline std::string source_path(const std::string& relative) { return std::string(PTA_SOURCE_DIR) + "/" + relative; }

/// The reference rig with the paper's polynomial maps.
inline model::Plant pta200() { return file::load_plant(source_path("scenarios/plants/pta200.yaml")); }
/// The reference rig with maps from the chamber geometry.
inline model::Plant pta200_geometry() { return file::load_plant(source_path("scenarios/plants/pta200-geometry.yaml")); }

} // namespace pta::test
