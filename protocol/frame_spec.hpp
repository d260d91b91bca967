#pragma once
// The shape of the generated pta_frames.hpp: one SignalSpec per DBC signal, one MessageSpec per DBC message.

#include <cstdint>
#include <span>

namespace pta::protocol {

struct SignalSpec {
  const char* name;
  int start_bit;
  int length;
  bool is_signed;
  bool is_float;
  double factor, offset;
  double minimum, maximum; ///< physical range
  const char* unit;
};

struct MessageSpec {
  std::uint32_t id;
  const char* name;
  int dlc;
  std::span<const SignalSpec> signals;
  const char* sender; ///< the DBC's transmitter: Rig, Controller or Harness; no other node sends this frame
};

/// Specialised for every message struct in pta_frames.hpp: `spec` and `fields` (member pointers in signal order).
template <class M>
struct Message;

} // namespace pta::protocol
