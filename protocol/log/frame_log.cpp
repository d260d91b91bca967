#include "protocol/log/frame_log.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pta::protocol {
namespace {

std::vector<std::string> tokens_of(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  for (std::string token; in >> token;) tokens.push_back(token);
  return tokens;
}

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

/// A whole token as a non-negative finite number; nullopt otherwise.
std::optional<double> number(const std::string& token) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value) || value < 0.0)
    return std::nullopt;
  return value;
}

/// A whole token as an unsigned integer in `base`; nullopt otherwise.
std::optional<std::uint32_t> integer(std::string_view token, int base) {
  std::uint32_t value = 0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value, base);
  if (error != std::errc() || end != token.data() + token.size() || token.empty()) return std::nullopt;
  return value;
}

bool is_asc_header(std::string_view line) {
  return starts_with(line, "date ") || starts_with(line, "base ") || starts_with(line, "// ") ||
         starts_with(line, "Begin Triggerblock") || starts_with(line, "Begin TriggerBlock") ||
         starts_with(line, "internal events logged") || starts_with(line, "no internal events logged");
}

} // namespace

const char* to_string(FrameLogFormat format) {
  switch (format) {
  case FrameLogFormat::candump: return "candump log";
  case FrameLogFormat::vector_asc: return "Vector ASC";
  case FrameLogFormat::peak_trc: return "PEAK TRC";
  case FrameLogFormat::vector_blf: return "Vector BLF";
  }
  return "?";
}

std::optional<FrameLogFormat> FrameLogReader::tell(std::string_view first_line) {
  if (starts_with(first_line, "LOGG")) return FrameLogFormat::vector_blf;
  const std::string_view first = trimmed(first_line);
  if (starts_with(first, "(")) return FrameLogFormat::candump;
  if (is_asc_header(first)) return FrameLogFormat::vector_asc;
  if (starts_with(first, ";")) return FrameLogFormat::peak_trc;
  return std::nullopt;
}

FrameLogReader::FrameLogReader(std::istream& in, std::string path) : in_(in), path_(std::move(path)) {
  while (read_line() && trimmed(text_).empty()) {}
  const std::optional<FrameLogFormat> format = tell(text_);
  if (!format)
    throw std::runtime_error(path_ + ":" + std::to_string(line_) +
                             ": not a frame log this program reads (candump -l "
                             "'(TIME) IFACE ID#DATA', Vector ASC starting with 'date' or 'base', PEAK TRC starting "
                             "with ';$FILEVERSION')");
  if (*format == FrameLogFormat::vector_blf)
    throw std::runtime_error(path_ +
                             ": a Vector BLF file (binary), which is not read here: convert it to ASC with "
                             "python-can, python3 -m can.logconvert FILE.blf FILE.asc (docs/recording-file.md)");
  format_ = *format;
  pending_ = text_;
}

bool FrameLogReader::read_line() {
  if (!std::getline(in_, text_)) return false;
  ++line_;
  if (!text_.empty() && text_.back() == '\r') text_.pop_back();
  return true;
}

void FrameLogReader::fail(const std::string& why) const {
  throw std::runtime_error(path_ + ":" + std::to_string(line_) + ": " + why);
}

std::optional<LogEntry> FrameLogReader::next() {
  while (true) {
    if (pending_) {
      text_ = *std::exchange(pending_, std::nullopt);
    } else if (!read_line()) {
      return std::nullopt;
    }
    if (trimmed(text_).empty()) continue;
    if (format_ == FrameLogFormat::candump) {
      std::string error;
      if (auto entry = parse_log_line(text_, &error)) return entry;
      fail("not a candump log line: " + error);
    }
    if (auto entry = format_ == FrameLogFormat::vector_asc ? asc_frame() : trc_frame()) return entry;
  }
}

// Vector ASC: "TIME CHANNEL ID[x] Rx|Tx d DLC B0 B1 ... [attributes]" (r for a remote frame), after a header whose
// "base hex|dec timestamps absolute|relative" line says how to read ids, bytes and stamps. Other events (start of
// measurement, statistics, status) are skipped; error frames and CAN FD frames are returned as such.
std::optional<LogEntry> FrameLogReader::asc_frame() {
  const std::string_view line = trimmed(text_);
  if (starts_with(line, "base ")) {
    const std::vector<std::string> t = tokens_of(std::string(line));
    if (t.size() < 4 || (t[1] != "hex" && t[1] != "dec") || t[2] != "timestamps" ||
        (t[3] != "absolute" && t[3] != "relative"))
      fail("an ASC 'base' line must read 'base hex|dec timestamps absolute|relative'");
    asc_decimal_ids_ = t[1] == "dec";
    asc_relative_ = t[3] == "relative";
    return std::nullopt;
  }
  if (is_asc_header(line) || starts_with(line, "End TriggerBlock") || starts_with(line, "End Triggerblock"))
    return std::nullopt;
  const std::vector<std::string> t = tokens_of(std::string(line));
  const std::optional<double> stamp = number(t[0]);
  if (!stamp) fail("not an ASC event: it does not start with a time stamp in s");
  const double time = asc_relative_ ? asc_last_time_ + *stamp : *stamp;
  asc_last_time_ = time;
  LogEntry entry;
  entry.time_us = std::llround(time * 1e6);
  // "TIME CHANNEL ErrorFrame ..." and "TIME CANFD CHANNEL Rx|Tx ...": frames of other kinds, returned for counting.
  if (t.size() >= 3 && integer(t[1], 10) && t[2] == "ErrorFrame") {
    entry.interface = "can" + t[1];
    entry.kind = FrameKind::error;
    return entry;
  }
  if (t.size() >= 3 && t[1] == "CANFD" && integer(t[2], 10)) {
    entry.interface = "can" + t[2];
    entry.kind = FrameKind::fd;
    return entry;
  }
  const bool frame = t.size() >= 5 && integer(t[1], 10) && (t[3] == "Rx" || t[3] == "Tx");
  if (!frame) return std::nullopt; // another event of the log
  const int base = asc_decimal_ids_ ? 10 : 16;
  entry.interface = "can" + t[1];
  std::string_view id = t[2];
  entry.frame.extended = !id.empty() && id.back() == 'x';
  if (entry.frame.extended) id.remove_suffix(1);
  const std::optional<std::uint32_t> value = integer(id, base);
  if (!value || *value > (entry.frame.extended ? 0x1FFFFFFFu : 0x7FFu))
    fail("an ASC frame's id '" + t[2] + "' is not one");
  entry.frame.id = *value;
  if (t[4] == "r") {
    entry.kind = FrameKind::remote;
    return entry;
  }
  if (t[4] != "d" || t.size() < 6) fail("an ASC frame needs 'd DLC BYTES' or 'r' after its direction");
  const std::optional<std::uint32_t> dlc = integer(t[5], 16);
  if (!dlc || *dlc > 8) fail("an ASC frame's DLC '" + t[5] + "' is not 0 to 8");
  if (t.size() < 6 + *dlc) fail("an ASC frame has fewer data bytes than its DLC " + t[5]);
  for (std::uint32_t k = 0; k < *dlc; ++k) {
    const std::optional<std::uint32_t> byte = integer(t[6 + k], base);
    if (!byte || *byte > 0xFF) fail("an ASC frame's data byte '" + t[6 + k] + "' is not one");
    entry.frame.data[k] = static_cast<std::uint8_t>(*byte);
  }
  entry.frame.dlc = static_cast<std::uint8_t>(*dlc);
  return entry;
}

// PEAK TRC. 1.x: "N) OFFSET_MS [Rx|Tx] ID DLC BYTES|RTR"; 2.x: the columns of $COLUMNS (2.0: N O T I d l D), with
// the type DT for a data frame and RR for a remote one. Ids of 8 hex digits are extended. Error records (1.x Error,
// 2.x ER) and CAN FD ones (FD, FB, FE, BI) are returned as such; warnings and events are skipped.
std::optional<LogEntry> FrameLogReader::trc_frame() {
  const std::string_view line = trimmed(text_);
  if (starts_with(line, ";$FILEVERSION=")) {
    const std::string version(line.substr(14));
    if (version.empty() || (version[0] != '1' && version[0] != '2'))
      fail("PEAK TRC version '" + version + "': 1.x and 2.x are read");
    trc_major_ = version[0] - '0';
    if (trc_major_ == 2 && trc_columns_.empty()) trc_columns_ = {"N", "O", "T", "I", "d", "l", "D"};
    return std::nullopt;
  }
  if (starts_with(line, ";$COLUMNS=")) {
    trc_columns_.clear();
    std::istringstream in{std::string(line.substr(10))};
    for (std::string column; std::getline(in, column, ',');) trc_columns_.push_back(column);
    return std::nullopt;
  }
  if (starts_with(line, ";")) return std::nullopt;
  const std::vector<std::string> t = tokens_of(std::string(line));
  std::string offset, type = "DT", id, length;
  size_t data_from = 0;
  if (trc_major_ == 1) {
    size_t k = 1; // after "N)"
    if (t.size() < 4 || t[0].back() != ')') fail("not a PEAK TRC 1.x record 'N) OFFSET [TYPE] ID DLC BYTES'");
    offset = t[k++];
    if (t[k] == "Rx" || t[k] == "Tx") ++k;
    else if (t[k] == "Error") type = "ER", ++k;
    else if (t[k] == "Warng") return std::nullopt;
    if (t.size() < k + 2) fail("a PEAK TRC record without an id and a DLC");
    id = t[k++];
    length = t[k++];
    data_from = k;
  } else {
    size_t k = 0;
    for (const std::string& column : trc_columns_) {
      if (column == "D") {
        data_from = k;
        break;
      }
      if (k >= t.size()) fail("a PEAK TRC record with fewer fields than its $COLUMNS");
      if (column == "O") offset = t[k];
      else if (column == "T") type = t[k];
      else if (column == "I") id = t[k];
      else if (column == "l" || (column == "L" && length.empty())) length = t[k];
      ++k;
    }
  }
  const std::optional<double> milliseconds = number(offset);
  if (!milliseconds) fail("a PEAK TRC record's time offset '" + offset + "' is not a number of ms");
  LogEntry entry;
  entry.time_us = std::llround(*milliseconds * 1e3);
  entry.interface = "trc";
  // Error frames, and CAN FD data, bit-rate-switched and error-state frames: returned for counting; other
  // records (events, status, warnings) skipped.
  if (type == "ER" || type == "FD" || type == "FB" || type == "FE" || type == "BI") {
    entry.kind = type == "ER" ? FrameKind::error : FrameKind::fd;
    return entry;
  }
  if (type != "DT" && type != "RR") return std::nullopt;
  if (trc_major_ == 2 && (id.empty() || length.empty() || data_from == 0))
    fail("a PEAK TRC record without an id, a length or data");
  entry.frame.extended = id.size() == 8;
  const std::optional<std::uint32_t> value = integer(id, 16);
  if (!value || *value > (entry.frame.extended ? 0x1FFFFFFFu : 0x7FFu)) fail("a PEAK TRC record's id '" + id + "'");
  entry.frame.id = *value;
  const std::optional<std::uint32_t> dlc = integer(length, 10);
  if (!dlc || *dlc > 8) fail("a PEAK TRC record's length '" + length + "' is not 0 to 8");
  if (type == "RR" || (data_from < t.size() && t[data_from] == "RTR")) {
    entry.kind = FrameKind::remote;
    return entry;
  }
  if (t.size() < data_from + *dlc) fail("a PEAK TRC record has fewer data bytes than its length " + length);
  for (std::uint32_t k = 0; k < *dlc; ++k) {
    const std::optional<std::uint32_t> byte = integer(t[data_from + k], 16);
    if (!byte || *byte > 0xFF) fail("a PEAK TRC record's data byte '" + t[data_from + k] + "' is not one");
    entry.frame.data[k] = static_cast<std::uint8_t>(*byte);
  }
  entry.frame.dlc = static_cast<std::uint8_t>(*dlc);
  return entry;
}

} // namespace pta::protocol
