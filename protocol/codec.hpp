#pragma once
// Encoding and decoding of the DBC's frames (pta_frames.hpp, generated from protocol/pta.dbc), with range and
// counter checks. Never throws and never allocates: the real-time loops call it.

#include "protocol/pta_frames.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <utility>

namespace pta::protocol {

/// A classical CAN frame.
struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  bool extended = false;
  std::array<std::uint8_t, 8> data{};
  bool operator==(const CanFrame&) const = default;
};

enum class DecodeStatus : std::uint8_t {
  ok,
  wrong_id,     ///< the frame is another message
  wrong_length, ///< DLC differs from the DBC's
  out_of_range, ///< a signal lies outside its DBC range (values are still filled in)
};
[[nodiscard]] const char* to_string(DecodeStatus status);

/// std::round of x as an integer, for |x| < 2^52: adding the largest double under one half (with x's sign) and
/// truncating moves a tie and everything beyond it, and nothing else, past the next integer.
[[nodiscard]] [[gnu::always_inline]] inline std::int64_t round_half_away_to_integer(double x) {
  constexpr double below_half = 0.49999999999999994;
  return static_cast<std::int64_t>(x + std::copysign(below_half, x));
}

/// std::round (half away from zero; a zero's sign aside) without a call into libm, which x86-64 needs for it without
/// SSE4.1. The codec's raw values and the recorder's fixed-point text round with it.
[[nodiscard]] [[gnu::always_inline]] inline double round_half_away(double x) {
  if (!(std::abs(x) < 0x1p52)) return x; // already an integer (or not finite)
  return static_cast<double>(round_half_away_to_integer(x));
}

namespace detail {

[[nodiscard]] inline std::uint64_t mask_of(int length) { return length == 64 ? ~0ULL : (1ULL << length) - 1; }

/// Physical value within the signal's DBC range, allowing half a step for the rounding of the raw value.
[[nodiscard]] constexpr bool in_range(const SignalSpec& s, double physical) {
  const double slack = s.is_float ? 0.0 : 0.5 * (s.factor < 0.0 ? -s.factor : s.factor);
  return physical >= s.minimum - slack && physical <= s.maximum + slack;
}

/// ORs one signal's raw value into `bits`; false when the value is not finite or does not fit.
[[nodiscard]] [[gnu::always_inline]] inline bool pack_signal(const SignalSpec& s, double physical,
                                                             std::uint64_t& bits) {
  // in_range refuses NaN, and infinities where the DBC range is finite; an integer signal's raw limits refuse the rest.
  if ((s.is_float && !std::isfinite(physical)) || !in_range(s, physical)) return false;
  std::uint64_t raw = 0;
  if (s.is_float) {
    raw = std::bit_cast<std::uint32_t>(static_cast<float>(physical));
  } else {
    const double quotient = (physical - s.offset) / s.factor;
    const double lowest = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
    const double highest = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1.0 : std::ldexp(1.0, s.length) - 1.0;
    std::int64_t rounded = 0;
    if (s.length <= 52) {
      // The quotient rounds into [lowest, highest] exactly when it lies within half a step of it; the bounds are exact.
      if (!(quotient > lowest - 0.5 && quotient < highest + 0.5)) return false;
      rounded = round_half_away_to_integer(quotient);
    } else {
      const double scaled = round_half_away(quotient);
      if (scaled < lowest || scaled > highest) return false;
      rounded = static_cast<std::int64_t>(scaled);
    }
    raw = static_cast<std::uint64_t>(rounded) & mask_of(s.length);
  }
  bits |= raw << s.start_bit;
  return true;
}

/// Whether a raw value of the signal can decode to a value outside its DBC range: not when every raw value its bits
/// can hold lies within it (counters and flags), so that a decoder unrolled at compile time skips the comparison.
[[nodiscard]] constexpr bool raw_can_leave_range(const SignalSpec& s) {
  if (s.is_float || s.length >= 53) return true;
  const double span = static_cast<double>(1ULL << (s.is_signed ? s.length - 1 : s.length));
  const double lowest = s.is_signed ? -span : 0.0, highest = span - 1.0;
  // Decoding is monotonic in the raw value: the two extremes tell.
  return !in_range(s, lowest * s.factor + s.offset) || !in_range(s, highest * s.factor + s.offset);
}

/// One signal's physical value from the frame's bits; false when it lies outside its DBC range (never, when
/// `check_range` is false: for a signal where raw_can_leave_range is false).
template <bool check_range = true>
[[nodiscard]] [[gnu::always_inline]] inline bool unpack_signal(const SignalSpec& s, std::uint64_t bits,
                                                               double& physical) {
  const std::uint64_t raw = (bits >> s.start_bit) & mask_of(s.length);
  if (s.is_float) {
    physical = std::bit_cast<float>(static_cast<std::uint32_t>(raw));
    return std::isfinite(physical) && in_range(s, physical);
  }
  const int unused = 64 - s.length; // a signed raw value sign-extends through an arithmetic shift
  const auto value = s.is_signed ? static_cast<std::int64_t>(raw << unused) >> unused : static_cast<std::int64_t>(raw);
  physical = static_cast<double>(value) * s.factor + s.offset;
  return !check_range || in_range(s, physical);
}

/// The frame's 8 data bytes as one little-endian word.
[[nodiscard]] inline std::uint64_t to_bits(const CanFrame& frame) {
  static_assert(std::endian::native == std::endian::little, "the word is the data bytes as they lie in memory");
  std::uint64_t bits = 0;
  std::memcpy(&bits, frame.data.data(), 8);
  return bits;
}

/// The signals' bits as the frame's data: bytes beyond the DLC are zero, as the signals leave them.
inline void set_payload(const MessageSpec& spec, std::uint64_t bits, CanFrame& frame) {
  frame.id = spec.id;
  frame.extended = false;
  frame.dlc = static_cast<std::uint8_t>(spec.dlc);
  const std::uint64_t payload = spec.dlc >= 8 ? bits : bits & ((1ULL << (8 * spec.dlc)) - 1);
  std::memcpy(frame.data.data(), &payload, 8);
}

} // namespace detail

/// Generic forms over a MessageSpec; values in signal order, physical units.
[[nodiscard]] bool pack(const MessageSpec& spec, const double* values, CanFrame& frame);
[[nodiscard]] DecodeStatus unpack(const MessageSpec& spec, const CanFrame& frame, double* values);
/// The DBC's message with this id, or nullptr.
[[nodiscard]] const MessageSpec* find_message(std::uint32_t id);
/// Whether pta.dbc names `node` ("Rig", "Controller", "Harness") as the sender of frame `id`. A node that receives a
/// frame of its own ids has someone else on the bus sending them (docs/wire-protocol.md, "Senders").
[[nodiscard]] bool sent_by(std::uint32_t id, std::string_view node);

/// Encodes a message; false (frame untouched) when a value is not finite or outside its DBC range. The same as pack
/// over the message's spec, unrolled at compile time: each signal's factor, offset, place and limits are constants.
template <class M>
[[nodiscard]] bool encode(const M& message, CanFrame& frame) {
  constexpr auto& spec = Message<M>::spec;
  constexpr auto& fields = Message<M>::fields;
  std::uint64_t bits = 0;
  const bool fits = [&]<size_t... k>(std::index_sequence<k...>) {
    return (detail::pack_signal(spec.signals[k], message.*fields[k], bits) && ...);
  }
  (std::make_index_sequence<fields.size()>{});
  if (fits) detail::set_payload(spec, bits, frame);
  return fits;
}

/// Decodes a message: the same as unpack over the message's spec, unrolled at compile time.
template <class M>
[[nodiscard]] DecodeStatus decode(const CanFrame& frame, M& message) {
  constexpr auto& spec = Message<M>::spec;
  constexpr auto& fields = Message<M>::fields;
  if (frame.id != spec.id || frame.extended) return DecodeStatus::wrong_id;
  if (frame.dlc != spec.dlc) return DecodeStatus::wrong_length;
  const std::uint64_t bits = detail::to_bits(frame);
  const bool in_range = [&]<size_t... k>(std::index_sequence<k...>) {
    return (static_cast<int>(detail::unpack_signal<detail::raw_can_leave_range(spec.signals[k])>(spec.signals[k], bits,
                                                                                                 message.*fields[k])) &
            ...) != 0;
  }
  (std::make_index_sequence<fields.size()>{});
  return in_range ? DecodeStatus::ok : DecodeStatus::out_of_range;
}

/// Rolling 8-bit counters: tells a frame in sequence from a repeat or a jump.
enum class CounterStatus : std::uint8_t { first, in_sequence, repeated, jumped };

struct CounterCheck {
  int last = -1;
  /// Frames missed by the last jump.
  int missed = 0;
  CounterStatus check(std::uint8_t counter);
};

} // namespace pta::protocol
