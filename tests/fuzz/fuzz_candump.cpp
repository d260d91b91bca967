// The candump log reader (frames.log, canplayer files): each line parsed; a line that parses is formatted and parsed
// back to the same time (to the microsecond), interface and frame.

#include "protocol/log/candump_log.hpp"

#include <cmath>
#include <cstdlib>
#include <string_view>

using namespace pta::protocol;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    std::string error;
    if (const auto entry = parse_log_line(text.substr(start, end - start), &error);
        entry && entry->kind == FrameKind::data) {
      const auto back = parse_log_line(format_log_line(entry->seconds(), entry->interface, entry->frame));
      // The writer takes seconds as a double: exact to the microsecond below 2^31 s (the year 2038), within 2 us up
      // to max_timestamp.
      const std::int64_t slack = entry->time_us < (std::int64_t{1} << 31) * 1'000'000 ? 0 : 2;
      if (!back || back->interface != entry->interface || !(back->frame == entry->frame) ||
          std::abs(back->time_us - entry->time_us) > slack)
        std::abort();
    } else if (!entry && error.empty()) {
      std::abort(); // a refused line says why
    }
    start = end + 1;
  }
  return 0;
}
