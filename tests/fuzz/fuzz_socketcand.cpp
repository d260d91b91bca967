// The socketcand parser, as the bus server and every client run it on bytes from the network: the splitter, then the
// send and frame parsers on each message. A frame parsed is formatted and parsed back to the same frame.

#include "protocol/socketcand.hpp"

#include <cstdlib>
#include <string_view>

using namespace pta::protocol;

namespace {

bool same(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.dlc != b.dlc) return false;
  for (int k = 0; k < a.dlc && k < 8; ++k)
    if (a.data[static_cast<size_t>(k)] != b.data[static_cast<size_t>(k)]) return false;
  return true;
}

/// The one message of `text` (a formatted `< ... >`), parsed by `parse`.
template <class Parse>
std::optional<CanFrame> reparse(const std::string& text, Parse parse) {
  socketcand::MessageSplitter splitter;
  std::optional<CanFrame> out;
  splitter.feed(text, [&](std::string_view body) { out = parse(body); });
  return out;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  socketcand::MessageSplitter splitter;
  splitter.feed(std::string_view(reinterpret_cast<const char*>(data), size), [](std::string_view body) {
    if (const auto frame = socketcand::parse_send(body)) {
      const auto back =
          reparse(socketcand::format_send(*frame), [](std::string_view b) { return socketcand::parse_send(b); });
      if (!back || !same(*back, *frame)) std::abort();
    }
    double time = 0.0;
    if (const auto frame = socketcand::parse_frame(body, &time)) {
      const auto back = reparse(socketcand::format_frame(*frame, time),
                                [](std::string_view b) { return socketcand::parse_frame(b); });
      if (!back || !same(*back, *frame)) std::abort();
    }
  });
  return 0;
}
