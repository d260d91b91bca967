// Round trip over a bus: sends sensor frames at 1 kHz as the rig's sensor node would and times each until the
// controller's valve command that echoes its counter arrives. Run against a live bus and pta-controller
// (bench/run-bus-benchmarks does both). Prints p50, p99 and max in us.

#include "protocol/transport.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bus_round_trip TRANSPORT [FRAMES]\n");
    return 2;
  }
  using namespace pta::protocol;
  using clock = std::chrono::steady_clock;
  const auto bus = open_transport(argv[1]);
  const int frames = argc > 2 ? std::stoi(argv[2]) : 5000;
  std::vector<double> round_trips;
  int lost = 0;
  auto next = clock::now();
  for (int k = 0; k < frames; ++k) {
    next += std::chrono::milliseconds(1);
    std::this_thread::sleep_until(next);
    Sensor sensor;
    sensor.position = 0.018;
    sensor.pressure = 18000;
    sensor.sensor_counter = k % 256;
    CanFrame frame;
    if (!encode(sensor, frame)) return 1;
    const auto sent = clock::now();
    (void)bus->send(frame);
    bool answered = false;
    while (!answered && clock::now() - sent < std::chrono::milliseconds(20)) {
      const auto reply = bus->receive(std::chrono::milliseconds(20));
      ValveCommand command;
      if (reply && decode(*reply, command) == DecodeStatus::ok && command.sensor_counter_echo == k % 256) {
        round_trips.push_back(std::chrono::duration<double, std::micro>(clock::now() - sent).count());
        answered = true;
      }
    }
    if (!answered) ++lost;
  }
  if (round_trips.empty()) return 1;
  std::sort(round_trips.begin(), round_trips.end());
  const auto at = [&](double q) { return round_trips[static_cast<size_t>(q * (round_trips.size() - 1))]; };
  std::printf("round trip sensor -> controller -> valve over %s: %zu frames, p50 %.0f us, p99 %.0f us, max %.0f us, "
              "unanswered %d\n",
              bus->describe().c_str(), round_trips.size(), at(0.5), at(0.99), round_trips.back(), lost);
  return 0;
}
