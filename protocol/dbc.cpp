#include "protocol/dbc.hpp"

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

namespace pta::protocol::dbc {
namespace {

[[noreturn]] void fail(const std::string& name, int line, const std::string& what) {
  throw DbcError(name + ":" + std::to_string(line) + ": " + what);
}

void check_layout(const Message& m, const std::string& name, int line) {
  std::uint64_t used = 0;
  for (const Signal& s : m.signals) {
    if (s.length < 1 || s.length > 64 || s.start_bit < 0 || s.start_bit + s.length > 8 * m.dlc)
      fail(name, line, "signal " + s.name + " does not fit in the " + std::to_string(m.dlc) + "-byte frame");
    const std::uint64_t mask = (s.length == 64 ? ~0ULL : ((1ULL << s.length) - 1)) << s.start_bit;
    if (used & mask) fail(name, line, "signal " + s.name + " overlaps another signal of " + m.name);
    used |= mask;
  }
}

} // namespace

std::vector<Message> parse(const std::string& text, const std::string& name) {
  static const std::regex message_line(R"re(^BO_\s+(\d+)\s+(\w+)\s*:\s*(\d+)\s+(\w+)\s*$)re");
  static const std::regex signal_line(
      R"re(^\s+SG_\s+(\w+)\s*:\s*(\d+)\|(\d+)@([01])([+-])\s*\(([^,]+),([^)]+)\)\s*\[([^|]+)\|([^\]]+)\]\s*"([^"]*)\"\s*(.*)$)re");
  static const std::regex comment_line(R"re(^CM_\s+BO_\s+(\d+)\s+"([^"]*)"\s*;\s*$)re");
  static const std::regex signal_comment_line(R"re(^CM_\s+SG_\s+(\d+)\s+(\w+)\s+"([^"]*)"\s*;\s*$)re");
  static const std::regex value_table_line(R"re(^VAL_\s+(\d+)\s+(\w+)((?:\s+\d+\s+"[^"]*")+)\s*;\s*$)re");
  static const std::regex value_entry(R"re((\d+)\s+"([^"]*)")re");
  static const std::regex cycle_time_line(R"re(^BA_\s+"GenMsgCycleTime"\s+BO_\s+(\d+)\s+(\d+)\s*;\s*$)re");
  static const std::regex valtype_line(R"re(^SIG_VALTYPE_\s+(\d+)\s+(\w+)\s*:\s*([12])\s*;\s*$)re");
  std::vector<Message> messages;
  std::map<std::uint32_t, size_t> by_id;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::vector<int> message_lines;
  const auto find = [&](std::uint32_t id) -> Message& {
    const auto it = by_id.find(id);
    if (it == by_id.end()) fail(name, number, "no message with id " + std::to_string(id));
    return messages[it->second];
  };
  const auto find_signal = [&](Message& message, const std::string& signal) -> Signal& {
    for (Signal& s : message.signals)
      if (s.name == signal) return s;
    fail(name, number, "no signal " + signal + " in " + message.name);
  };
  // Lines of these kinds that do not match their pattern are errors, not skipped: a value table or cycle time lost
  // to a typo would go unnoticed until a tool showed raw numbers.
  const auto starts = [&](const char* keyword) { return line.rfind(keyword, 0) == 0; };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    try {
      if (std::regex_match(line, m, message_line)) {
        Message message;
        message.id = static_cast<std::uint32_t>(std::stoul(m[1]));
        message.name = m[2];
        message.dlc = std::stoi(m[3]);
        message.sender = m[4];
        if (message.dlc < 0 || message.dlc > 8) fail(name, number, "DLC must be 0..8 for classical CAN");
        if (by_id.contains(message.id)) fail(name, number, "duplicate message id " + std::to_string(message.id));
        for (const Message& other : messages)
          if (other.name == message.name) fail(name, number, "duplicate message name " + message.name);
        by_id[message.id] = messages.size();
        messages.push_back(message);
        message_lines.push_back(number);
      } else if (std::regex_match(line, m, signal_line)) {
        if (messages.empty()) fail(name, number, "signal before any message");
        if (m[4] != "1") fail(name, number, "big-endian (@0) signals are not supported");
        Signal s;
        s.name = m[1];
        s.start_bit = std::stoi(m[2]);
        s.length = std::stoi(m[3]);
        s.is_signed = m[5] == "-";
        s.factor = std::stod(m[6]);
        s.offset = std::stod(m[7]);
        s.minimum = std::stod(m[8]);
        s.maximum = std::stod(m[9]);
        s.unit = m[10];
        if (!(s.factor != 0.0)) fail(name, number, "signal " + s.name + " has factor 0");
        for (const Message& message : messages)
          for (const Signal& other : message.signals)
            if (other.name == s.name) fail(name, number, "duplicate signal name " + s.name);
        messages.back().signals.push_back(s);
      } else if (std::regex_match(line, m, comment_line)) {
        find(static_cast<std::uint32_t>(std::stoul(m[1]))).comment = m[2];
      } else if (std::regex_match(line, m, signal_comment_line)) {
        find_signal(find(static_cast<std::uint32_t>(std::stoul(m[1]))), m[2]).comment = m[3];
      } else if (std::regex_match(line, m, value_table_line)) {
        Signal& s = find_signal(find(static_cast<std::uint32_t>(std::stoul(m[1]))), m[2]);
        if (!s.values.empty()) fail(name, number, "second value table for " + s.name);
        if (s.is_signed || s.is_float) fail(name, number, "value tables are supported on unsigned signals only");
        const std::string entries = m[3];
        for (std::sregex_iterator e(entries.begin(), entries.end(), value_entry), end; e != end; ++e) {
          const std::int64_t raw = std::stoll((*e)[1]);
          if (s.length < 63 && raw >= (std::int64_t{1} << s.length))
            fail(name, number, "value " + std::to_string(raw) + " does not fit in " + s.name);
          for (const auto& [other, label] : s.values)
            if (other == raw || label == (*e)[2]) fail(name, number, "value " + std::string((*e)[0]) + " repeated");
          s.values.emplace_back(raw, (*e)[2]);
        }
      } else if (std::regex_match(line, m, cycle_time_line)) {
        find(static_cast<std::uint32_t>(std::stoul(m[1]))).cycle_time_ms = std::stoi(m[2]);
      } else if (starts("VAL_ ") || starts("CM_ SG_") || starts("BA_ \"GenMsgCycleTime\"")) {
        fail(name, number, "malformed line: " + line);
      } else if (std::regex_match(line, m, valtype_line)) {
        Message& message = find(static_cast<std::uint32_t>(std::stoul(m[1])));
        bool found = false;
        for (Signal& s : message.signals)
          if (s.name == m[2]) {
            if (m[3] != "1" || s.length != 32) fail(name, number, "only 32-bit float signals are supported");
            s.is_float = found = true;
          }
        if (!found) fail(name, number, "no signal " + std::string(m[2]) + " in " + message.name);
      }
    } catch (const std::logic_error& e) { // stoi/stod on a malformed number
      fail(name, number, std::string("malformed number: ") + e.what());
    }
  }
  for (size_t k = 0; k < messages.size(); ++k) check_layout(messages[k], name, message_lines[k]);
  return messages;
}

std::vector<Message> load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DbcError(path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

} // namespace pta::protocol::dbc
