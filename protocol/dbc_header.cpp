// pta-dbc-header DBC: writes the C++ header of the DBC's messages to stdout (see frame_spec.hpp). Run by the build.
// An enumerated signal wider than one bit (a VAL_ table) also becomes an enum class of its name, so that the code's
// values and the names a CAN tool shows come from the one table.

#include "protocol/dbc.hpp"

#include <cctype>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace {

std::string snake_case(const std::string& camel) {
  std::string out;
  for (size_t k = 0; k < camel.size(); ++k) {
    const auto c = static_cast<unsigned char>(camel[k]);
    if (std::isupper(c) && k > 0 && !std::isupper(static_cast<unsigned char>(camel[k - 1]))) out += '_';
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", value);
  std::string out = text;
  if (out.find_first_of(".en") == std::string::npos) out += ".0";
  return out;
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: pta-dbc-header FILE.dbc > pta_frames.hpp\n";
    return 2;
  }
  try {
    const auto messages = pta::protocol::dbc::load(argv[1]);
    std::ostringstream out;
    out << "#pragma once\n// Generated from " << argv[1] << " by pta-dbc-header: edit the DBC, not this.\n\n"
        << "#include \"protocol/frame_spec.hpp\"\n\n#include <array>\n#include <cstdint>\n\nnamespace pta::protocol "
           "{\n";
    for (const auto& m : messages) {
      const std::string base = snake_case(m.name);
      for (const auto& s : m.signals) {
        if (s.values.empty()) continue;
        out << "\ninline constexpr ValueName " << snake_case(s.name) << "_values[] = {";
        for (const auto& [raw, label] : s.values) out << "{" << raw << ", " << quoted(label) << "}, ";
        out << "};\n";
        if (s.length == 1) continue;
        out << "/// " << s.comment << "\nenum class " << s.name << " : std::uint8_t {";
        for (const auto& [raw, label] : s.values) out << " " << label << " = " << raw << ",";
        out << " };\n";
      }
      out << "\ninline constexpr SignalSpec " << base << "_signals[] = {\n";
      for (const auto& s : m.signals)
        out << "    {\"" << s.name << "\", " << s.start_bit << ", " << s.length << ", "
            << (s.is_signed ? "true" : "false") << ", " << (s.is_float ? "true" : "false") << ", " << number(s.factor)
            << ", " << number(s.offset) << ", " << number(s.minimum) << ", " << number(s.maximum) << ", "
            << quoted(s.unit) << ", " << (s.values.empty() ? std::string("{}") : snake_case(s.name) + "_values")
            << "},\n";
      out << "};\n\n/// " << (m.comment.empty() ? m.name : m.comment) << " Sender: " << m.sender << "; "
          << (m.cycle_time_ms ? "every " + std::to_string(m.cycle_time_ms) + " ms" : std::string("on events"))
          << ".\nstruct " << m.name << " {\n";
      for (const auto& s : m.signals)
        out << "  double " << snake_case(s.name) << " = 0.0; ///< " << (s.comment.empty() ? "" : s.comment + " ")
            << (s.unit.empty() ? "" : s.unit + ", ") << "[" << number(s.minimum) << ", " << number(s.maximum) << "]\n";
      out << "};\n\ntemplate <>\nstruct Message<" << m.name << "> {\n  static constexpr MessageSpec spec{0x" << std::hex
          << m.id << std::dec << ", \"" << m.name << "\", " << m.dlc << ", " << base << "_signals, \"" << m.sender
          << "\", " << number(m.cycle_time_ms / 1000.0) << "};\n"
          << "  static constexpr std::array<double " << m.name << "::*, " << m.signals.size() << "> fields{";
      for (size_t k = 0; k < m.signals.size(); ++k)
        out << (k ? ", " : "") << "&" << m.name << "::" << snake_case(m.signals[k].name);
      out << "};\n};\n";
    }
    out << "\ninline constexpr const MessageSpec* all_messages[] = {";
    for (size_t k = 0; k < messages.size(); ++k) out << (k ? ", " : "") << "&Message<" << messages[k].name << ">::spec";
    out << "};\n\n} // namespace pta::protocol\n";
    std::cout << out.str();
  } catch (const std::exception& e) {
    std::cerr << "pta-dbc-header: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
