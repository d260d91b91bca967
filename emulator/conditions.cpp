#include "emulator/conditions.hpp"

#include "common/text_digits.hpp"

namespace pta::emulator {

std::string Condition::range_text() const {
  return "[" + common::exact_text(declaration->lowest) + ", " + common::exact_text(declaration->highest) + "]" +
         (unit().empty() ? "" : " " + std::string(unit()));
}

const Condition* condition_named(std::string_view name) {
  for (const Condition& c : condition_table)
    if (!c.name.empty() && c.name == name) return &c;
  return nullptr;
}

const Condition* injection_named(std::string_view name) {
  for (const Condition& c : condition_table)
    if (!c.inject_name.empty() && c.inject_name == name) return &c;
  return nullptr;
}

std::string condition_list() {
  std::string names;
  for (const Condition& c : condition_table) {
    if (c.name.empty()) continue;
    if (!names.empty()) names.append(", ");
    names.append(c.name);
  }
  return names;
}

} // namespace pta::emulator
