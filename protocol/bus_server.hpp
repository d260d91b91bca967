#pragma once
// A virtual CAN bus that speaks the socketcand protocol (socketcand.hpp): every frame one client sends reaches every
// other client on the same channel, as on a CAN bus. Tolerates python-can 4.1.0's quirks (NOTES.md section 6):
// each handshake reply is its own write, TCP_NODELAY, no frames before rawmode is answered, one frame per write.

#include "protocol/socketcand.hpp"

#include "protocol/asio.hpp"

#include <atomic>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace pta::protocol {

struct BusCounters {
  std::atomic<std::uint64_t> frames{0};          ///< frames received from clients
  std::atomic<std::uint64_t> malformed{0};       ///< messages that were not a valid command or frame
  std::atomic<std::uint64_t> garbage_bytes{0};   ///< bytes outside `< ... >`
  std::atomic<std::uint64_t> dropped{0};         ///< frames not delivered to a client that stopped reading
  std::atomic<std::uint64_t> clients{0};         ///< clients connected now
};

class BusServer {
public:
  /// Listens on address:port (port 0: any free port, see port()); `channels` are the bus names clients may open.
  BusServer(boost::asio::io_context& io, const std::string& address, std::uint16_t port,
            std::vector<std::string> channels);
  ~BusServer();
  [[nodiscard]] std::uint16_t port() const;
  [[nodiscard]] const BusCounters& counters() const { return counters_; }

  class Session;

private:
  void accept_next();
  void deliver(const Session& from, const std::string& channel, const CanFrame& frame);

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  std::set<std::string> channels_;
  std::set<std::shared_ptr<Session>> sessions_;
  BusCounters counters_;
  friend class Session;
};

} // namespace pta::protocol
