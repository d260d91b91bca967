#include "protocol/log/candump_log.hpp"

#include "common/text_digits.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>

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

namespace {

/// Characters of "SECONDS.MICROS" at their longest: a signed 64-bit count of seconds, the point and six decimals.
constexpr size_t timestamp_room = 20 + 1 + 6;
/// Characters of "(SECONDS.MICROS) INTERFACE " besides the interface: the parentheses and two spaces.
constexpr size_t log_prefix_room = timestamp_room + 4;

/// Whole seconds and microseconds of a timestamp, rounded to the microsecond.
std::pair<long long, long long> split_timestamp(double time) {
  time = time > 0.0 ? std::min(time, max_timestamp) : 0.0; // the conversions below are defined only in range
  const double seconds = std::floor(time);
  auto micros = static_cast<long long>(round_half_away_to_integer((time - seconds) * 1e6)); // in [0, 1e6]
  auto whole = static_cast<long long>(seconds);
  if (micros == 1000000) {
    ++whole;
    micros = 0;
  }
  return {whole, micros};
}

/// "SECONDS.MICROS" at `out`; returns the end. Hand-formatted: the recorder writes several lines per emulated ms.
char* put_timestamp(char* out, char* end, double time) {
  const auto [whole, micros] = split_timestamp(time);
  // The seconds end 7 characters before `end`, leaving room for ".MICROS" (GCC sees the bound under LTO).
  out =
      whole >= 0 ? common::put_decimal(out, static_cast<std::uint64_t>(whole)) : std::to_chars(out, end - 7, whole).ptr;
  *out++ = '.';
  return common::put_decimal_digits<6>(out, static_cast<std::uint32_t>(micros));
}

} // namespace

std::string format_timestamp(double time) {
  char text[timestamp_room];
  return {text, put_timestamp(text, text + sizeof text, time)};
}

namespace {

/// "(SECONDS.MICROS) INTERFACE " at `out` (room for log_prefix_room + interface.size() characters); returns the end.
char* put_log_prefix(char* out, double time, std::string_view interface) {
  *out++ = '(';
  out = put_timestamp(out, out + timestamp_room, time);
  *out++ = ')';
  *out++ = ' ';
  out = std::copy(interface.begin(), interface.end(), out);
  *out++ = ' ';
  return out;
}

/// "ID#DATA" at `out` (room for 25 characters); returns the end.
char* put_frame_text(char* out, const CanFrame& frame) {
  if (frame.extended) {
    for (int shift = 28; shift >= 0; shift -= 4) *out++ = common::hex_digits[(frame.id >> shift) & 0xF];
  } else {
    out[0] = common::hex_digits[(frame.id >> 8) & 0xF];
    std::memcpy(out + 1, common::hex_pairs[frame.id & 0xFF].data(), 2);
    out += 3;
  }
  *out++ = '#';
  // All 8 bytes unrolled, then the end after the DLC's: a loop to the DLC would branch per byte.
  for (size_t k = 0; k < 8; ++k) std::memcpy(out + 2 * k, common::hex_pairs[frame.data[k]].data(), 2);
  return out + 2 * std::min<size_t>(frame.dlc, 8);
}

} // namespace

std::string format_log_line(double time, std::string_view interface, const CanFrame& frame) {
  std::string line(64 + interface.size(), '\0');
  line.resize(static_cast<size_t>(put_frame_text(put_log_prefix(line.data(), time, interface), frame) - line.data()));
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
  // The whole stamp, its micros included: the writer clamps to max_timestamp, so 1e10 s and 2 ms would come back 1e10.
  constexpr auto latest_us = static_cast<long long>(max_timestamp) * 1'000'000;
  if (static_cast<double>(whole) > max_timestamp || whole * 1'000'000 + micros > latest_us)
    return refuse(error, "timestamp beyond 1e10 s");
  entry.time_us = whole * 1'000'000 + micros;
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return refuse(error, "no interface after the timestamp");
  rest.remove_prefix(1);
  const size_t space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos) return refuse(error, "no frame after the interface");
  entry.interface = std::string(rest.substr(0, space));
  std::string_view frame = rest.substr(space + 1);
  // can-utils' asc2log and python-can's writer end a line in the direction, " R" (received) or " T" (sent by the
  // logging node): both are frames on the bus.
  if (const size_t flag = frame.find(' '); flag != std::string_view::npos) {
    if (const std::string_view direction = frame.substr(flag + 1); direction != "R" && direction != "T")
      return refuse(error, "after the frame only a direction, R or T, may follow");
    frame = frame.substr(0, flag);
  }
  const size_t hash = frame.find('#');
  if (hash != 3 && hash != 8) return refuse(error, "id must have 3 (standard) or 8 (extended) hex digits before '#'");
  // CAN FD (can-utils' "ID##FLAGS DATA"): not a frame of the rig's protocol, counted by whoever reads the log.
  if (frame.substr(hash).starts_with("##")) {
    entry.kind = FrameKind::fd;
    return entry;
  }
  std::uint32_t id = 0;
  for (size_t k = 0; k < hash; ++k) {
    const int digit = hex_digit(frame[k]);
    if (digit < 0) return refuse(error, "id is not hexadecimal");
    id = id << 4 | static_cast<std::uint32_t>(digit);
  }
  entry.frame.extended = hash == 8;
  // An error frame: SocketCAN's CAN_ERR_FLAG in the id, the error class below it, its data the details.
  if (constexpr std::uint32_t error_flag = 0x20000000;
      entry.frame.extended && (id & error_flag) != 0 && id <= 0x3FFFFFFF) {
    entry.kind = FrameKind::error;
    return entry;
  }
  if (entry.frame.extended ? id > 0x1FFFFFFF : id > 0x7FF) return refuse(error, "id out of range");
  entry.frame.id = id;
  std::string_view data = frame.substr(hash + 1);
  if (data == "R") {
    entry.kind = FrameKind::remote;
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

LogWriter::LogWriter(const std::string& path, std::string_view interface, double time_origin, common::Encoding encoding)
    : file_(path, encoding), path_(path), interface_(interface), time_origin_(time_origin),
      prefix_(std::max(prefix_copy, log_prefix_room + interface.size())) {
  // Room for the longest line, with a prefix copied whole.
  buffer_.resize(std::max(buffer_size, prefix_.size() + frame_text_room));
}

LogWriter::~LogWriter() { flush(); }

void LogWriter::flush() {
  file_.append({buffer_.data(), used_});
  used_ = 0;
  last_flush_ = std::chrono::steady_clock::now();
}

void LogWriter::close() {
  flush();
  file_.finish();
}

void LogWriter::write(double time, const CanFrame& frame) {
  if (time != prefix_time_) { // a period's frames share "(TIME) INTERFACE "
    prefix_time_ = time;
    prefix_size_ =
        static_cast<size_t>(put_log_prefix(prefix_.data(), time_origin_ + time, interface_) - prefix_.data());
  }
  if (used_ + prefix_.size() + frame_text_room > buffer_.size()) flush();
  char* out = buffer_.data() + used_;
  // A fixed-size copy is a few moves; one of prefix_size_ bytes would be a call.
  if (prefix_size_ <= prefix_copy) std::memcpy(out, prefix_.data(), prefix_copy);
  else std::memcpy(out, prefix_.data(), prefix_size_);
  out = put_frame_text(out + prefix_size_, frame);
  *out++ = '\n';
  used_ = static_cast<size_t>(out - buffer_.data());
  if (++unflushed_ % 64 != 0) return; // the clock every 64 lines, not every line
  if (std::chrono::steady_clock::now() - last_flush_ >= flush_interval) flush();
}

} // namespace pta::protocol
