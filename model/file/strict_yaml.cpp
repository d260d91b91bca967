#include "model/file/strict_yaml.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace pta::file {

bool YamlMap::has_item(const std::string& key, int k) {
  if (!has(key)) return false;
  const YAML::Node node = required(key);
  if (!node.IsSequence()) fail(key, "must be a list");
  return k >= 0 && static_cast<size_t>(k) < node.size();
}

YamlMap YamlMap::item(const std::string& key, int k) {
  const YAML::Node node = required(key)[static_cast<size_t>(k)];
  const std::string path = path_of(key) + "[" + std::to_string(k) + "]";
  if (!node.IsMap()) throw FileError(file_, path, "must be a mapping of fields");
  return YamlMap(node, file_, path);
}

FileError::FileError(const std::string& file, const std::string& field, const std::string& rule)
    : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + rule) {}

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlMap YamlMap::load_text(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(name, "", "not valid YAML: " + e.msg + " at line " + std::to_string(e.mark.line + 1));
  }
  if (!root.IsMap()) throw FileError(name, "", "must be a mapping of fields");
  return YamlMap(root, name, "");
}

YamlMap YamlMap::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return load_text(text.str(), path);
}

std::string YamlMap::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlMap::fail(const std::string& key, const std::string& rule) const {
  throw FileError(file_, path_of(key), rule);
}

bool YamlMap::has(const std::string& key) const {
  const YAML::Node value = node_[key];
  return value.IsDefined() && !value.IsNull();
}

YAML::Node YamlMap::required(const std::string& key) {
  used_.insert(key);
  if (!has(key)) fail(key, "missing (required)");
  const YAML::Node& node = node_; // the const lookup never inserts the key
  return node[key];
}

double YamlMap::to_number(const YAML::Node& node, const std::string& field) const {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value))
    throw FileError(file_, field, "must be a number");
  if (!std::isfinite(value)) throw FileError(file_, field, "must be finite");
  return value;
}

double YamlMap::number(const std::string& key) { return to_number(required(key), path_of(key)); }
double YamlMap::number(const std::string& key, double fallback) {
  return has(key) ? number(key) : (used_.insert(key), fallback);
}

int YamlMap::integer(const std::string& key) {
  const double value = number(key);
  if (value != std::floor(value) || std::abs(value) > 1e9) fail(key, "must be a whole number");
  return static_cast<int>(value);
}
int YamlMap::integer(const std::string& key, int fallback) {
  return has(key) ? integer(key) : (used_.insert(key), fallback);
}

std::string YamlMap::text(const std::string& key) {
  const YAML::Node node = required(key);
  if (!node.IsScalar()) fail(key, "must be a string");
  return node.Scalar();
}
std::string YamlMap::text(const std::string& key, const std::string& fallback) {
  return has(key) ? text(key) : (used_.insert(key), fallback);
}

std::vector<double> YamlMap::numbers(const std::string& key) {
  const YAML::Node node = required(key);
  if (!node.IsSequence()) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (size_t k = 0; k < node.size(); ++k) out.push_back(to_number(node[k], path_of(key) + "[" + std::to_string(k) + "]"));
  return out;
}

std::vector<std::vector<double>> YamlMap::matrix(const std::string& key) {
  const YAML::Node node = required(key);
  if (!node.IsSequence()) fail(key, "must be a list of rows (lists of numbers)");
  std::vector<std::vector<double>> out;
  for (size_t row = 0; row < node.size(); ++row) {
    const std::string row_path = path_of(key) + "[" + std::to_string(row) + "]";
    if (!node[row].IsSequence()) throw FileError(file_, row_path, "must be a list of numbers");
    std::vector<double> values;
    for (size_t col = 0; col < node[row].size(); ++col)
      values.push_back(to_number(node[row][col], row_path + "[" + std::to_string(col) + "]"));
    out.push_back(std::move(values));
  }
  return out;
}

YamlMap YamlMap::map(const std::string& key) {
  const YAML::Node node = required(key);
  if (!node.IsMap()) fail(key, "must be a mapping of fields");
  return YamlMap(node, file_, path_of(key));
}

std::string show_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

double YamlMap::positive(const std::string& key) {
  const double value = number(key);
  if (!(value > 0.0)) fail(key, "must be positive (got " + show_number(value) + ")");
  return value;
}

double YamlMap::not_negative(const std::string& key) {
  const double value = number(key);
  if (value < 0.0) fail(key, "must not be negative (got " + show_number(value) + ")");
  return value;
}

double YamlMap::within(const std::string& key, double lo, double hi) {
  const double value = number(key);
  if (!(value >= lo && value <= hi)) fail(key, "must lie in [" + show_number(lo) + ", " + show_number(hi) + "] (got " + show_number(value) + ")");
  return value;
}

double YamlMap::within(const std::string& key, double lo, double hi, double fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return within(key, lo, hi);
}

std::pair<double, double> YamlMap::interval(const std::string& key) {
  const std::vector<double> bounds = numbers(key);
  if (bounds.size() != 2 || !(bounds[0] < bounds[1])) fail(key, "must be [min, max] with min < max");
  return {bounds[0], bounds[1]};
}

void YamlMap::finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (!used_.contains(key)) fail(key, "unknown field");
  }
}

} // namespace pta::file
