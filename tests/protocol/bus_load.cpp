// bus_load: load on a running pta-bus. N clients each send a numbered frame at R Hz for S s and read every other
// client's frames, one client floods frames as fast as the bus takes them, one opens raw mode and never reads.
// Prints one JSON line: per client frames sent, received and lost (from the numbers), the latency from send to
// receipt (p50, p99, max, s) and what the flooder sent. tests/integration/bus/bus_load.py checks it (issue 15).
// Usage: bus_load PORT [CLIENTS RATE_HZ SECONDS [FLOOD]]     FLOOD 0: no flooder and no never-reader

#include "emulator/latency.hpp"
#include "protocol/transport.hpp"

#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <barrier>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::uint32_t first_id = 0x100; ///< client k sends on first_id + k
constexpr std::uint32_t flood_id = 0x7ff;

struct ClientResult {
  std::uint64_t sent = 0, received = 0, out_of_order = 0, flood_received = 0;
  std::vector<std::uint64_t> from; ///< frames received from each client
  pta::emulator::LatencyHistogram latency;
};

/// A raw TCP client in raw mode on vcan0, for the flooder and the never-reader.
int raw_client(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0)
    throw std::runtime_error("cannot connect to 127.0.0.1:" + std::to_string(port));
  const std::string handshake = "< open vcan0 >< rawmode >";
  if (::send(fd, handshake.data(), handshake.size(), MSG_NOSIGNAL) < 0) throw std::runtime_error("handshake failed");
  return fd;
}

void client(std::uint16_t port, std::size_t self, std::size_t clients, double rate, double seconds,
            Clock::time_point epoch, std::barrier<>& joined, ClientResult& result) {
  const auto bus = pta::protocol::open_transport("socketcand://127.0.0.1:" + std::to_string(port) + "/vcan0");
  result.from.assign(clients, 0);
  std::vector<std::uint32_t> next(clients, 0);
  const auto take = [&](const pta::protocol::CanFrame& frame) {
    if (frame.id == flood_id) {
      ++result.flood_received;
      return;
    }
    const std::size_t sender = frame.id - first_id;
    if (sender >= clients || sender == self) return;
    std::uint32_t number = 0, sent_us = 0;
    std::memcpy(&number, frame.data.data(), 4);
    std::memcpy(&sent_us, frame.data.data() + 4, 4);
    if (number != next[sender]) ++result.out_of_order;
    next[sender] = number + 1;
    ++result.from[sender];
    ++result.received;
    const double now_us = std::chrono::duration<double, std::micro>(Clock::now() - epoch).count();
    result.latency.record((now_us - sent_us) * 1e-6);
  };
  const auto receive_until = [&](Clock::time_point until) {
    for (auto now = Clock::now(); now < until; now = Clock::now())
      if (const auto frame = bus->receive(until - now)) take(*frame);
  };
  joined.arrive_and_wait();
  receive_until(Clock::now() + std::chrono::milliseconds(200)); // every client past the bus's 5 ms start delay
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate));
  const auto count = static_cast<std::uint64_t>(rate * seconds);
  auto due = Clock::now();
  for (std::uint64_t k = 0; k < count; ++k, due += period) {
    receive_until(due);
    pta::protocol::CanFrame frame;
    frame.id = first_id + static_cast<std::uint32_t>(self);
    frame.dlc = 8;
    const auto number = static_cast<std::uint32_t>(k);
    const auto sent_us =
        static_cast<std::uint32_t>(std::chrono::duration<double, std::micro>(Clock::now() - epoch).count());
    std::memcpy(frame.data.data(), &number, 4);
    std::memcpy(frame.data.data() + 4, &sent_us, 4);
    if (bus->send(frame)) ++result.sent;
  }
  receive_until(Clock::now() + std::chrono::milliseconds(500)); // the others' last frames
}

} // namespace

int main(int argc, char** argv) try {
  if (argc != 2 && argc != 5 && argc != 6) {
    std::cerr << "usage: bus_load PORT [CLIENTS RATE_HZ SECONDS [FLOOD]]\n";
    return 2;
  }
  const auto port = static_cast<std::uint16_t>(std::stoul(argv[1]));
  const std::size_t clients = argc >= 5 ? std::stoul(argv[2]) : 10;
  const double rate = argc >= 5 ? std::stod(argv[3]) : 1000.0;  // Hz
  const double seconds = argc >= 5 ? std::stod(argv[4]) : 60.0; // s
  const bool with_flood = argc != 6 || std::string(argv[5]) != "0";
  const auto epoch = Clock::now();

  const int never_reader = with_flood ? raw_client(port) : -1;
  const int flooder = with_flood ? raw_client(port) : -1;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> flood_sent{0};
  std::thread flood_drain([&] { // the flooder reads (it floods; not reading is the other client's fault)
    std::vector<char> sink(1 << 16);
    while (flooder >= 0 && !done && ::recv(flooder, sink.data(), sink.size(), 0) > 0) {}
  });
  std::thread flood([&] {
    std::string chunk;
    for (int k = 0; k < 256; ++k) chunk += "< send 7ff 8 00 00 00 00 00 00 00 00 >";
    while (flooder >= 0 && !done &&
           ::send(flooder, chunk.data(), chunk.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(chunk.size()))
      flood_sent += 256;
  });

  std::vector<ClientResult> results(clients);
  std::barrier joined(static_cast<std::ptrdiff_t>(clients));
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < clients; ++k)
    threads.emplace_back(client, port, k, clients, rate, seconds, epoch, std::ref(joined), std::ref(results[k]));
  for (auto& thread : threads) thread.join();
  done = true;
  ::shutdown(flooder, SHUT_RDWR);
  flood.join();
  flood_drain.join();
  ::close(flooder);
  ::close(never_reader);

  pta::emulator::LatencyHistogram all;
  nlohmann::json per_client = nlohmann::json::array();
  std::uint64_t lost = 0;
  for (std::size_t k = 0; k < clients; ++k) {
    const ClientResult& r = results[k];
    std::uint64_t missing = 0;
    for (std::size_t j = 0; j < clients; ++j)
      if (j != k) missing += results[j].sent - r.from[j];
    lost += missing;
    per_client.push_back({{"sent", r.sent},
                          {"received", r.received},
                          {"lost", missing},
                          {"out_of_order", r.out_of_order},
                          {"flood_received", r.flood_received},
                          {"latency_p99_s", r.latency.quantile(0.99)}});
  }
  for (const auto& r : results) all.merge(r.latency);
  const nlohmann::json summary = {{"clients", per_client},
                                  {"lost", lost},
                                  {"latency_p50_s", all.quantile(0.5)},
                                  {"latency_p99_s", all.quantile(0.99)},
                                  {"latency_max_s", all.max()},
                                  {"flood_sent", flood_sent.load()}};
  std::cout << summary.dump() << std::endl;
  return 0;
} catch (const std::exception& e) {
  std::cerr << "bus_load: " << e.what() << '\n';
  return 2;
}
