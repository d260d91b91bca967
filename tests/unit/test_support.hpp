#pragma once
// Shared by the unit tests: where the project's files are, and the reference rig.

#include "model/file/plant_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace pta::test {

inline std::string source_path(const std::string& relative) {
  // Appended, not std::string + "/" + relative: GCC 12's LTO reports a false overflow in that operator+.
  std::string path = PTA_SOURCE_DIR;
  path += '/';
  return path += relative;
}

/// A project file's whole text.
inline std::string source_text(const std::string& relative) {
  std::ifstream in(source_path(relative));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// `text` with the first occurrence of `from` replaced by `to`; a test failure when `from` is not there.
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the text";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The reference rig with the paper's polynomial maps.
inline model::Plant pta200() { return file::load_plant(source_path("scenarios/plants/pta200.yaml")); }
/// The reference rig with maps from the chamber geometry.
inline model::Plant pta200_geometry() { return file::load_plant(source_path("scenarios/plants/pta200-geometry.yaml")); }

} // namespace pta::test
