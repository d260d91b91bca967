#pragma once
// Strict reading of YAML set-up files (plant, controller, scenario): every field is required unless a default is
// given, unknown fields are errors, and every error names the file, the field and the rule.

#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pta::file {

/// A number as messages show it (shortest form, as `<<` writes it).
[[nodiscard]] std::string show_number(double value);

/// "FILE: FIELD: RULE".
class FileError : public std::runtime_error {
public:
  FileError(const std::string& file, const std::string& field, const std::string& rule);
};

/// A set-up file's whole text; throws FileError when it is not a readable regular file.
[[nodiscard]] std::string read_file_text(const std::string& path);

/// A node of a parsed YAML document (read with libyaml): a scalar's text, a list's items or a mapping's fields in file
/// order. Aliases are copies of their anchor's node.
struct YamlNode {
  enum class Kind : unsigned char { null, scalar, sequence, mapping };
  Kind kind = Kind::null;
  std::string text;              ///< a scalar's text
  std::vector<YamlNode> items;   ///< a sequence's items
  std::vector<std::string> keys; ///< a mapping's keys (scalars), in order
  std::vector<YamlNode> values;  ///< a mapping's values, keys[k]'s at k (a pair would need
                                 ///< YamlNode complete here)
  int line = 0;                  ///< 1-based line where the node starts
  [[nodiscard]] const YamlNode* field(const std::string& key) const;
};

/// A YAML mapping being read; tracks which keys were used so that finish() can refuse the others.
class YamlMap {
public:
  /// Parses a whole file; throws FileError when it cannot be read or parsed, or is not a mapping.
  static YamlMap load_file(const std::string& path);
  /// Parses text given in memory; `name` stands for the file in messages.
  static YamlMap load_text(const std::string& text, const std::string& name);

  [[nodiscard]] bool has(const std::string& key) const;
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  int integer(const std::string& key);
  int integer(const std::string& key, int fallback);
  /// true or false (also yes/no and on/off; each in lower case, capitalised or upper case, as YAML 1.1 reads them).
  bool boolean(const std::string& key);
  std::string text(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key);
  /// A list of strings, or one string as a list of one.
  std::vector<std::string> texts(const std::string& key);
  std::vector<std::vector<double>> matrix(const std::string& key);
  YamlMap map(const std::string& key);
  /// Lists of mappings: whether item k of the list `key` exists (an absent list has none), and that item.
  bool has_item(const std::string& key, int k);
  YamlMap item(const std::string& key, int k);

  /// Numbers with a rule; each failure names the field and the rule, with the value found.
  double positive(const std::string& key);
  double not_negative(const std::string& key);
  /// A number in [lo, hi].
  double within(const std::string& key, double lo, double hi);
  double within(const std::string& key, double lo, double hi, double fallback);
  /// [min, max] with min < max.
  std::pair<double, double> interval(const std::string& key);

  /// Throws on the first key that no accessor asked for, asking "did you mean" where it is a slip of a field asked
  /// for and absent.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& rule) const;
  [[nodiscard]] std::string path_of(const std::string& key) const;
  [[nodiscard]] const std::string& file() const { return file_; }

private:
  YamlMap(std::shared_ptr<const YamlNode> document, const YamlNode& node, std::string file, std::string path);
  /// The field's value, or nullptr when it is absent or null.
  [[nodiscard]] const YamlNode* value_of(const std::string& key) const;
  const YamlNode& required(const std::string& key);
  double to_number(const YamlNode& node, const std::string& field) const;

  std::shared_ptr<const YamlNode> document_; ///< owns node_
  const YamlNode* node_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
  /// Every key asked for, present or not: what an unknown field may be a slip of.
  mutable std::set<std::string> asked_;
  /// The field of the mapping that is a slip of the missing `key` ("each_moves" of "each_move"), or "".
  [[nodiscard]] std::string misspelling_of(const std::string& key) const;
};

} // namespace pta::file
