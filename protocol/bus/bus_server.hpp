#pragma once
// A virtual CAN bus that speaks the socketcand protocol (socketcand.hpp): every frame one client sends reaches every
// other client on the same channel, as on a CAN bus. Tolerates python-can 4.1.0's quirks (docs/background.md section
// 6): each handshake reply is its own write, TCP_NODELAY, no frames before rawmode is answered, one frame per write.

#include "protocol/bus/frame_queue.hpp"
#include "protocol/socketcand.hpp"
#include "protocol/transport.hpp"

#include "protocol/asio.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace pta::protocol {

struct BusCounters {
  std::atomic<std::uint64_t> frames{0};          ///< frames received from clients
  std::atomic<std::uint64_t> malformed{0};       ///< messages that were not a valid command or frame
  std::atomic<std::uint64_t> garbage_bytes{0};   ///< bytes outside `< ... >`
  std::atomic<std::uint64_t> dropped{0};         ///< messages not delivered to a client that stopped reading
  std::atomic<std::uint64_t> disconnected{0};    ///< clients closed for not reading (a full queue, drop after drop)
  std::atomic<std::uint64_t> clients{0};         ///< clients connected now
  std::atomic<std::uint64_t> throttled{0};       ///< pauses in reading a client that sent faster than max_rate
  std::atomic<std::uint64_t> refused{0};         ///< clients turned away: the bus had max_clients already
  std::atomic<std::uint64_t> evicted{0};         ///< idle clients closed to give a new client their slot
  std::atomic<std::uint64_t> timed_out{0};       ///< clients closed for no handshake in time or a dead connection
  std::atomic<std::uint64_t> accept_failures{0}; ///< failed accepts (e.g. out of descriptors), each retried later
  std::atomic<int> last_accept_error{0};         ///< errno of the last failed accept
};

/// What no client may exceed (docs/wire-protocol.md, "Limits").
struct BusLimits {
  /// Clients at once; one more is answered `< error too many clients >` and closed. Every client costs every frame
  /// one write: 1000 idle clients in raw mode took a served bus from 997 to 14 sensor frames a second.
  std::size_t max_clients = 64;
  /// When the bus is full, the client that has neither sent a message nor taken one for longest is closed to make
  /// room for a new one, if that is at least this long: 64 silent connections cannot lock everyone else out.
  std::chrono::seconds idle_eviction{5};
};

/// The frames one client of a served bus sent, by id: the bus knows who sent what, so a run can tell a forged frame
/// (a client other than the node the DBC names as the frame's sender) from the node's own.
struct ClientFrames {
  std::string client;                            ///< "127.0.0.1:45678", in the order the clients connected
  std::map<std::uint32_t, std::uint64_t> frames; ///< id -> frames sent
};

/// What the clients sent that the DBC gives to another sender, in words ("" when nothing): frames of the harness from
/// any client (the harness is the bus's own node), and frames of one node (Rig, Controller) from more than one.
[[nodiscard]] std::string describe_foreign_frames(const std::vector<ClientFrames>& clients);

/// The counters that show trouble, as one line ("" when there is none).
[[nodiscard]] std::string describe_trouble(const BusCounters& counters);

/// Writes `port` to `path` in one rename, so that a reader never sees half a number.
void write_port_file(const std::string& path, std::uint16_t port);

class BusServer {
public:
  /// Listens on address:port (port 0: any free port, see port()); `channels` are the bus names clients may open.
  BusServer(boost::asio::io_context& io, const std::string& address, std::uint16_t port,
            std::vector<std::string> channels, BusLimits limits = {});
  ~BusServer();
  [[nodiscard]] std::uint16_t port() const;
  /// Whether only this host can reach the bus. Any client may send any frame, the valve's included
  /// (docs/wire-protocol.md), so the programs warn when it is not.
  [[nodiscard]] bool loopback_only() const;
  [[nodiscard]] const BusCounters& counters() const { return counters_; }
  /// Every client's frames so far, by id, including those of clients that have left.
  [[nodiscard]] std::vector<ClientFrames> frames_by_client() const;
  /// A node in the server's own process on `channel`: `receive` gets every client's frame on it.
  void attach_local(std::string channel, std::function<void(const CanFrame&)> receive);
  /// A frame from the local node to every client on its channel.
  void send_local(const CanFrame& frame);
  /// True while some client has frames queued for it.
  [[nodiscard]] bool writing() const;

  class Session;

private:
  void accept_next();
  /// Accepted beyond max_clients: told so and closed.
  void refuse(boost::asio::ip::tcp::socket socket);
  /// Closes the client idle longest when that is at least limits_.idle_eviction (the bus is full).
  void evict_idlest();
  /// The writes one client's frame costs: one to each other client and to the local node.
  [[nodiscard]] std::size_t recipients_per_frame() const;
  /// To every client on `channel` but `from` (nullptr: the local node sent it), and to the local node.
  void deliver(const Session* from, const std::string& channel, const CanFrame& frame);

  boost::asio::ip::tcp::acceptor acceptor_;
  boost::asio::steady_timer accept_retry_;
  std::set<std::string> channels_;
  BusLimits limits_;
  std::set<std::shared_ptr<Session>> sessions_;
  BusCounters counters_;
  std::string local_channel_;
  std::function<void(const CanFrame&)> local_receive_;
  mutable std::mutex senders_mutex_; ///< the server's thread counts, the node's reads
  std::vector<ClientFrames> senders_;
  friend class Session;
};

/// A bus served from this process with the process as one of its nodes (`pta-emulator --serve-bus`): the node's
/// frames go straight to the clients' sockets and theirs straight to it, half the socket hops of a separate pta-bus.
class HostedBus final : public Transport {
public:
  enum class Serving {
    /// The server runs in a thread of its own, so that no client (a thousand idle ones, a flood) can hold up the
    /// node's real-time step: the node's sends are handed to that thread, its frames come back through a queue.
    own_thread,
    /// The server runs in the node's thread whenever the node sends or receives (so the node must keep calling
    /// receive, with a zero timeout if need be). For lockstep, which has no deadline to miss and where a hand-over
    /// between threads per frame costs a third of the speed (25x -> 17x real time, 33x -> 10x busy-polling).
    callers_thread,
  };
  HostedBus(const std::string& address, std::uint16_t port, const std::string& channel, Serving serving,
            const TransportOptions& options = {}, BusLimits limits = {});
  ~HostedBus() override;
  HostedBus(const HostedBus&) = delete;
  HostedBus& operator=(const HostedBus&) = delete;
  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] const BusCounters& counters() const { return server_.counters(); }
  [[nodiscard]] std::vector<ClientFrames> frames_by_client() const { return server_.frames_by_client(); }

  bool send(const CanFrame& frame) override;
  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override;
  [[nodiscard]] std::string error() const override { return {}; }
  [[nodiscard]] std::uint64_t malformed_input() const override;
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] bool loopback_only() const { return loopback_only_; }

private:
  /// Lets the node's last frames reach slow clients (up to 500 ms), then ends the server's thread.
  void drain_then_stop(std::chrono::steady_clock::time_point give_up);

  boost::asio::io_context io_;
  boost::asio::executor_work_guard<boost::asio::io_context::executor_type> work_;
  BusServer server_;
  boost::asio::steady_timer drain_timer_;
  std::string address_, channel_;
  std::uint16_t port_;
  bool loopback_only_;
  TransportOptions options_;
  FrameQueue received_; ///< the clients' frames for the node; beyond its capacity dropped and counted
  std::thread thread_;  ///< the server's, when it has its own
};

} // namespace pta::protocol
