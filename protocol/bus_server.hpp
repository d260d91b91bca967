#pragma once
// A virtual CAN bus that speaks the socketcand protocol (socketcand.hpp): every frame one client sends reaches every
// other client on the same channel, as on a CAN bus. Tolerates python-can 4.1.0's quirks (NOTES.md section 6):
// each handshake reply is its own write, TCP_NODELAY, no frames before rawmode is answered, one frame per write.

#include "protocol/socketcand.hpp"
#include "protocol/transport.hpp"

#include "protocol/asio.hpp"

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace pta::protocol {

struct BusCounters {
  std::atomic<std::uint64_t> frames{0};          ///< frames received from clients
  std::atomic<std::uint64_t> malformed{0};       ///< messages that were not a valid command or frame
  std::atomic<std::uint64_t> garbage_bytes{0};   ///< bytes outside `< ... >`
  std::atomic<std::uint64_t> dropped{0};         ///< messages not delivered to a client that stopped reading
  std::atomic<std::uint64_t> disconnected{0};    ///< clients closed for not reading (a full queue, drop after drop)
  std::atomic<std::uint64_t> clients{0};         ///< clients connected now
};

/// Writes `port` to `path` in one rename, so that a reader never sees half a number.
void write_port_file(const std::string& path, std::uint16_t port);

class BusServer {
public:
  /// Listens on address:port (port 0: any free port, see port()); `channels` are the bus names clients may open.
  BusServer(boost::asio::io_context& io, const std::string& address, std::uint16_t port,
            std::vector<std::string> channels);
  ~BusServer();
  [[nodiscard]] std::uint16_t port() const;
  /// Whether only this host can reach the bus. Any client may send any frame, the valve's included
  /// (docs/wire-protocol.md), so the programs warn when it is not.
  [[nodiscard]] bool loopback_only() const;
  [[nodiscard]] const BusCounters& counters() const { return counters_; }
  /// A node in the server's own process on `channel`: `receive` gets every client's frame on it.
  void attach_local(std::string channel, std::function<void(const CanFrame&)> receive);
  /// A frame from the local node to every client on its channel.
  void send_local(const CanFrame& frame);
  /// True while some client has frames queued for it.
  [[nodiscard]] bool writing() const;

  class Session;

private:
  void accept_next();
  /// To every client on `channel` but `from` (nullptr: the local node sent it), and to the local node.
  void deliver(const Session* from, const std::string& channel, const CanFrame& frame);

  boost::asio::ip::tcp::acceptor acceptor_;
  std::set<std::string> channels_;
  std::set<std::shared_ptr<Session>> sessions_;
  BusCounters counters_;
  std::string local_channel_;
  std::function<void(const CanFrame&)> local_receive_;
  friend class Session;
};

/// A bus served from this process with the process as one of its nodes (`pta-emulator --serve-bus`): the node's
/// frames go straight into the clients' sockets and theirs straight to it, half the socket hops of a separate
/// pta-bus. The node's thread runs the server: the server serves while the node sends or receives, so a node must
/// keep calling receive (with a zero timeout, if need be) as every node here does each period.
class HostedBus final : public Transport {
public:
  HostedBus(const std::string& address, std::uint16_t port, const std::string& channel,
            const TransportOptions& options = {});
  ~HostedBus() override;
  HostedBus(const HostedBus&) = delete;
  HostedBus& operator=(const HostedBus&) = delete;
  [[nodiscard]] std::uint16_t port() const { return server_.port(); }
  [[nodiscard]] const BusCounters& counters() const { return server_.counters(); }

  bool send(const CanFrame& frame) override;
  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override;
  [[nodiscard]] std::string error() const override { return {}; }
  [[nodiscard]] std::uint64_t malformed_input() const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] bool loopback_only() const { return server_.loopback_only(); }

private:
  boost::asio::io_context io_;
  BusServer server_;
  std::string address_, channel_;
  TransportOptions options_;
  std::deque<CanFrame> received_;
  std::uint64_t overflowed_ = 0; ///< clients' frames dropped because the node stopped reading
};

} // namespace pta::protocol
