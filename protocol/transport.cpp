#include "protocol/transport.hpp"

#include "protocol/bus/frame_queue.hpp"
#include "protocol/socketcand.hpp"

#include "protocol/asio.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>

#include <cerrno>

#include <atomic>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pta::protocol {
namespace {

namespace asio = boost::asio;

/// An I/O thread running the transport's io_context; writes are queued and issued one at a time on that thread.
class ThreadedTransport : public Transport {
public:
  ~ThreadedTransport() override { stop(); }
  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override { return received_.pop(timeout); }
  [[nodiscard]] std::string error() const override { return received_.error(); }
  [[nodiscard]] std::uint64_t malformed_input() const override { return malformed_.load(); }

protected:
  void start() {
    thread_ = std::thread([this] { io_.run(); });
  }
  void stop() {
    work_.reset();
    io_.stop();
    if (thread_.joinable()) thread_.join();
  }
  /// Queues bytes for writing in order; `write_bytes` issues the actual async write.
  bool queue_write(std::string bytes) {
    if (received_.closed()) return false;
    asio::post(io_, [this, bytes = std::move(bytes)]() mutable {
      pending_.push_back(std::move(bytes));
      if (pending_.size() == 1) write_next();
    });
    return true;
  }
  void write_done(const boost::system::error_code& error) {
    if (error) {
      received_.close("write failed: " + error.message());
      return;
    }
    pending_.pop_front();
    if (!pending_.empty()) write_next();
  }
  virtual void write_next() = 0;

  asio::io_context io_;
  asio::executor_work_guard<asio::io_context::executor_type> work_ = asio::make_work_guard(io_);
  FrameQueue received_;
  std::deque<std::string> pending_; ///< touched on the I/O thread only
  std::atomic<std::uint64_t> malformed_{0};

private:
  std::thread thread_;
};

/// The socketcand client works in its caller's thread (one thread per transport, as every node here uses it):
/// no hand-over between threads, so a lockstep round trip costs only the socket hops.
class SocketcandClient final : public Transport {
public:
  SocketcandClient(const std::string& host, const std::string& port, const std::string& channel,
                   const TransportOptions& options)
      : socket_(io_), description_("socketcand://" + host + ":" + port + "/" + channel), options_(options) {
    asio::ip::tcp::resolver resolver(io_);
    boost::system::error_code error;
    asio::connect(socket_, resolver.resolve(host, port, error), error);
    if (error) throw std::runtime_error(description_ + ": cannot connect: " + error.message());
    socket_.set_option(asio::ip::tcp::no_delay(true));
    expect("hi");
    asio::write(socket_, asio::buffer(std::string("< open " + channel + " >")));
    expect("ok");
    asio::write(socket_, asio::buffer(std::string("< rawmode >")));
    expect("ok");
  }

  bool send(const CanFrame& frame) override {
    if (!error_.empty()) return false;
    boost::system::error_code error;
    asio::write(socket_, asio::buffer(socketcand::format_send(frame)), error);
    if (error) error_ = description_ + ": write failed: " + error.message();
    return error_.empty();
  }

  std::optional<CanFrame> receive(std::chrono::nanoseconds timeout) override {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (frames_.empty() && error_.empty()) {
      pollfd ready{socket_.native_handle(), POLLIN, 0};
      int n = 0;
      const bool polled = options_.busy_poll.count() > 0.0 &&
                          busy_wait(options_.busy_poll, deadline, [&] { return (n = ::poll(&ready, 1, 0)) != 0; });
      if (!polled) {
        // ppoll, not poll: a timeout in whole milliseconds would round a wait under 1 ms down to 0 and spin.
        const auto left = std::max(std::chrono::nanoseconds(0),
                                   std::chrono::nanoseconds(deadline - std::chrono::steady_clock::now()));
        const timespec wait{static_cast<time_t>(left.count() / 1000000000),
                            static_cast<long>(left.count() % 1000000000)};
        n = ::ppoll(&ready, 1, &wait, nullptr);
      }
      if (n < 0 && errno != EINTR) error_ = description_ + ": poll failed";
      if (n <= 0) {
        if (std::chrono::steady_clock::now() >= deadline) break;
        continue;
      }
      read_available();
    }
    if (frames_.empty()) return std::nullopt;
    const CanFrame frame = frames_.front();
    frames_.pop_front();
    return frame;
  }
  [[nodiscard]] std::string error() const override { return error_; }
  [[nodiscard]] std::uint64_t malformed_input() const override { return malformed_; }
  [[nodiscard]] std::string describe() const override { return description_; }

private:
  /// Blocking read during the handshake until one message arrives; it must be `word`.
  void expect(const std::string& word) {
    std::string got;
    bool done = false;
    while (!done) {
      boost::system::error_code error;
      const size_t n = socket_.read_some(asio::buffer(buffer_), error);
      if (error) throw std::runtime_error(description_ + ": closed during the handshake: " + error.message());
      splitter_.feed(std::string_view(buffer_.data(), n), [&](std::string_view body) {
        if (!done) got = body;
        done = true;
      });
    }
    if (got != word) throw std::runtime_error(description_ + ": expected '< " + word + " >', got '< " + got + " >'");
  }
  void read_available() {
    boost::system::error_code error;
    const size_t n = socket_.read_some(asio::buffer(buffer_), error);
    if (error) {
      error_ = description_ + ": " + error.message();
      return;
    }
    splitter_.feed(std::string_view(buffer_.data(), n), [this](std::string_view body) {
      if (const auto frame = socketcand::parse_frame(body)) frames_.push_back(*frame);
      else if (body != "ok" && body != "echo") ++malformed_;
    });
  }

  asio::io_context io_;
  asio::ip::tcp::socket socket_;
  std::string description_;
  TransportOptions options_;
  socketcand::MessageSplitter splitter_;
  std::array<char, 4096> buffer_{};
  std::deque<CanFrame> frames_;
  std::string error_;
  std::uint64_t malformed_ = 0;
};

class SocketCanTransport final : public ThreadedTransport {
public:
  explicit SocketCanTransport(const std::string& interface) : socket_(io_), description_("socketcan:" + interface) {
    boost::system::error_code error;
    socket_.open(asio::generic::raw_protocol(PF_CAN, CAN_RAW), error);
    if (error) throw std::runtime_error(description_ + ": cannot open a CAN_RAW socket: " + error.message());
    const unsigned index = if_nametoindex(interface.c_str());
    if (index == 0) throw std::runtime_error(description_ + ": no such interface");
    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = static_cast<int>(index);
    socket_.bind(asio::generic::raw_protocol::endpoint(&address, sizeof address), error);
    if (error) throw std::runtime_error(description_ + ": cannot bind: " + error.message());
    read_next();
    start();
  }
  ~SocketCanTransport() override { stop(); }

  bool send(const CanFrame& frame) override {
    can_frame raw{};
    raw.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0U);
    raw.can_dlc = frame.dlc;
    std::memcpy(raw.data, frame.data.data(), 8);
    return queue_write(std::string(reinterpret_cast<const char*>(&raw), sizeof raw));
  }
  [[nodiscard]] std::string describe() const override { return description_; }

private:
  void read_next() {
    socket_.async_receive(
        asio::buffer(&incoming_, sizeof incoming_), [this](const boost::system::error_code& error, size_t n) {
          if (error) {
            received_.close(description_ + ": " + error.message());
            return;
          }
          if (n != sizeof incoming_ || (incoming_.can_id & (CAN_RTR_FLAG | CAN_ERR_FLAG)) || incoming_.can_dlc > 8) {
            ++malformed_;
          } else {
            CanFrame frame;
            frame.extended = (incoming_.can_id & CAN_EFF_FLAG) != 0;
            frame.id = incoming_.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
            frame.dlc = incoming_.can_dlc;
            std::memcpy(frame.data.data(), incoming_.data, 8);
            received_.push(frame);
          }
          read_next();
        });
  }
  void write_next() override {
    socket_.async_send(asio::buffer(pending_.front()),
                       [this](const boost::system::error_code& error, size_t) { write_done(error); });
  }

  asio::generic::raw_protocol::socket socket_;
  std::string description_;
  can_frame incoming_{};
};

/// Named in-process buses: every endpoint's frames reach every other endpoint of the same name.
class InprocTransport;
struct InprocBus {
  std::vector<InprocTransport*> endpoints;
};
std::mutex registry_mutex;
std::map<std::string, std::shared_ptr<InprocBus>> registry;

/// All endpoints of one in-process bus live in one thread (the inproc target runs rig, controller node and recorder
/// in turn): a frame is appended to each other endpoint's inbox, without a lock, and nothing can arrive while a
/// receive would wait, so it never waits.
class InprocTransport final : public Transport {
public:
  explicit InprocTransport(const std::string& name) : name_(name) {
    const std::lock_guard lock(registry_mutex);
    auto& bus = registry[name];
    if (!bus) bus = std::make_shared<InprocBus>();
    bus_ = bus;
    bus_->endpoints.push_back(this);
  }
  ~InprocTransport() override {
    const std::lock_guard lock(registry_mutex);
    std::erase(bus_->endpoints, this);
    if (bus_->endpoints.empty()) registry.erase(name_);
  }
  bool send(const CanFrame& frame) override {
    for (InprocTransport* other : bus_->endpoints)
      if (other != this && other->inbox_.size() - other->read_ < FrameQueue::capacity) other->inbox_.push_back(frame);
    return true;
  }
  std::optional<CanFrame> receive(std::chrono::nanoseconds) override {
    if (read_ == inbox_.size()) {
      inbox_.clear(); // keeps its capacity: no allocation once the bus has run a period
      read_ = 0;
      return std::nullopt;
    }
    return inbox_[read_++];
  }
  [[nodiscard]] std::string error() const override { return {}; }
  [[nodiscard]] std::uint64_t malformed_input() const override { return 0; }
  [[nodiscard]] std::string describe() const override { return "inproc:" + name_; }

private:
  std::string name_;
  std::shared_ptr<InprocBus> bus_;
  std::vector<CanFrame> inbox_;
  size_t read_ = 0; ///< frames of inbox_ already received
};

/// HOST:PORT/CHANNEL, the port socketcand's own when left out.
std::unique_ptr<Transport> open_socketcand(const std::string& address, const TransportOptions& options) {
  const size_t slash = address.find('/');
  const size_t colon = address.rfind(':', slash);
  if (slash == std::string::npos || slash + 1 == address.size())
    throw std::invalid_argument("needs a channel: socketcand://HOST:PORT/CHANNEL");
  const std::string host = address.substr(0, colon == std::string::npos ? slash : colon);
  const std::string port = colon == std::string::npos ? std::to_string(socketcand::default_port)
                                                      : address.substr(colon + 1, slash - colon - 1);
  return std::make_unique<SocketcandClient>(host, port, address.substr(slash + 1), options);
}

std::string spec_of(const TransportKind& kind) { return std::string(kind.scheme) + std::string(kind.address); }

/// "a, b or c".
std::string listed(const std::vector<std::string>& items) {
  std::string text;
  for (size_t k = 0; k < items.size(); ++k) text += (k == 0 ? "" : k + 1 == items.size() ? " or " : ", ") + items[k];
  return text;
}

constexpr TransportKind kinds[] = {
    {.scheme = "socketcan:",
     .address = "IFACE",
     .description = "a CAN_RAW socket on a kernel's CAN interface (the rig's can0, a vcan)",
     .between_processes = true,
     .open = [](const std::string& address, const TransportOptions&) -> std::unique_ptr<Transport> {
       if (address.empty()) throw std::invalid_argument("needs an interface: socketcan:IFACE");
       return std::make_unique<SocketCanTransport>(address);
     }},
    {.scheme = "socketcand://",
     .address = "HOST:PORT/CHANNEL",
     .description = "a client of a socketcand server (a rig's CAN on another host, or pta-bus)",
     .between_processes = true,
     .open = open_socketcand},
    {.scheme = "inproc:",
     .address = "NAME",
     .description = "an in-process bus, every node in one thread (tests, lockstep runs in process)",
     .between_processes = false,
     .open = [](const std::string& address, const TransportOptions&) -> std::unique_ptr<Transport> {
       return std::make_unique<InprocTransport>(address);
     }},
};

} // namespace

std::span<const TransportKind> transport_kinds() { return kinds; }

std::string transport_syntax(bool between_processes_only) {
  std::vector<std::string> specs;
  for (const TransportKind& kind : kinds)
    if (kind.between_processes || !between_processes_only) specs.push_back(spec_of(kind));
  return listed(specs);
}

std::string transport_help() {
  std::string text;
  for (const TransportKind& kind : kinds)
    text += (text.empty() ? "" : "; ") + spec_of(kind) + ": " + std::string(kind.description);
  return text;
}

const TransportKind* find_transport_kind(std::string_view spec) {
  for (const TransportKind& kind : kinds)
    if (spec.starts_with(kind.scheme)) return &kind;
  return nullptr;
}

std::unique_ptr<Transport> open_transport(const std::string& spec, const TransportOptions& options) {
  const TransportKind* kind = find_transport_kind(spec);
  if (kind == nullptr) throw std::invalid_argument("transport '" + spec + "': expected " + transport_syntax());
  try {
    return kind->open(spec.substr(kind->scheme.size()), options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("transport '" + spec + "': " + e.what());
  }
}

} // namespace pta::protocol
