#pragma once
// One interface for every way onto the bus, chosen by a string whose scheme names a row of transport_kinds():
// socketcan:IFACE, socketcand://HOST:PORT/CHANNEL, inproc:NAME. Help texts, errors and docs are made from the rows.
//
// Like a CAN controller, a node does not receive its own frames; every other node on the bus does. A transport is
// used from one thread.

#include "protocol/codec.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace pta::protocol {

class Transport {
public:
  virtual ~Transport() = default;
  /// Hands a frame to the bus; false once the transport has failed or closed (see error()).
  virtual bool send(const CanFrame& frame) = 0;
  /// The next frame from another node, waiting up to `timeout`; nullopt on timeout or when closed.
  virtual std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) = 0;
  /// Why the transport closed, empty while it works.
  [[nodiscard]] virtual std::string error() const = 0;
  /// Input the transport could not read as a frame (garbage, malformed messages), counted.
  [[nodiscard]] virtual std::uint64_t malformed_input() const = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// How a transport waits for frames.
struct TransportOptions {
  /// Before blocking in receive, poll for up to this long. A lockstep peer with a core of its own answers within
  /// microseconds, while a blocking wait costs a process wake-up (20-30 us on a VM); on a machine with fewer cores
  /// than busy nodes it steals the core the answer needs. The transports that work in their caller's thread honour
  /// it (socketcand client, hosted bus); 0 blocks at once.
  std::chrono::duration<double> busy_poll{0.0}; ///< s
};

/// Calls `ready()` until it is true, `busy_poll` has passed or `deadline` is reached; the last `ready()`.
template <class Ready>
bool busy_wait(std::chrono::duration<double> busy_poll, std::chrono::steady_clock::time_point deadline, Ready ready) {
  if (busy_poll.count() <= 0.0) return ready();
  const auto end = std::min(deadline, std::chrono::steady_clock::now() +
                                          std::chrono::duration_cast<std::chrono::nanoseconds>(busy_poll));
  while (!ready())
    if (std::chrono::steady_clock::now() >= end) return ready();
  return true;
}

/// One way onto the bus: a spec is its scheme followed by its address. No member has a default, so that a row of the
/// table that leaves one out does not compile (-Wmissing-field-initializers, -Werror).
struct TransportKind {
  std::string_view scheme;      ///< the spec's prefix: "socketcan:"
  std::string_view address;     ///< what follows it, in words: "IFACE"
  std::string_view description; ///< what it is, for help texts and docs
  bool between_processes;       ///< can carry a bus shared by processes (inproc cannot)
  /// Opens it at `address`; throws std::invalid_argument for a bad address, std::runtime_error when it cannot connect.
  std::unique_ptr<Transport> (*open)(const std::string& address, const TransportOptions& options);
};

/// Every transport, in the order help texts name them.
[[nodiscard]] std::span<const TransportKind> transport_kinds();
/// The kind whose scheme begins `spec`; nullptr when none does.
[[nodiscard]] const TransportKind* find_transport_kind(std::string_view spec);

/// The specs the transports take, "socketcan:IFACE, socketcand://HOST:PORT/CHANNEL or inproc:NAME"; with
/// `between_processes_only`, those that can carry a bus shared by processes.
[[nodiscard]] std::string transport_syntax(bool between_processes_only = false);

/// Each spec with what it is, "socketcan:IFACE: a CAN_RAW socket ...; ...; inproc:NAME: ...": --transport's help.
[[nodiscard]] std::string transport_help();

/// Opens a transport; throws std::invalid_argument for a bad spec and std::runtime_error when it cannot connect.
[[nodiscard]] std::unique_ptr<Transport> open_transport(const std::string& spec, const TransportOptions& options = {});

} // namespace pta::protocol
