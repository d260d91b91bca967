#pragma once
// Numeric CSV with a header row: the format of valve profiles, map grids and recorded signals.

#include <string>
#include <vector>

namespace pta::harness {

struct CsvTable {
  std::string source;              ///< file name, for messages
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  /// Index of a named column; throws std::runtime_error naming the file and the column.
  [[nodiscard]] size_t column(const std::string& name) const;
  [[nodiscard]] std::vector<double> values(const std::string& name) const;
};

/// Reads a CSV whose first line names the columns and whose other lines hold finite numbers.
/// Throws std::runtime_error "FILE:LINE: rule" on the first bad line; blank lines and '#' comments are skipped.
[[nodiscard]] CsvTable read_csv(const std::string& path);

} // namespace pta::harness
