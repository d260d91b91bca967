#include "protocol/codec.hpp"

#include <cmath>
#include <cstring>

namespace pta::protocol {
namespace {

std::uint64_t to_bits(const CanFrame& frame) {
  std::uint64_t bits = 0;
  for (int k = 7; k >= 0; --k) bits = bits << 8 | frame.data[static_cast<size_t>(k)];
  return bits;
}

std::uint64_t mask_of(int length) { return length == 64 ? ~0ULL : (1ULL << length) - 1; }

/// Physical value within the signal's DBC range, allowing half a step for the rounding of the raw value.
bool in_range(const SignalSpec& s, double physical) {
  const double slack = s.is_float ? 0.0 : 0.5 * std::abs(s.factor);
  return physical >= s.minimum - slack && physical <= s.maximum + slack;
}

} // namespace

const char* to_string(DecodeStatus status) {
  switch (status) {
  case DecodeStatus::ok: return "ok";
  case DecodeStatus::wrong_id: return "wrong id";
  case DecodeStatus::wrong_length: return "wrong length";
  case DecodeStatus::out_of_range: return "value out of range";
  }
  return "?";
}

bool pack(const MessageSpec& spec, const double* values, CanFrame& frame) {
  std::uint64_t bits = 0;
  for (size_t k = 0; k < spec.signals.size(); ++k) {
    const SignalSpec& s = spec.signals[k];
    const double physical = values[k];
    if (!std::isfinite(physical) || !in_range(s, physical)) return false;
    std::uint64_t raw = 0;
    if (s.is_float) {
      const auto single = static_cast<float>(physical);
      std::uint32_t word = 0;
      std::memcpy(&word, &single, sizeof word);
      raw = word;
    } else {
      const double scaled = std::round((physical - s.offset) / s.factor);
      const double lowest = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
      const double highest = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1.0 : std::ldexp(1.0, s.length) - 1.0;
      if (scaled < lowest || scaled > highest) return false;
      raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(scaled)) & mask_of(s.length);
    }
    bits |= raw << s.start_bit;
  }
  frame.id = spec.id;
  frame.extended = false;
  frame.dlc = static_cast<std::uint8_t>(spec.dlc);
  frame.data = {};
  for (int k = 0; k < spec.dlc; ++k) frame.data[static_cast<size_t>(k)] = static_cast<std::uint8_t>(bits >> (8 * k));
  return true;
}

DecodeStatus unpack(const MessageSpec& spec, const CanFrame& frame, double* values) {
  if (frame.id != spec.id || frame.extended) return DecodeStatus::wrong_id;
  if (frame.dlc != spec.dlc) return DecodeStatus::wrong_length;
  const std::uint64_t bits = to_bits(frame);
  DecodeStatus status = DecodeStatus::ok;
  for (size_t k = 0; k < spec.signals.size(); ++k) {
    const SignalSpec& s = spec.signals[k];
    const std::uint64_t raw = (bits >> s.start_bit) & mask_of(s.length);
    double physical = 0.0;
    if (s.is_float) {
      const auto word = static_cast<std::uint32_t>(raw);
      float single = 0.0F;
      std::memcpy(&single, &word, sizeof single);
      physical = single;
    } else {
      std::int64_t value = static_cast<std::int64_t>(raw);
      if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) != 0) value -= static_cast<std::int64_t>(1ULL << s.length);
      physical = static_cast<double>(value) * s.factor + s.offset;
    }
    values[k] = physical;
    if (!std::isfinite(physical) || !in_range(s, physical)) status = DecodeStatus::out_of_range;
  }
  return status;
}

const MessageSpec* find_message(std::uint32_t id) {
  for (const MessageSpec* spec : all_messages)
    if (spec->id == id) return spec;
  return nullptr;
}

CounterStatus CounterCheck::check(std::uint8_t counter) {
  const int previous = last;
  last = counter;
  if (previous < 0) return CounterStatus::first;
  const int step = (counter - previous + 256) % 256;
  if (step == 1) return CounterStatus::in_sequence;
  if (step == 0) return CounterStatus::repeated;
  missed = step - 1;
  return CounterStatus::jumped;
}

} // namespace pta::protocol
