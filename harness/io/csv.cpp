#include "harness/io/csv.hpp"

#include "model/file/input_file.hpp"

#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace pta::harness {
namespace {

std::string trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

/// A header cell as spreadsheets and pandas write it: "t_s" quoted, its quotes doubled, is the name t_s.
std::string header_name(const std::string& cell) {
  if (cell.size() < 2 || cell.front() != '"' || cell.back() != '"') return cell;
  std::string name;
  for (size_t k = 1; k + 1 < cell.size(); ++k) {
    name += cell[k];
    if (cell[k] == '"' && cell[k + 1] == '"') ++k;
  }
  return name;
}

constexpr std::string_view byte_order_mark = "\xEF\xBB\xBF"; // UTF-8's, which spreadsheets put first

} // namespace

size_t CsvTable::column(const std::string& name) const {
  for (size_t k = 0; k < header.size(); ++k)
    if (header[k] == name) return k;
  throw std::runtime_error(source + ": no column '" + name + "' in the header");
}

const std::vector<double>& CsvTable::values(const std::string& name) const {
  const size_t k = column(name);
  if (columns[k].size() != rows) throw std::runtime_error(source + ": column '" + name + "' was not kept");
  return columns[k];
}

std::vector<std::string> quantity_headers(const std::string& name, const std::string& unit) {
  return unit.empty() ? std::vector<std::string>{name} : std::vector<std::string>{name + "_" + unit, name};
}

std::optional<size_t> CsvTable::find_quantity(const std::string& name, const std::string& unit) const {
  for (const std::string& candidate : quantity_headers(name, unit))
    for (size_t k = 0; k < header.size(); ++k)
      if (header[k] == candidate) return k;
  return std::nullopt;
}

const std::vector<double>& CsvTable::quantity(const std::string& name, const std::string& unit) const {
  const std::optional<size_t> k = find_quantity(name, unit);
  if (!k) throw std::runtime_error(source + ": no column " + quantity_names(name, unit) + " in the header");
  return values(header[*k]);
}

std::string quantity_names(const std::string& name, const std::string& unit) {
  return unit.empty() ? "'" + name + "'" : "'" + name + "_" + unit + "' or '" + name + "'";
}

CsvTable read_csv(const std::string& path, const std::function<bool(const std::string&)>& keep) {
  common::FileInput in = file::open_input(path);
  CsvTable table{path, {}, {}, 0};
  std::vector<bool> kept;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with(byte_order_mark)) line.erase(0, byte_order_mark.size());
    const std::string content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    const std::vector<std::string> cells = split(content);
    const std::string where = path + ":" + std::to_string(line_number) + ": ";
    if (table.header.empty()) {
      for (const std::string& cell : cells) {
        const std::string name = header_name(cell);
        if (name.empty())
          throw std::runtime_error(where + "header column " + std::to_string(table.header.size() + 1) + " has no name");
        for (size_t k = 0; k < table.header.size(); ++k)
          if (table.header[k] == name)
            throw std::runtime_error(where + "header names column '" + name + "' twice (columns " +
                                     std::to_string(k + 1) + " and " + std::to_string(table.header.size() + 1) + ")");
        table.header.push_back(name);
        kept.push_back(keep(name));
      }
      table.columns.resize(table.header.size());
      continue;
    }
    if (cells.size() != table.header.size())
      throw std::runtime_error(where + std::to_string(cells.size()) + " cells where the header has " +
                               std::to_string(table.header.size()));
    for (size_t k = 0; k < cells.size(); ++k) {
      double value = 0.0;
      const char* begin = cells[k].data();
      const char* end = begin + cells[k].size();
      const auto [stop, error] = std::from_chars(begin, end, value);
      if (error != std::errc() || stop != end || !std::isfinite(value))
        throw std::runtime_error(where + "column '" + table.header[k] + "': '" + cells[k] + "' is not a finite number");
      if (kept[k]) table.columns[k].push_back(value);
    }
    ++table.rows;
  }
  if (table.header.empty()) throw std::runtime_error(path + ": empty, a header row is needed");
  return table;
}

} // namespace pta::harness
