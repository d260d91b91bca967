#include "protocol/bus_server.hpp"

#include "protocol/frame_queue.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <stdexcept>

namespace pta::protocol {

namespace asio = boost::asio;

class BusServer::Session : public std::enable_shared_from_this<Session> {
public:
  /// Messages waiting for a client beyond this are dropped and counted, so that one slow client cannot stall the bus
  /// or grow it without bound (a client sending `< echo >` without reading grew pta-bus to 6.7 GB in 60 s) ...
  static constexpr std::size_t max_pending = 4096;
  /// ... and when its queue, once full, has not emptied within this time, the client is disconnected (a client that
  /// reads empties it within milliseconds; one that does not may still take a few bytes now and then).
  static constexpr std::chrono::seconds max_stall{2};

  Session(BusServer& server, asio::ip::tcp::socket socket)
      : server_(server), socket_(std::move(socket)), stall_timer_(socket_.get_executor()) {}

  void start() {
    boost::system::error_code ignored;
    socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
    write("< hi >");
    read_next();
  }
  void deliver(const CanFrame& frame, double time) {
    // The leading space is whitespace between messages to any parser; python-can 4.1.0 drops one character after
    // the last complete message of each read, and without it that character is the '<' of a split frame.
    write(" " + socketcand::format_frame(frame, time));
  }
  /// In raw mode and past the handshake: python-can 4.1.0 reads the answer to rawmode with one recv that must hold
  /// exactly "< ok >", so frames wait until the client has sent one itself or 5 ms have passed since that answer
  /// (a node that joins a busy bus misses what was sent meanwhile, as on CAN).
  [[nodiscard]] bool takes_frames() {
    if (!raw_ || takes_frames_) return takes_frames_;
    takes_frames_ = std::chrono::steady_clock::now() - raw_since_ >= std::chrono::milliseconds(5);
    return takes_frames_;
  }
  [[nodiscard]] bool writing() const { return !pending_.empty(); }
  [[nodiscard]] const std::string& channel() const { return channel_; }

private:
  void read_next() {
    socket_.async_read_some(asio::buffer(buffer_), [self = shared_from_this()](const boost::system::error_code& error,
                                                                              size_t n) {
      if (error) {
        self->close();
        return;
      }
      const std::uint64_t garbage_before = self->splitter_.garbage_bytes();
      self->splitter_.feed(std::string_view(self->buffer_.data(), n),
                           [&](std::string_view body) { self->handle(body); });
      self->server_.counters_.garbage_bytes += self->splitter_.garbage_bytes() - garbage_before;
      if (!self->closing_) self->read_next();
    });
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
  void write_next() {
    asio::async_write(socket_, asio::buffer(pending_.front()),
                      [self = shared_from_this()](const boost::system::error_code& error, size_t) {
                        if (error) {
                          self->close();
                          return;
                        }
                        self->pending_.pop_front();
                        if (!self->pending_.empty()) {
                          self->write_next();
                          return;
                        }
                        ++self->times_emptied_;
                        if (self->closing_) self->close();
                      });
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    stall_timer_.cancel();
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
  asio::steady_timer stall_timer_;
  bool stall_timer_armed_ = false;
  std::uint64_t times_emptied_ = 0;
  std::string channel_;
  bool raw_ = false;
  std::chrono::steady_clock::time_point raw_since_{};
  bool takes_frames_ = false;
  bool closing_ = false;
  bool closed_ = false;
};

void write_port_file(const std::string& path, std::uint16_t port) {
  const std::string temporary = path + ".tmp";
  std::FILE* file = std::fopen(temporary.c_str(), "w");
  if (file == nullptr) throw std::runtime_error(path + ": cannot be written");
  std::fprintf(file, "%u\n", port);
  if (std::fclose(file) != 0 || std::rename(temporary.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot be written");
}

BusServer::BusServer(asio::io_context& io, const std::string& address, std::uint16_t port,
                     std::vector<std::string> channels)
    : acceptor_(io, asio::ip::tcp::endpoint(asio::ip::make_address(address), port)),
      channels_(channels.begin(), channels.end()) {
  accept_next();
}

BusServer::~BusServer() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
}

std::uint16_t BusServer::port() const { return acceptor_.local_endpoint().port(); }

bool BusServer::loopback_only() const { return acceptor_.local_endpoint().address().is_loopback(); }

void BusServer::accept_next() {
  acceptor_.async_accept([this](const boost::system::error_code& error, asio::ip::tcp::socket socket) {
    if (error) return; // closed
    auto session = std::make_shared<Session>(*this, std::move(socket));
    sessions_.insert(session);
    ++counters_.clients;
    session->start();
    accept_next();
  });
}

void BusServer::attach_local(std::string channel, std::function<void(const CanFrame&)> receive) {
  local_channel_ = std::move(channel);
  local_receive_ = std::move(receive);
}

void BusServer::send_local(const CanFrame& frame) { deliver(nullptr, local_channel_, frame); }

bool BusServer::writing() const {
  return std::any_of(sessions_.begin(), sessions_.end(), [](const auto& session) { return session->writing(); });
}

void BusServer::deliver(const Session* from, const std::string& channel, const CanFrame& frame) {
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  for (const auto& session : sessions_)
    if (session.get() != from && session->channel() == channel && session->takes_frames())
      session->deliver(frame, now);
  if (from != nullptr && local_receive_ && channel == local_channel_) local_receive_(frame);
}

HostedBus::HostedBus(const std::string& address, std::uint16_t port, const std::string& channel,
                     const TransportOptions& options)
    : server_(io_, address, port, {channel}), address_(address), channel_(channel), options_(options) {
  server_.attach_local(channel, [this](const CanFrame& frame) {
    if (received_.size() < FrameQueue::capacity) received_.push_back(frame);
    else ++overflowed_;
  });
}

HostedBus::~HostedBus() {
  // The node's last frames are still on their way to slow clients: let them go out before the bus closes.
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (server_.writing() && std::chrono::steady_clock::now() < end) io_.run_one_for(std::chrono::milliseconds(10));
}

bool HostedBus::send(const CanFrame& frame) {
  server_.send_local(frame); // the clients' writes start at once; they complete as the server runs
  io_.poll();
  return true;
}

std::optional<CanFrame> HostedBus::receive(std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  (void)busy_wait(options_.busy_poll, deadline, [this] {
    io_.poll();
    return !received_.empty();
  });
  while (received_.empty()) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::nanoseconds(0)) break;
    io_.run_one_for(left);
  }
  if (received_.empty()) return std::nullopt;
  const CanFrame frame = received_.front();
  received_.pop_front();
  return frame;
}

std::uint64_t HostedBus::malformed_input() const {
  const BusCounters& c = server_.counters();
  return c.malformed + c.garbage_bytes + overflowed_;
}

std::string HostedBus::describe() const {
  return "bus served on " + address_ + ":" + std::to_string(server_.port()) + " (socketcand://" + address_ + ":" +
         std::to_string(server_.port()) + "/" + channel_ + ")";
}

} // namespace pta::protocol
