#pragma once
// Numeric CSV with a header row: the format of valve profiles, map grids and recorded signals.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

struct CsvTable {
  std::string source; ///< file name, for messages
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns; ///< per header name; empty for one read_csv was told not to keep
  size_t rows = 0;

  /// Index of a named column; throws std::runtime_error naming the file and the column.
  [[nodiscard]] size_t column(const std::string& name) const;
  /// A kept column's values; throws std::runtime_error naming the file and the column.
  [[nodiscard]] const std::vector<double>& values(const std::string& name) const;
  /// The column of a quantity: named with its SI unit as the harness writes it (`z_m`, `mdot_kg_per_s`) or bare
  /// (`z`), as older files and other tools do; `unit` empty for a dimensionless one (its bare name only).
  [[nodiscard]] std::optional<size_t> find_quantity(const std::string& name, const std::string& unit) const;
  /// The values of find_quantity's column; throws std::runtime_error naming the file and the names looked for.
  [[nodiscard]] const std::vector<double>& quantity(const std::string& name, const std::string& unit) const;
};

/// {"z_m", "z"}: the headers a quantity's column may have, the one with its unit first ({"v"} for a dimensionless one).
[[nodiscard]] std::vector<std::string> quantity_headers(const std::string& name, const std::string& unit);
/// "'z_m' or 'z'": the names a quantity's column may have, for messages.
[[nodiscard]] std::string quantity_names(const std::string& name, const std::string& unit);

/// Reads a CSV whose first line names the columns and whose other lines hold finite numbers, every cell checked; the
/// values of the columns `keep` refuses are not stored (a recording's 14 columns of an hour at 1 kHz are 400 MB).
/// Throws std::runtime_error "FILE:LINE: rule" on the first bad line; blank lines and '#' comments are skipped.
[[nodiscard]] CsvTable read_csv(
    const std::string& path,
    const std::function<bool(const std::string&)>& keep = [](const std::string&) { return true; });

} // namespace pta::harness
