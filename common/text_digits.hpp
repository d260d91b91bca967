#pragma once
// Digit tables and a fixed-width digit writer for the recorders' hand-formatted text (candump lines, CSV rows): a
// run writes several lines and a row of numbers per emulated millisecond.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

namespace pta::common {

/// The shortest text that reads back as exactly `value` (std::to_chars): for numbers that cross a process boundary.
[[nodiscard]] inline std::string exact_text(double value) {
  char text[32];
  return {text, std::to_chars(text, text + sizeof text, value).ptr};
}

/// The finite number `text` holds exactly and wholly (std::from_chars; CLI11's own reading goes through long double
/// and can round twice), nullopt for anything else ("nan", "1e400", "3 m").
[[nodiscard]] inline std::optional<double> exact_number(std::string_view text) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

inline constexpr char hex_digits[] = "0123456789ABCDEF";

/// The two hex digits of every byte: a data byte is one copy.
inline constexpr auto hex_pairs = [] {
  std::array<std::array<char, 2>, 256> pairs{};
  for (size_t b = 0; b < 256; ++b) pairs[b] = {hex_digits[b >> 4], hex_digits[b & 0xF]};
  return pairs;
}();

/// The two decimal digits of 0 to 99.
inline constexpr auto decimal_pairs = [] {
  std::array<std::array<char, 2>, 100> pairs{};
  for (size_t n = 0; n < 100; ++n) pairs[n] = {static_cast<char>('0' + n / 10), static_cast<char>('0' + n % 10)};
  return pairs;
}();

/// 10^n.
template <int n>
inline constexpr std::uint64_t power_of_ten = 10 * power_of_ten<n - 1>;
template <>
inline constexpr std::uint64_t power_of_ten<0> = 1;

/// The `count` decimal digits of `value` < 10^count, zero-padded, at `out`; returns the end. Split in halves, so
/// that the divisions of the two halves do not wait for each other.
template <int count>
char* put_decimal_digits(char* out, std::uint32_t value) {
  if constexpr (count == 1) {
    *out = static_cast<char>('0' + value);
  } else if constexpr (count == 2) {
    std::memcpy(out, decimal_pairs[value].data(), 2);
  } else {
    constexpr int low = count / 2;
    constexpr auto divisor = static_cast<std::uint32_t>(power_of_ten<low>);
    put_decimal_digits<count - low>(out, value / divisor);
    put_decimal_digits<low>(out + count - low, value % divisor);
  }
  return out + count;
}

/// `value` in decimal without leading zeros at `out` (room for 20 characters); returns the end. Small values, the
/// recorders' usual ones, without to_chars.
inline char* put_decimal(char* out, std::uint64_t value) {
  if (value < 10) return put_decimal_digits<1>(out, static_cast<std::uint32_t>(value));
  if (value < 100) return put_decimal_digits<2>(out, static_cast<std::uint32_t>(value));
  if (value < 1000) return put_decimal_digits<3>(out, static_cast<std::uint32_t>(value));
  if (value < 10000) return put_decimal_digits<4>(out, static_cast<std::uint32_t>(value));
  if (value < 100000) return put_decimal_digits<5>(out, static_cast<std::uint32_t>(value));
  if (value < 1000000) return put_decimal_digits<6>(out, static_cast<std::uint32_t>(value));
  return std::to_chars(out, out + 20, value).ptr;
}

} // namespace pta::common
