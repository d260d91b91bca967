#pragma once
// The socketcand TCP protocol's raw mode (docs/background.md section 6): ASCII messages `< ... >` without separators.
//
//   server -> client   < hi >   < ok >   < frame 123 1436509053.249713 DEADBEEF >   < frame 123 0.000000  >
//   client -> server   < open vcan0 >   < rawmode >   < send 123 4 DE AD BE EF >   < echo >
//
// A standard id has 3 hex digits and an extended one 8; in `send` an id of exactly 8 digits is extended. One splitter
// and one set of parsers serve the bus server and the client.

#include "protocol/codec.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace pta::protocol::socketcand {

inline constexpr std::uint16_t default_port = 29536;
/// A message longer than this without its closing '>' is dropped as oversized.
inline constexpr std::size_t max_message_length = 256;

/// Cuts a byte stream into the contents of `< ... >` messages; bytes outside them are garbage.
class MessageSplitter {
public:
  /// Appends bytes; calls on_message(std::string_view body) for each complete message, body without the brackets
  /// and the surrounding spaces.
  template <class OnMessage>
  void feed(std::string_view bytes, OnMessage&& on_message) {
    for (const char c : bytes) {
      if (!inside_) {
        if (c == '<') {
          inside_ = true;
          body_.clear();
        } else if (c != ' ' && c != '\n' && c != '\r' && c != '\t') {
          ++garbage_bytes_;
        }
        continue;
      }
      if (c == '>') {
        inside_ = false;
        on_message(trimmed());
      } else if (c == '<' || body_.size() >= max_message_length) {
        ++oversized_or_broken_;
        inside_ = c == '<';
        body_.clear();
      } else {
        body_ += c;
      }
    }
  }
  [[nodiscard]] std::uint64_t garbage_bytes() const { return garbage_bytes_; }
  [[nodiscard]] std::uint64_t oversized_or_broken() const { return oversized_or_broken_; }

private:
  [[nodiscard]] std::string_view trimmed() const;
  bool inside_ = false;
  std::string body_;
  std::uint64_t garbage_bytes_ = 0;
  std::uint64_t oversized_or_broken_ = 0;
};

/// "send ID DLC B0 ..." from a client; nullopt when malformed (the server ignores it, as socketcand does).
[[nodiscard]] std::optional<CanFrame> parse_send(std::string_view body);
/// "frame ID SECS.USECS DATA" from a server; the time in s goes to *time when given.
[[nodiscard]] std::optional<CanFrame> parse_frame(std::string_view body, double* time = nullptr);
[[nodiscard]] std::string format_send(const CanFrame& frame);
[[nodiscard]] std::string format_frame(const CanFrame& frame, double time);

} // namespace pta::protocol::socketcand
