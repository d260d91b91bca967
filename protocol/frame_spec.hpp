#pragma once
// The shape of the generated pta_frames.hpp: one SignalSpec per DBC signal, one MessageSpec per DBC message.

#include <cstdint>
#include <span>

namespace pta::protocol {

/// A named raw value of a signal (the DBC's VAL_ table).
struct ValueName {
  std::int64_t raw;
  const char* name;
};

struct SignalSpec {
  const char* name;
  int start_bit;
  int length;
  bool is_signed;
  bool is_float;
  double factor, offset;
  double minimum, maximum; ///< physical range
  const char* unit;
  std::span<const ValueName> values; ///< empty: the signal is a number, not an enumeration
};

struct MessageSpec {
  std::uint32_t id;
  const char* name;
  int dlc;
  std::span<const SignalSpec> signals;
  const char* sender; ///< the DBC's transmitter: Rig, Controller or Harness; no other node sends this frame
  double cycle_time;  ///< s, the DBC's GenMsgCycleTime at the nominal 1 ms sensor period; 0: sent on events
};

/// Specialised for every message struct in pta_frames.hpp: `spec` and `fields` (member pointers in signal order).
template <class M>
struct Message;

} // namespace pta::protocol
