#pragma once
// Effects by name from YAML: a scenario's emulator.effects, and the effects section of a plant file
// (docs/plant-file.md), the rig's own departures from the nominal model that `pta-harness diagnose` writes and the
// emulator runs. One vocabulary: the condition names of emulator::conditions().

#include "emulator/rig.hpp"
#include "model/file/strict_yaml.hpp"

#include <map>
#include <string>

namespace pta::emulator {

/// The effects of a mapping by condition name; a name not in the table, or a fault where `faults_allowed` is false,
/// is a FileError naming the file and the field.
[[nodiscard]] std::map<std::string, double> read_effects(file::YamlMap& effects, bool faults_allowed);
/// The plant file's effects section; empty without one.
[[nodiscard]] std::map<std::string, double> plant_effects(const std::string& plant_path);
/// Sets each named condition.
void apply_effects(const std::map<std::string, double>& effects, RigConditions& conditions);

} // namespace pta::emulator
