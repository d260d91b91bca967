#pragma once
// The qualification file (docs/qualify-file.md): the rig the new geometries are put on, the move, the pressures and
// the geometries; and what `pta-harness qualify` writes of them: qualification.csv, envelope.csv and report.html.

#include "harness/qualify/qualify.hpp"
#include "model/plant.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pta::harness {

/// A qualification file as read.
struct QualifyFile {
  std::string name;
  std::string plant_path;
  std::shared_ptr<const model::Plant> base; ///< the rig the geometries are put on, loaded once
  QualifyRequest request;
  std::vector<std::pair<std::string, model::ChamberGeometry>> geometries;
};

/// Reads and checks a qualification file; throws file::FileError naming the file and the field.
[[nodiscard]] QualifyFile load_qualify_file(const std::string& path);

/// `value` printed with `format`, or "none" when it is not finite (no T fits, no static travel).
[[nodiscard]] std::string number_or_none(double value, const char* format);

/// qualification.csv, envelope.csv and report.html in the folder `out`.
void write_qualify_report(const std::string& out, const QualifyFile& file, const std::vector<Qualification>& results);

} // namespace pta::harness
