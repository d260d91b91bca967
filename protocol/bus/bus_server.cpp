#include "protocol/bus/bus_server.hpp"

#include "common/file_output.hpp"

#include "protocol/bus/frame_queue.hpp"
#include "protocol/codec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdexcept>
#include <sys/socket.h>

namespace pta::protocol {

namespace asio = boost::asio;

namespace {

/// An IP address, or a host name this machine resolves ("localhost").
asio::ip::address make_address(const std::string& address) {
  boost::system::error_code error;
  const asio::ip::address parsed = asio::ip::make_address(address, error);
  if (!error) return parsed;
  asio::io_context io;
  const auto found = asio::ip::tcp::resolver(io).resolve(address, "", error);
  if (error || found.empty())
    throw std::invalid_argument(address + ": neither an IP address nor a host name this machine resolves");
  return found.begin()->endpoint().address();
}

/// The acceptor for address:port, or an error that names them.
asio::ip::tcp::acceptor listen_on(asio::io_context& io, const std::string& address, std::uint16_t port) {
  const asio::ip::tcp::endpoint endpoint(make_address(address), port);
  try {
    return asio::ip::tcp::acceptor(io, endpoint);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error(address + ":" + std::to_string(port) + ": cannot listen: " + e.code().message());
  }
}

} // namespace

class BusServer::Session : public std::enable_shared_from_this<Session> {
public:
  /// Messages waiting for a client beyond this are dropped and counted, so that one slow client cannot stall the bus
  /// or grow it without bound (a client sending `< echo >` without reading grew pta-bus to 6.7 GB in 60 s); at
  /// about 50 bytes each, 750 kB a client. 4096 held 80 ms of a loaded bus's frames, and a client thread
  /// descheduled for 120 ms on this 2-core VM lost frames (integration.bus_load) ...
  static constexpr std::size_t max_pending = 16384;
  /// ... and when its queue, once full, has not emptied within this time, the client is disconnected (a client that
  /// reads empties it within milliseconds; one that does not may still take a few bytes now and then).
  static constexpr std::chrono::seconds max_stall{2};
  /// Deliveries a second the bus affords all its clients' senders together (one write to one client each): each
  /// client may send its share, delivery_budget / the clients its frames reach, frames and commands alike, in bursts
  /// of up to a tenth of a second's worth. A flooder among 12 clients gets 23,000 messages/s, the controller in
  /// lockstep with a served bus 250,000 (it needs 60,000 at 30x real time), each of the three clients of a lockstep
  /// run over pta-bus 125,000. Beyond its share the bus stops reading that client for a while, so TCP slows the
  /// sender down; nothing is dropped. At 100,000 flood frames/s among 12 clients the bus fell behind and dropped; at
  /// 40,000 it kept up, but left the clients' threads too little of the two cores (a 120 ms stall lost frames).
  static constexpr double delivery_budget = 250000.0; ///< deliveries/s
  static constexpr double burst_time = 0.1;           ///< s
  /// A client must reach raw mode within this, or it is closed (a connection that never speaks holds a slot).
  static constexpr std::chrono::seconds handshake_timeout{5};

  Session(BusServer& server, asio::ip::tcp::socket socket)
      : server_(server), socket_(std::move(socket)), stall_timer_(socket_.get_executor()),
        handshake_timer_(socket_.get_executor()), throttle_timer_(socket_.get_executor()),
        refilled_at_(std::chrono::steady_clock::now()) {
    boost::system::error_code error;
    const auto peer = socket_.remote_endpoint(error);
    const std::lock_guard lock(server_.senders_mutex_);
    sender_ = server_.senders_.size();
    server_.senders_.push_back(
        {error ? "a client" : peer.address().to_string() + ":" + std::to_string(peer.port()), {}});
  }

  void start() {
    boost::system::error_code ignored;
    socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
    detect_dead_peer();
    handshake_timer_.expires_after(handshake_timeout);
    handshake_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& error) {
      if (error || self->raw_ || self->closed_) return;
      ++self->server_.counters_.timed_out;
      self->close();
    });
    write("< hi >");
    read_next();
  }
  /// `message`: a frame as BusServer::deliver formats it once for every client.
  void deliver(const std::string& message) { write(message); }
  /// In raw mode and past the handshake: python-can 4.1.0 reads the answer to rawmode with one recv that must hold
  /// exactly "< ok >", so frames wait until the client has sent one itself or 5 ms have passed since that answer
  /// (a node that joins a busy bus misses what was sent meanwhile, as on CAN).
  [[nodiscard]] bool takes_frames() {
    if (!raw_ || takes_frames_) return takes_frames_;
    takes_frames_ = std::chrono::steady_clock::now() - raw_since_ >= std::chrono::milliseconds(5);
    return takes_frames_;
  }
  [[nodiscard]] bool writing() const { return !pending_.empty(); }
  /// Since the client last sent a message or took one.
  [[nodiscard]] std::chrono::steady_clock::duration idle_for(std::chrono::steady_clock::time_point now) const {
    return now - active_at_;
  }
  void evict() {
    ++server_.counters_.evicted;
    close();
  }
  [[nodiscard]] const std::string& channel() const { return channel_; }

private:
  /// A peer that vanished without closing (power lost, cable pulled) leaves a half-open connection that would hold
  /// its slot for ever: TCP keepalive probes an idle one after 5 s, 1 s apart, and TCP_USER_TIMEOUT ends the
  /// connection once probes or data have gone unacknowledged for 10 s (integration.half_open_client: 10.5 s). The
  /// read or write then fails with "timed out".
  void detect_dead_peer() {
    const int fd = socket_.native_handle();
    const int on = 1, idle = 5, interval = 1, probes = 3;
    const unsigned user_timeout = 10000; // ms
    ::setsockopt(fd, SOL_SOCKET, SO_KEEPALIVE, &on, sizeof on);
    ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPIDLE, &idle, sizeof idle);
    ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPINTVL, &interval, sizeof interval);
    ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPCNT, &probes, sizeof probes);
    ::setsockopt(fd, IPPROTO_TCP, TCP_USER_TIMEOUT, &user_timeout, sizeof user_timeout);
  }

  void read_next() {
    socket_.async_read_some(
        asio::buffer(buffer_), [self = shared_from_this()](const boost::system::error_code& error, size_t n) {
          if (error) {
            self->close_after(error);
            return;
          }
          self->active_at_ = std::chrono::steady_clock::now();
          const std::uint64_t garbage_before = self->splitter_.garbage_bytes();
          std::size_t messages = 0;
          self->splitter_.feed(std::string_view(self->buffer_.data(), n), [&](std::string_view body) {
            ++messages;
            self->handle(body);
          });
          self->server_.counters_.garbage_bytes += self->splitter_.garbage_bytes() - garbage_before;
          if (self->closing_ || self->closed_) return;
          const auto pause = self->spend(messages);
          if (pause <= std::chrono::nanoseconds(0)) {
            self->read_next();
            return;
          }
          ++self->server_.counters_.throttled;
          self->throttle_timer_.expires_after(pause);
          self->throttle_timer_.async_wait([self](const boost::system::error_code& wait_error) {
            if (!wait_error && !self->closed_) self->read_next();
          });
        });
  }
  /// Takes `messages` from the client's allowance (its share of delivery_budget, refilled continuously up to
  /// burst_time's worth); how long to wait before reading more so that the allowance is positive again.
  std::chrono::nanoseconds spend(std::size_t messages) {
    const double rate = delivery_budget / static_cast<double>(std::max<std::size_t>(1, server_.recipients_per_frame()));
    const auto now = std::chrono::steady_clock::now();
    allowance_ =
        std::min(rate * burst_time, allowance_ + rate * std::chrono::duration<double>(now - refilled_at_).count());
    refilled_at_ = now;
    allowance_ -= static_cast<double>(messages);
    if (allowance_ >= 0.0) return std::chrono::nanoseconds(0);
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(-allowance_ / rate));
  }

  void handle(std::string_view body) {
    if (closing_) return;
    if (!raw_) {
      if (channel_.empty() && body.rfind("open ", 0) == 0) {
        std::string channel(body.substr(5));
        if (!server_.channels_.contains(channel)) {
          write("< error could not open bus >");
          closing_ = true;
          return;
        }
        channel_ = std::move(channel);
        write("< ok >");
      } else if (!channel_.empty() && body == "rawmode") {
        raw_ = true;
        handshake_timer_.cancel();
        raw_since_ = std::chrono::steady_clock::now();
        write("< ok >");
      } else if (body == "echo") {
        write("< echo >");
      } else {
        ++server_.counters_.malformed;
      }
      return;
    }
    if (const auto frame = socketcand::parse_send(body)) {
      takes_frames_ = true;
      ++server_.counters_.frames;
      {
        const std::lock_guard lock(server_.senders_mutex_);
        ++server_.senders_[sender_].frames[frame->id];
      }
      server_.deliver(this, channel_, *frame);
    } else if (body == "echo") {
      write("< echo >");
    } else {
      ++server_.counters_.malformed;
    }
  }

  void write(std::string message) {
    if (closed_) return;
    if (pending_.size() >= max_pending) {
      ++server_.counters_.dropped;
      if (!stall_timer_armed_) watch_stall();
      return;
    }
    pending_.push_back(std::move(message));
    if (pending_.size() == 1) write_next();
  }
  /// A client whose full queue does not empty within max_stall does not read: closed (from the timer, never from
  /// inside the server's loop over its sessions, which closing would change under it).
  void watch_stall() {
    stall_timer_armed_ = true;
    const std::uint64_t emptied = times_emptied_;
    stall_timer_.expires_after(max_stall);
    stall_timer_.async_wait([self = shared_from_this(), emptied](const boost::system::error_code& error) {
      self->stall_timer_armed_ = false;
      if (error || self->closed_ || self->times_emptied_ != emptied) return;
      ++self->server_.counters_.disconnected;
      self->close();
    });
  }
  /// Writes what is waiting in one system call, up to max_batch messages: one write per frame cost the bus a
  /// system call and a completion per frame and client, so that under load the queues filled faster than they
  /// emptied (10 clients at 1 kHz lost 5 % of their frames). Each message goes out whole; python-can 4.1.0 gets one
  /// frame per read whenever it keeps up, as it needs (it drops a frame split across two reads).
  void write_next() {
    batch_.clear();
    for (std::size_t k = 0; k < pending_.size() && k < max_batch; ++k) batch_.emplace_back(asio::buffer(pending_[k]));
    asio::async_write(socket_, batch_, [self = shared_from_this()](const boost::system::error_code& error, size_t) {
      if (error) {
        self->close_after(error);
        return;
      }
      self->pending_.erase(self->pending_.begin(),
                           self->pending_.begin() + static_cast<std::ptrdiff_t>(self->batch_.size()));
      self->active_at_ = std::chrono::steady_clock::now();
      if (!self->pending_.empty()) {
        self->write_next();
        return;
      }
      ++self->times_emptied_;
      if (self->closing_) self->close();
    });
  }
  /// A read or write failed: the client left, or TCP gave up on it (a dead peer, or one that has not taken data for
  /// 10 s: TCP_USER_TIMEOUT covers a zero receive window too).
  void close_after(const boost::system::error_code& error) {
    if (error == asio::error::timed_out && !closed_) ++server_.counters_.timed_out;
    close();
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    stall_timer_.cancel();
    handshake_timer_.cancel();
    throttle_timer_.cancel();
    socket_.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
    --server_.counters_.clients;
    server_.sessions_.erase(shared_from_this());
  }

  BusServer& server_;
  asio::ip::tcp::socket socket_;
  std::array<char, 4096> buffer_{};
  socketcand::MessageSplitter splitter_;
  std::deque<std::string> pending_;
  static constexpr std::size_t max_batch = 64;
  std::vector<asio::const_buffer> batch_; ///< the messages being written, the first of pending_
  asio::steady_timer stall_timer_;
  asio::steady_timer handshake_timer_;
  asio::steady_timer throttle_timer_;
  double allowance_ = 0.0; ///< messages the client may still send at once (none before its first refill)
  std::chrono::steady_clock::time_point refilled_at_;
  std::chrono::steady_clock::time_point active_at_ = std::chrono::steady_clock::now();
  bool stall_timer_armed_ = false;
  std::uint64_t times_emptied_ = 0;
  std::string channel_;
  bool raw_ = false;
  std::chrono::steady_clock::time_point raw_since_{};
  bool takes_frames_ = false;
  std::size_t sender_ = 0; ///< its entry in the server's senders_
  bool closing_ = false;
  bool closed_ = false;
};

void write_port_file(const std::string& path, std::uint16_t port) {
  common::write_file(path, std::to_string(port) + "\n");
}

std::string describe_foreign_frames(const std::vector<ClientFrames>& clients) {
  std::vector<std::string> lines;
  for (const std::string_view node : {"Harness", "Rig", "Controller"}) {
    std::vector<std::string> senders;
    for (const ClientFrames& client : clients) {
      std::vector<std::string> sent;
      for (const auto& [id, count] : client.frames)
        if (const MessageSpec* spec = find_message(id); spec != nullptr && spec->sender == node)
          sent.push_back(fmt::format("{} {}", count, spec->name));
      if (!sent.empty()) senders.push_back(fmt::format("client {} sent {}", client.client, fmt::join(sent, ", ")));
    }
    // The harness's frames never come from a client; a node's from one client: its own.
    if (node == "Harness" ? !senders.empty() : senders.size() > 1)
      lines.push_back(fmt::format("{} frames from {} client{}: {}", node, senders.size(),
                                  senders.size() == 1 ? "" : "s", fmt::join(senders, ", ")));
  }
  return fmt::format("{}", fmt::join(lines, "; "));
}

std::string describe_trouble(const BusCounters& c) {
  std::string text;
  const auto add = [&](std::uint64_t count, const char* what) {
    if (count == 0) return;
    text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + what;
  };
  add(c.malformed, "malformed messages");
  add(c.garbage_bytes, "garbage bytes");
  add(c.dropped, "messages dropped for clients not reading");
  add(c.disconnected, "clients disconnected for not reading");
  add(c.throttled, "pauses for clients sending too fast");
  add(c.refused, "clients refused (too many)");
  add(c.evicted, "idle clients closed for a new one (bus full)");
  add(c.timed_out, "clients timed out (no handshake or a dead connection)");
  if (c.accept_failures != 0)
    text += (text.empty() ? "" : ", ") + std::to_string(c.accept_failures) +
            " failed accepts, retried (last: " + std::strerror(c.last_accept_error) + ")";
  return text;
}

BusServer::BusServer(asio::io_context& io, const std::string& address, std::uint16_t port,
                     std::vector<std::string> channels, BusLimits limits)
    : acceptor_(listen_on(io, address, port)), accept_retry_(io), channels_(channels.begin(), channels.end()),
      limits_(limits) {
  accept_next();
}

BusServer::~BusServer() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
  accept_retry_.cancel();
}

std::uint16_t BusServer::port() const { return acceptor_.local_endpoint().port(); }

bool BusServer::loopback_only() const { return acceptor_.local_endpoint().address().is_loopback(); }

void BusServer::accept_next() {
  acceptor_.async_accept([this](const boost::system::error_code& error, asio::ip::tcp::socket socket) {
    if (error == asio::error::operation_aborted || !acceptor_.is_open()) return; // closed
    if (error) {
      // Out of descriptors (EMFILE) and the like: the waiting connection stays in the backlog; try again once a
      // client may have gone, rather than stop accepting for good or spin on the error.
      ++counters_.accept_failures;
      counters_.last_accept_error = error.value();
      accept_retry_.expires_after(std::chrono::milliseconds(100));
      accept_retry_.async_wait([this](const boost::system::error_code& wait_error) {
        if (!wait_error) accept_next();
      });
      return;
    }
    if (sessions_.size() >= limits_.max_clients) evict_idlest();
    if (sessions_.size() >= limits_.max_clients) {
      refuse(std::move(socket));
    } else {
      auto session = std::make_shared<Session>(*this, std::move(socket));
      sessions_.insert(session);
      ++counters_.clients;
      session->start();
    }
    accept_next();
  });
}

void BusServer::evict_idlest() {
  const auto now = std::chrono::steady_clock::now();
  std::shared_ptr<Session> idlest;
  for (const auto& session : sessions_)
    if (!idlest || session->idle_for(now) > idlest->idle_for(now)) idlest = session;
  if (idlest && idlest->idle_for(now) >= limits_.idle_eviction) idlest->evict();
}

void BusServer::refuse(asio::ip::tcp::socket socket) {
  ++counters_.refused;
  boost::system::error_code ignored;
  static constexpr std::string_view refusal = "< error too many clients >";
  socket.non_blocking(true, ignored); // a fresh socket's buffer takes the line at once; never wait for it
  socket.write_some(asio::buffer(refusal), ignored);
  socket.shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  socket.close(ignored);
}

void BusServer::attach_local(std::string channel, std::function<void(const CanFrame&)> receive) {
  local_channel_ = std::move(channel);
  local_receive_ = std::move(receive);
}

std::vector<ClientFrames> BusServer::frames_by_client() const {
  const std::lock_guard lock(senders_mutex_);
  return senders_;
}

void BusServer::send_local(const CanFrame& frame) { deliver(nullptr, local_channel_, frame); }

std::size_t BusServer::recipients_per_frame() const { return sessions_.size() - 1 + (local_receive_ ? 1 : 0); }

bool BusServer::writing() const {
  return std::any_of(sessions_.begin(), sessions_.end(), [](const auto& session) { return session->writing(); });
}

void BusServer::deliver(const Session* from, const std::string& channel, const CanFrame& frame) {
  const double now = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  // The leading space is whitespace between messages to any parser; python-can 4.1.0 drops one character after the
  // last complete message of each read, and without it that character is the '<' of a split frame.
  const std::string message = " " + socketcand::format_frame(frame, now);
  for (const auto& session : sessions_)
    if (session.get() != from && session->channel() == channel && session->takes_frames()) session->deliver(message);
  if (from != nullptr && local_receive_ && channel == local_channel_) local_receive_(frame);
}

HostedBus::HostedBus(const std::string& address, std::uint16_t port, const std::string& channel, Serving serving,
                     const TransportOptions& options, BusLimits limits)
    : work_(asio::make_work_guard(io_)), server_(io_, address, port, {channel}, limits), drain_timer_(io_),
      address_(address), channel_(channel), port_(server_.port()), loopback_only_(server_.loopback_only()),
      options_(options) {
  server_.attach_local(channel, [this](const CanFrame& frame) { received_.push(frame); });
  if (serving == Serving::own_thread) thread_ = std::thread([this] { io_.run(); });
}

HostedBus::~HostedBus() {
  asio::post(io_, [this] { drain_then_stop(std::chrono::steady_clock::now() + std::chrono::milliseconds(500)); });
  if (thread_.joinable()) thread_.join();
  else io_.run();
}

void HostedBus::drain_then_stop(std::chrono::steady_clock::time_point give_up) {
  if (!server_.writing() || std::chrono::steady_clock::now() >= give_up) {
    io_.stop();
    return;
  }
  drain_timer_.expires_after(std::chrono::milliseconds(10));
  drain_timer_.async_wait([this, give_up](const boost::system::error_code&) { drain_then_stop(give_up); });
}

bool HostedBus::send(const CanFrame& frame) {
  if (thread_.joinable()) {
    asio::post(io_, [this, frame] { server_.send_local(frame); });
  } else {
    server_.send_local(frame); // the clients' writes start at once; they complete as the server runs
    io_.poll();
  }
  return true;
}

std::optional<CanFrame> HostedBus::receive(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const bool own_thread = thread_.joinable();
  std::optional<CanFrame> frame;
  const auto take = [&] {
    if (!own_thread) io_.poll();
    return (frame = received_.pop(std::chrono::nanoseconds(0))).has_value();
  };
  if (busy_wait(options_.busy_poll, deadline, take)) return frame;
  for (auto left = deadline - std::chrono::steady_clock::now(); left > std::chrono::nanoseconds(0);
       left = deadline - std::chrono::steady_clock::now()) {
    if (own_thread) return received_.pop(std::chrono::duration_cast<std::chrono::nanoseconds>(left));
    io_.run_one_for(left);
    if ((frame = received_.pop(std::chrono::nanoseconds(0)))) return frame;
  }
  return std::nullopt;
}

std::uint64_t HostedBus::malformed_input() const {
  const BusCounters& c = server_.counters();
  return c.malformed + c.garbage_bytes + received_.overflowed();
}

std::string HostedBus::describe() const {
  const std::string where = address_ + ":" + std::to_string(port_);
  return "bus served on " + where + " (socketcand://" + where + "/" + channel_ + ")";
}

} // namespace pta::protocol
