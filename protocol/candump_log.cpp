#include "protocol/candump_log.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace pta::protocol {
namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::optional<LogEntry> refuse(std::string* error, const char* why) {
  if (error != nullptr) *error = why;
  return std::nullopt;
}

} // namespace

std::string format_timestamp(double time) {
  const double seconds = std::floor(time);
  auto micros = static_cast<long long>(std::llround((time - seconds) * 1e6));
  auto whole = static_cast<long long>(seconds);
  if (micros == 1000000) {
    ++whole;
    micros = 0;
  }
  char text[40];
  std::snprintf(text, sizeof text, "%lld.%06lld", whole, micros);
  return text;
}

std::string format_log_line(double time, std::string_view interface, const CanFrame& frame) {
  std::string line = "(" + format_timestamp(time) + ") ";
  line += interface;
  char id[16];
  std::snprintf(id, sizeof id, frame.extended ? " %08X#" : " %03X#", frame.id);
  line += id;
  static constexpr char digits[] = "0123456789ABCDEF";
  for (int k = 0; k < frame.dlc && k < 8; ++k) {
    line += digits[frame.data[static_cast<size_t>(k)] >> 4];
    line += digits[frame.data[static_cast<size_t>(k)] & 0xF];
  }
  return line;
}

std::optional<LogEntry> parse_log_line(std::string_view line, std::string* error) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  LogEntry entry;
  if (line.size() < 4 || line.front() != '(') return refuse(error, "does not start with '(TIMESTAMP)'");
  const size_t close = line.find(')');
  if (close == std::string_view::npos) return refuse(error, "timestamp not closed by ')'");
  const std::string_view stamp = line.substr(1, close - 1);
  const size_t dot = stamp.find('.');
  if (dot == std::string_view::npos || stamp.size() - dot - 1 != 6) return refuse(error, "timestamp needs 6 decimals");
  long long whole = 0, micros = 0;
  if (std::from_chars(stamp.data(), stamp.data() + dot, whole).ptr != stamp.data() + dot ||
      std::from_chars(stamp.data() + dot + 1, stamp.data() + stamp.size(), micros).ptr != stamp.data() + stamp.size() ||
      whole < 0 || micros < 0)
    return refuse(error, "timestamp is not a number");
  entry.time = static_cast<double>(whole) + static_cast<double>(micros) * 1e-6;
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return refuse(error, "no interface after the timestamp");
  rest.remove_prefix(1);
  const size_t space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos) return refuse(error, "no frame after the interface");
  entry.interface = std::string(rest.substr(0, space));
  std::string_view frame = rest.substr(space + 1);
  const size_t hash = frame.find('#');
  if (hash != 3 && hash != 8) return refuse(error, "id must have 3 (standard) or 8 (extended) hex digits before '#'");
  std::uint32_t id = 0;
  for (size_t k = 0; k < hash; ++k) {
    const int digit = hex_digit(frame[k]);
    if (digit < 0) return refuse(error, "id is not hexadecimal");
    id = id << 4 | static_cast<std::uint32_t>(digit);
  }
  entry.frame.extended = hash == 8;
  if (entry.frame.extended ? id > 0x1FFFFFFF : id > 0x7FF) return refuse(error, "id out of range");
  entry.frame.id = id;
  std::string_view data = frame.substr(hash + 1);
  if (data == "R") {
    entry.remote = true;
    return entry;
  }
  if (data.size() % 2 != 0 || data.size() > 16) return refuse(error, "data must be 0 to 8 bytes of 2 hex digits");
  for (size_t k = 0; k < data.size(); k += 2) {
    const int high = hex_digit(data[k]), low = hex_digit(data[k + 1]);
    if (high < 0 || low < 0) return refuse(error, "data is not hexadecimal");
    entry.frame.data[k / 2] = static_cast<std::uint8_t>(high << 4 | low);
  }
  entry.frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  return entry;
}

LogWriter::LogWriter(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (file_ == nullptr) throw std::runtime_error(path + ": cannot be opened for writing");
}

LogWriter::~LogWriter() { std::fclose(file_); }

void LogWriter::write(double time, std::string_view interface, const CanFrame& frame) {
  const std::string line = format_log_line(time, interface, frame);
  std::fputs(line.c_str(), file_);
  std::fputc('\n', file_);
  std::fflush(file_);
}

} // namespace pta::protocol
