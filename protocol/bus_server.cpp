#include "protocol/bus_server.hpp"

#include <chrono>
#include <deque>

namespace pta::protocol {

namespace asio = boost::asio;

class BusServer::Session : public std::enable_shared_from_this<Session> {
public:
  /// Frames waiting for a client beyond this are dropped, so that one slow client cannot stall the bus.
  static constexpr std::size_t max_pending = 4096;

  Session(BusServer& server, asio::ip::tcp::socket socket) : server_(server), socket_(std::move(socket)) {}

  void start() {
    boost::system::error_code ignored;
    socket_.set_option(asio::ip::tcp::no_delay(true), ignored);
    write("< hi >");
    read_next();
  }
  void deliver(const CanFrame& frame, double time) {
    if (!raw_) return;
    if (pending_.size() >= max_pending) {
      ++server_.counters_.dropped;
      return;
    }
    // The leading space is whitespace between messages to any parser; python-can 4.1.0 drops one character after
    // the last complete message of each read, and without it that character is the '<' of a split frame.
    write(" " + socketcand::format_frame(frame, time));
  }
  [[nodiscard]] bool raw() const { return raw_; }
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
        write("< ok >");
      } else if (body == "echo") {
        write("< echo >");
      } else {
        ++server_.counters_.malformed;
      }
      return;
    }
    if (const auto frame = socketcand::parse_send(body)) {
      ++server_.counters_.frames;
      server_.deliver(*this, channel_, *frame);
    } else if (body == "echo") {
      write("< echo >");
    } else {
      ++server_.counters_.malformed;
    }
  }

  void write(std::string message) {
    pending_.push_back(std::move(message));
    if (pending_.size() == 1) write_next();
  }
  void write_next() {
    asio::async_write(socket_, asio::buffer(pending_.front()),
                      [self = shared_from_this()](const boost::system::error_code& error, size_t) {
                        if (error) {
                          self->close();
                          return;
                        }
                        self->pending_.pop_front();
                        if (!self->pending_.empty()) self->write_next();
                        else if (self->closing_) self->close();
                      });
  }
  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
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
  std::string channel_;
  bool raw_ = false;
  bool closing_ = false;
  bool closed_ = false;
};

BusServer::BusServer(asio::io_context& io, const std::string& address, std::uint16_t port,
                     std::vector<std::string> channels)
    : io_(io), acceptor_(io, asio::ip::tcp::endpoint(asio::ip::make_address(address), port)),
      channels_(channels.begin(), channels.end()) {
  accept_next();
}

BusServer::~BusServer() {
  boost::system::error_code ignored;
  acceptor_.close(ignored);
}

std::uint16_t BusServer::port() const { return acceptor_.local_endpoint().port(); }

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

void BusServer::deliver(const Session& from, const std::string& channel, const CanFrame& frame) {
  const double now =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  for (const auto& session : sessions_)
    if (session.get() != &from && session->raw() && session->channel() == channel) session->deliver(frame, now);
}

} // namespace pta::protocol
