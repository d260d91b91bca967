#pragma once
// Encoding and decoding of the DBC's frames (pta_frames.hpp, generated from protocol/pta.dbc), with range and
// counter checks. Never throws and never allocates: the real-time loops call it.

#include "protocol/pta_frames.hpp"

#include <array>
#include <cstdint>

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

/// Generic forms over a MessageSpec; values in signal order, physical units.
[[nodiscard]] bool pack(const MessageSpec& spec, const double* values, CanFrame& frame);
[[nodiscard]] DecodeStatus unpack(const MessageSpec& spec, const CanFrame& frame, double* values);
/// The DBC's message with this id, or nullptr.
[[nodiscard]] const MessageSpec* find_message(std::uint32_t id);

/// Encodes a message; false (frame untouched) when a value is not finite or outside its DBC range.
template <class M>
[[nodiscard]] bool encode(const M& message, CanFrame& frame) {
  constexpr auto& fields = Message<M>::fields;
  std::array<double, fields.size()> values{};
  for (size_t k = 0; k < fields.size(); ++k) values[k] = message.*fields[k];
  return pack(Message<M>::spec, values.data(), frame);
}

template <class M>
[[nodiscard]] DecodeStatus decode(const CanFrame& frame, M& message) {
  constexpr auto& fields = Message<M>::fields;
  std::array<double, fields.size()> values{};
  const DecodeStatus status = unpack(Message<M>::spec, frame, values.data());
  if (status == DecodeStatus::ok || status == DecodeStatus::out_of_range)
    for (size_t k = 0; k < fields.size(); ++k) message.*fields[k] = values[k];
  return status;
}

/// Rolling 8-bit counters: tells a frame in sequence from a repeat or a jump.
enum class CounterStatus : std::uint8_t { first, in_sequence, repeated, jumped };

struct CounterCheck {
  int last = -1;
  /// Frames missed by the last jump.
  int missed = 0;
  CounterStatus check(std::uint8_t counter);
};

/// TestControl commands (test mode only): reset (argument: the relative pressure in Pa to rest at); in lockstep, the
/// harness's answer to sensor frame `argument`, and its start signal (the run begins once the controller and the
/// harness are there; a controller that sees it knows the sensor counter is the run's only clock).
enum class TestCommand : std::uint8_t { reset = 1, lockstep_answer = 2, lockstep_start = 3 };

} // namespace pta::protocol
