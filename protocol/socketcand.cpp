#include "protocol/socketcand.hpp"

#include "protocol/log/candump_log.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace pta::protocol::socketcand {
namespace {

std::string_view next_word(std::string_view& rest) {
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  const size_t end = rest.find(' ');
  const std::string_view word = rest.substr(0, end);
  rest.remove_prefix(end == std::string_view::npos ? rest.size() : end);
  return word;
}

template <class Integer>
bool hex(std::string_view text, Integer& value) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
  return error == std::errc() && end == text.data() + text.size();
}

bool parse_id(std::string_view text, CanFrame& frame) {
  if (text.size() > 8 || !hex(text, frame.id)) return false;
  frame.extended = text.size() == 8;
  return frame.extended ? frame.id <= 0x1FFFFFFF : frame.id <= 0x7FF;
}

} // namespace

std::string_view MessageSplitter::trimmed() const {
  std::string_view body = body_;
  while (!body.empty() && body.front() == ' ') body.remove_prefix(1);
  while (!body.empty() && body.back() == ' ') body.remove_suffix(1);
  return body;
}

std::optional<CanFrame> parse_send(std::string_view body) {
  if (next_word(body) != "send") return std::nullopt;
  CanFrame frame;
  if (!parse_id(next_word(body), frame)) return std::nullopt;
  unsigned dlc = 0;
  if (!hex(next_word(body), dlc) || dlc > 8) return std::nullopt;
  frame.dlc = static_cast<std::uint8_t>(dlc);
  for (unsigned k = 0; k < dlc; ++k) {
    const std::string_view byte = next_word(body);
    unsigned value = 0;
    if (byte.size() > 2 || !hex(byte, value)) return std::nullopt;
    frame.data[k] = static_cast<std::uint8_t>(value);
  }
  if (!next_word(body).empty()) return std::nullopt; // more bytes than the DLC says
  return frame;
}

std::optional<CanFrame> parse_frame(std::string_view body, double* time) {
  if (next_word(body) != "frame") return std::nullopt;
  CanFrame frame;
  if (!parse_id(next_word(body), frame)) return std::nullopt;
  const std::string_view stamp = next_word(body);
  double seconds = 0.0;
  const auto [end, error] = std::from_chars(stamp.data(), stamp.data() + stamp.size(), seconds);
  if (error != std::errc() || end != stamp.data() + stamp.size() || !(seconds >= 0.0 && seconds <= max_timestamp))
    return std::nullopt;
  const std::string_view data = next_word(body);
  if (data.size() % 2 != 0 || data.size() > 16 || !next_word(body).empty()) return std::nullopt;
  for (size_t k = 0; k < data.size(); k += 2) {
    unsigned value = 0;
    if (!hex(data.substr(k, 2), value)) return std::nullopt;
    frame.data[k / 2] = static_cast<std::uint8_t>(value);
  }
  frame.dlc = static_cast<std::uint8_t>(data.size() / 2);
  if (time != nullptr) *time = seconds;
  return frame;
}

std::string format_send(const CanFrame& frame) {
  char text[64];
  int length = std::snprintf(text, sizeof text, frame.extended ? "< send %08X %u" : "< send %03X %u", frame.id,
                             static_cast<unsigned>(frame.dlc));
  for (int k = 0; k < frame.dlc && k < 8; ++k)
    length += std::snprintf(text + length, sizeof text - static_cast<size_t>(length), " %02X",
                            frame.data[static_cast<size_t>(k)]);
  return std::string(text, static_cast<size_t>(length)) + " >";
}

std::string format_frame(const CanFrame& frame, double time) {
  char text[80];
  int length = std::snprintf(text, sizeof text, frame.extended ? "< frame %08X %s " : "< frame %03X %s ", frame.id,
                             format_timestamp(time).c_str());
  for (int k = 0; k < frame.dlc && k < 8; ++k)
    length += std::snprintf(text + length, sizeof text - static_cast<size_t>(length), "%02X",
                            frame.data[static_cast<size_t>(k)]);
  return std::string(text, static_cast<size_t>(length)) + " >";
}

} // namespace pta::protocol::socketcand
