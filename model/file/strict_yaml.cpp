#include "model/file/strict_yaml.hpp"

#include "common/closest_name.hpp"

#include "model/file/input_file.hpp"

#include <yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace pta::file {
namespace {

using Kind = YamlNode::Kind;

/// libyaml's parser and its current event, released however the reading ends.
class EventParser {
public:
  explicit EventParser(const std::string& text) {
    yaml_parser_initialize(&parser_);
    yaml_parser_set_input_string(&parser_, reinterpret_cast<const unsigned char*>(text.data()), text.size());
  }
  ~EventParser() {
    if (has_event_) yaml_event_delete(&event_);
    yaml_parser_delete(&parser_);
  }
  EventParser(const EventParser&) = delete;
  EventParser& operator=(const EventParser&) = delete;

  /// The next event; nullptr with `problem` set when the text is not valid YAML.
  const yaml_event_t* next(std::string& problem) {
    if (has_event_) yaml_event_delete(&event_);
    has_event_ = yaml_parser_parse(&parser_, &event_) != 0;
    if (has_event_) return &event_;
    const yaml_mark_t& mark = parser_.problem_mark;
    problem = std::string(parser_.problem != nullptr ? parser_.problem : "unreadable") +
              (parser_.context != nullptr ? std::string(" ") + parser_.context : std::string()) + " at line " +
              std::to_string(mark.line + 1);
    return nullptr;
  }

private:
  yaml_parser_t parser_{};
  yaml_event_t event_{};
  bool has_event_ = false;
};

std::string anchor_of(const unsigned char* anchor) {
  return anchor == nullptr ? std::string() : reinterpret_cast<const char*>(anchor);
}

/// A plain scalar that YAML reads as null: nothing, ~ or null.
bool is_null(const yaml_event_t& scalar) {
  if (scalar.data.scalar.style != YAML_PLAIN_SCALAR_STYLE) return false;
  const std::string_view text(reinterpret_cast<const char*>(scalar.data.scalar.value), scalar.data.scalar.length);
  return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL";
}

size_t tree_size(const YamlNode& node) {
  size_t size = 1;
  for (const YamlNode& item : node.items) size += tree_size(item);
  for (const YamlNode& value : node.values) size += tree_size(value);
  return size;
}

/// The one document of `text` as a tree; throws FileError naming `name` when it is not valid YAML.
/// One document's tree built from libyaml's events, bounded against a hostile file: its depth, its values (aliases
/// counted with their whole tree), one document.
class TreeBuilder {
public:
  explicit TreeBuilder(const std::string& name) : name_(name) {}

  /// Takes the next event; false once the stream has ended.
  bool take(const yaml_event_t& event) {
    const int line = static_cast<int>(event.start_mark.line) + 1;
    if (event.type == YAML_SCALAR_EVENT || event.type == YAML_SEQUENCE_START_EVENT ||
        event.type == YAML_MAPPING_START_EVENT)
      count(1, line);
    switch (event.type) {
    case YAML_SCALAR_EVENT: {
      YamlNode node;
      node.line = line;
      node.kind = is_null(event) ? Kind::null : Kind::scalar;
      node.text.assign(reinterpret_cast<const char*>(event.data.scalar.value), event.data.scalar.length);
      place(std::move(node), anchor_of(event.data.scalar.anchor));
      break;
    }
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
      const bool sequence = event.type == YAML_SEQUENCE_START_EVENT;
      // No set-up file nests deeply; a bound keeps a hostile one from exhausting the stack when its tree is freed.
      if (open_.size() == max_depth)
        refuse("nested deeper than " + std::to_string(max_depth) + " levels at line " + std::to_string(line));
      Open item;
      item.node.kind = sequence ? Kind::sequence : Kind::mapping;
      item.node.line = line;
      item.anchor = anchor_of(sequence ? event.data.sequence_start.anchor : event.data.mapping_start.anchor);
      open_.push_back(std::move(item));
      break;
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT: {
      Open closed = std::move(open_.back());
      open_.pop_back();
      place(std::move(closed.node), closed.anchor);
      break;
    }
    case YAML_ALIAS_EVENT: {
      const std::string anchor = anchor_of(event.data.alias.anchor);
      const auto found = anchors_.find(anchor);
      if (found == anchors_.end())
        refuse("*" + anchor + " names no finished &" + anchor + ", at line " + std::to_string(line));
      count(found->second.nodes, line);
      place(found->second.node, "");
      break;
    }
    case YAML_DOCUMENT_START_EVENT: // a file is one document: a second one would be ignored silently
      if (++documents_ > 1) refuse("a second document (---) at line " + std::to_string(line) + ": a file holds one");
      break;
    case YAML_STREAM_END_EVENT: return false;
    default: // the stream's start, a document's end
      break;
    }
    return true;
  }

  [[nodiscard]] YamlNode root() && { return std::move(root_); }

  [[noreturn]] void refuse(const std::string& problem) const {
    throw FileError(name_, "", "not valid YAML: " + problem);
  }

private:
  static constexpr size_t max_depth = 64, max_nodes = 100'000;
  struct Open { // a sequence or mapping being read, and the key whose value comes next
    YamlNode node;
    std::string anchor;
    std::optional<std::string> key;
  };
  struct Anchored {
    YamlNode node;
    size_t nodes; ///< in its tree, itself included
  };

  // Aliases of aliases double a tree at each step ("billion laughs"); no set-up file comes near this.
  void count(size_t more, int line) {
    nodes_ += more;
    if (nodes_ > max_nodes)
      refuse("more than " + std::to_string(max_nodes) + " values (aliases expanding?) at line " + std::to_string(line));
  }

  // A finished node goes to the sequence or mapping around it, or is the document.
  void place(YamlNode node, const std::string& anchor) {
    if (!anchor.empty()) anchors_[anchor] = {node, tree_size(node)};
    if (open_.empty()) {
      root_ = std::move(node);
      return;
    }
    Open& parent = open_.back();
    if (parent.node.kind == Kind::sequence) {
      parent.node.items.push_back(std::move(node));
    } else if (!parent.key) {
      if (node.kind == Kind::sequence || node.kind == Kind::mapping)
        refuse("a key must be text, not a list or mapping, at line " + std::to_string(node.line));
      if (parent.node.field(node.text) != nullptr)
        refuse("the key '" + node.text + "' appears twice, at line " + std::to_string(node.line));
      parent.key = std::move(node.text);
    } else {
      parent.node.keys.push_back(std::move(*parent.key));
      parent.node.values.push_back(std::move(node));
      parent.key.reset();
    }
  }

  const std::string& name_;
  std::vector<Open> open_;
  std::map<std::string, Anchored, std::less<>> anchors_;
  YamlNode root_;
  int documents_ = 0;
  size_t nodes_ = 0; ///< read so far, aliases counted with their whole tree
};

YamlNode parse_document(const std::string& text, const std::string& name) {
  TreeBuilder tree(name);
  EventParser parser(text);
  std::string problem;
  for (;;) {
    const yaml_event_t* event = parser.next(problem);
    if (event == nullptr) tree.refuse(problem);
    if (!tree.take(*event)) return std::move(tree).root();
  }
}

/// A scalar's number as YAML writes numbers: decimal, with an optional sign and exponent, or .inf and .nan.
bool parse_number(const std::string& text, double& value) {
  static const std::map<std::string, double, std::less<>> special = {
      {".inf", INFINITY},   {".Inf", INFINITY},  {".INF", INFINITY},   {"+.inf", INFINITY},
      {"+.Inf", INFINITY},  {"+.INF", INFINITY}, {"-.inf", -INFINITY}, {"-.Inf", -INFINITY},
      {"-.INF", -INFINITY}, {".nan", NAN},       {".NaN", NAN},        {".NAN", NAN}};
  if (const auto found = special.find(text); found != special.end()) {
    value = found->second;
    return true;
  }
  std::string_view digits = text;
  const bool plus = !digits.empty() && digits.front() == '+'; // from_chars takes a minus but no plus
  if (plus) digits.remove_prefix(1);
  const std::string_view magnitude = !plus && !digits.empty() && digits.front() == '-' ? digits.substr(1) : digits;
  // from_chars alone would also take "inf" and "nan"
  if (magnitude.empty() || !(std::isdigit(static_cast<unsigned char>(magnitude.front())) || magnitude.front() == '.'))
    return false;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  return error == std::errc() && end == digits.data() + digits.size();
}

} // namespace

const YamlNode* YamlNode::field(const std::string& key) const {
  const auto found = std::find(keys.begin(), keys.end(), key);
  return found == keys.end() ? nullptr : &values[static_cast<size_t>(found - keys.begin())];
}

bool YamlMap::has_item(const std::string& key, int k) {
  if (!has(key)) return false;
  const YamlNode& node = required(key);
  if (node.kind != Kind::sequence) fail(key, "must be a list");
  return k >= 0 && static_cast<size_t>(k) < node.items.size();
}

YamlMap YamlMap::item(const std::string& key, int k) {
  const YamlNode& list = required(key);
  const std::string path = path_of(key) + "[" + std::to_string(k) + "]";
  if (list.kind != Kind::sequence || k < 0 || static_cast<size_t>(k) >= list.items.size())
    throw FileError(file_, path, "missing (required)");
  const YamlNode& node = list.items[static_cast<size_t>(k)];
  if (node.kind != Kind::mapping) throw FileError(file_, path, "must be a mapping of fields");
  return YamlMap(document_, node, file_, path);
}

FileError::FileError(const std::string& file, const std::string& field, const std::string& rule)
    : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + rule) {}

YamlMap::YamlMap(std::shared_ptr<const YamlNode> document, const YamlNode& node, std::string file, std::string path)
    : document_(std::move(document)), node_(&node), file_(std::move(file)), path_(std::move(path)) {}

YamlMap YamlMap::load_text(const std::string& text, const std::string& name) {
  auto root = std::make_shared<const YamlNode>(parse_document(text, name));
  if (root->kind != Kind::mapping) throw FileError(name, "", "must be a mapping of fields");
  const YamlNode& node = *root;
  return YamlMap(std::move(root), node, name, "");
}

std::string read_file_text(const std::string& path) {
  if (const std::string problem = input_file_problem(path); !problem.empty()) throw FileError(path, "", problem);
  std::ifstream in(path);
  if (!in) throw FileError(path, "", "cannot be opened");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

YamlMap YamlMap::load_file(const std::string& path) { return load_text(read_file_text(path), path); }

std::string YamlMap::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void YamlMap::fail(const std::string& key, const std::string& rule) const {
  throw FileError(file_, path_of(key), rule);
}

const YamlNode* YamlMap::value_of(const std::string& key) const {
  asked_.insert(key);
  const YamlNode* value = node_->field(key);
  return value != nullptr && value->kind != Kind::null ? value : nullptr;
}

bool YamlMap::has(const std::string& key) const { return value_of(key) != nullptr; }

const YamlNode& YamlMap::required(const std::string& key) {
  used_.insert(key);
  const YamlNode* value = value_of(key);
  if (value == nullptr) {
    // A required field written with a slip is that field misspelt rather than one missing.
    if (const std::string slip = misspelling_of(key); !slip.empty())
      fail(slip, "unknown field (did you mean '" + key + "'?)");
    fail(key, "missing (required)");
  }
  return *value;
}

std::string YamlMap::misspelling_of(const std::string& key) const {
  if (node_->field(key) != nullptr) return ""; // written, as null: missing, not misspelt
  for (const std::string& present : node_->keys)
    if (!used_.contains(present) && common::closest_name(present, {key}) == key) return present;
  return "";
}

double YamlMap::to_number(const YamlNode& node, const std::string& field) const {
  double value = 0.0;
  if (node.kind != Kind::scalar || !parse_number(node.text, value)) throw FileError(file_, field, "must be a number");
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

bool YamlMap::boolean(const std::string& key) {
  static const std::set<std::string, std::less<>> yes = {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"};
  static const std::set<std::string, std::less<>> no = {"false", "False", "FALSE", "no", "No",
                                                        "NO",    "off",   "Off",   "OFF"};
  const YamlNode& node = required(key);
  if (node.kind == Kind::scalar && yes.contains(node.text)) return true;
  if (node.kind == Kind::scalar && no.contains(node.text)) return false;
  fail(key, "must be true or false");
}

std::string YamlMap::text(const std::string& key) {
  const YamlNode& node = required(key);
  if (node.kind != Kind::scalar) fail(key, "must be a string");
  return node.text;
}
std::string YamlMap::text(const std::string& key, const std::string& fallback) {
  return has(key) ? text(key) : (used_.insert(key), fallback);
}

std::vector<double> YamlMap::numbers(const std::string& key) {
  const YamlNode& node = required(key);
  if (node.kind != Kind::sequence) fail(key, "must be a list of numbers");
  std::vector<double> out;
  for (size_t k = 0; k < node.items.size(); ++k)
    out.push_back(to_number(node.items[k], path_of(key) + "[" + std::to_string(k) + "]"));
  return out;
}

std::vector<std::string> YamlMap::texts(const std::string& key) {
  const YamlNode& node = required(key);
  if (node.kind == Kind::scalar) return {node.text};
  if (node.kind != Kind::sequence) fail(key, "must be a string or a list of strings");
  std::vector<std::string> out;
  for (size_t k = 0; k < node.items.size(); ++k) {
    if (node.items[k].kind != Kind::scalar)
      throw FileError(file_, path_of(key) + "[" + std::to_string(k) + "]", "must be a string");
    out.push_back(node.items[k].text);
  }
  return out;
}

std::vector<std::vector<double>> YamlMap::matrix(const std::string& key) {
  const YamlNode& node = required(key);
  if (node.kind != Kind::sequence) fail(key, "must be a list of rows (lists of numbers)");
  std::vector<std::vector<double>> out;
  for (size_t row = 0; row < node.items.size(); ++row) {
    const std::string row_path = path_of(key) + "[" + std::to_string(row) + "]";
    const YamlNode& cells = node.items[row];
    if (cells.kind != Kind::sequence) throw FileError(file_, row_path, "must be a list of numbers");
    std::vector<double> values;
    for (size_t col = 0; col < cells.items.size(); ++col)
      values.push_back(to_number(cells.items[col], row_path + "[" + std::to_string(col) + "]"));
    out.push_back(std::move(values));
  }
  return out;
}

YamlMap YamlMap::map(const std::string& key) {
  const YamlNode& node = required(key);
  if (node.kind != Kind::mapping) fail(key, "must be a mapping of fields");
  return YamlMap(document_, node, file_, path_of(key));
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
  if (!(value >= lo && value <= hi))
    fail(key, "must lie in [" + show_number(lo) + ", " + show_number(hi) + "] (got " + show_number(value) + ")");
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
  std::vector<std::string> absent;
  for (const std::string& key : asked_)
    if (node_->field(key) == nullptr) absent.push_back(key);
  for (const std::string& key : node_->keys)
    if (!used_.contains(key)) {
      const std::string meant = common::closest_name(key, absent);
      fail(key, meant.empty() ? "unknown field" : "unknown field (did you mean '" + meant + "'?)");
    }
}

} // namespace pta::file
