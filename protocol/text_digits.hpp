#pragma once
// Digit tables and a fixed-width digit writer for the recorders' hand-formatted text (candump lines, CSV rows): a
// run writes several lines and a row of numbers per emulated millisecond.

#include <array>
#include <cstdint>
#include <cstring>

namespace pta::protocol {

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

/// The last `count` decimal digits of `value`, zero-padded, at `out`; returns the end. Two digits per division.
template <int count>
char* put_decimal_digits(char* out, std::uint32_t value) {
  char* digit = out + count;
  for (int k = 0; k + 2 <= count; k += 2, value /= 100) {
    digit -= 2;
    std::memcpy(digit, decimal_pairs[value % 100].data(), 2);
  }
  if constexpr (count % 2 != 0) *--digit = static_cast<char>('0' + value % 10);
  return out + count;
}

} // namespace pta::protocol
