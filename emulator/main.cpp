// pta-emulator: the rig's nodes (valve driver, sensor node, plant) on a bus, in real time or in lockstep.

#include "common/file_output.hpp"
#include "emulator/command_line.hpp"
#include "emulator/latency.hpp"
#include "emulator/node.hpp"
#include "emulator/rig.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/bus/bus_server.hpp"
#include "protocol/transport.hpp"

#include "common/program.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <nlohmann/json.hpp>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>

namespace {

using namespace pta;

std::atomic<bool> stop_requested{false};
void request_stop(int) { stop_requested = true; }

constexpr const char* bad_frame_names[] = {"unknown id",
                                           "wrong length",
                                           "value out of range",
                                           "counter jump",
                                           "test frame outside test mode",
                                           "frame of the rig's own ids from another sender"};
static_assert(std::size(bad_frame_names) == static_cast<size_t>(emulator::BadFrame::count));

/// Logs the bad-frame counts at most once a second, and only when they changed.
struct BadFrameLog {
  std::array<std::uint64_t, static_cast<size_t>(emulator::BadFrame::count)> reported{};
  double last_time = -1.0;
  void update(const emulator::RigState& state, double now) {
    if (now - last_time < 1.0 || state.bad_frames == reported) return;
    last_time = now;
    for (size_t k = 0; k < reported.size(); ++k)
      if (state.bad_frames[k] != reported[k])
        spdlog::warn("bad frames: {} {} (total {})", state.bad_frames[k] - reported[k], bad_frame_names[k],
                     state.bad_frames[k]);
    reported = state.bad_frames;
  }
};

std::uint64_t total_bad(const emulator::RigState& state) {
  std::uint64_t sum = 0;
  for (const auto n : state.bad_frames) sum += n;
  return sum;
}

double monotonic_now() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + static_cast<double>(now.tv_nsec) * 1e-9;
}

timespec to_timespec(double seconds) {
  timespec out{};
  out.tv_sec = static_cast<time_t>(seconds);
  out.tv_nsec = static_cast<long>((seconds - static_cast<double>(out.tv_sec)) * 1e9);
  return out;
}

void send_status(protocol::Transport& bus, emulator::RigNode& node, const emulator::LatencyHistogram& latency,
                 std::uint64_t overruns) {
  protocol::EmulatorStatus status;
  status.wake_latency_p99 = std::min(latency.quantile(0.99), 0.065535);
  status.wake_latency_max = std::min(latency.max(), 0.065535);
  status.overruns = static_cast<double>(std::min<std::uint64_t>(overruns, 65535));
  status.bad_frames = static_cast<double>(std::min<std::uint64_t>(total_bad(node.state()), 65535));
  protocol::CanFrame frame;
  if (protocol::encode(status, frame)) (void)bus.send(frame);
  node.send_heartbeat();
}

/// Absolute-deadline loop; returns the number of overruns.
std::uint64_t run_real_time(protocol::Transport& bus, const emulator::Rig& rig, emulator::RigState& state,
                            double duration, emulator::LatencyHistogram& latency) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    spdlog::warn("mlockall not permitted ({}): pages may fault in the loop", std::strerror(errno));
  sched_param priority{};
  priority.sched_priority = 80;
  if (sched_setscheduler(0, SCHED_FIFO, &priority) != 0)
    spdlog::warn("SCHED_FIFO not permitted ({}): running best effort at normal priority", std::strerror(errno));
  emulator::RigNode node(rig, state, bus, false);
  const double period = rig.settings().period;
  const double start = monotonic_now();
  double deadline = start;
  std::uint64_t overruns = 0;
  BadFrameLog log;
  for (std::uint64_t k = 1; !stop_requested && (duration <= 0.0 || state.time < duration - 0.5 * period); ++k) {
    deadline += period;
    const timespec wake = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR && !stop_requested) {}
    const double now = monotonic_now();
    latency.record(now - deadline);
    if (now - deadline > period) {
      // Missed whole periods: count them and go on from the last one missed, on the sampling grid, rather than
      // bursting to catch up. Restarting from `now` shifted the grid by the fraction of a period each time, so the
      // sensor rate fell below 1000 Hz by more than the overruns said.
      const auto missed = static_cast<std::uint64_t>((now - deadline) / period);
      overruns += missed;
      deadline += static_cast<double>(missed) * period;
    }
    node.receive_pending();
    node.step();
    if (k % 100 == 0) send_status(bus, node, latency, overruns);
    log.update(state, now - start);
    if (!bus.error().empty()) throw std::runtime_error(bus.error());
  }
  return overruns;
}

/// Lockstep: a step happens only when the controller (and the harness, if it takes part) answered the last sensor
/// frame; as fast as they allow.
void run_lockstep(protocol::Transport& bus, const emulator::Rig& rig, emulator::RigState& state, double duration,
                  bool with_harness, double silence_limit) {
  emulator::RigNode node(rig, state, bus, with_harness);
  const double period = rig.settings().period;
  BadFrameLog log;
  const double start = monotonic_now();
  // The first sensor frame goes out once every participant is on the bus, so that none misses it; the heartbeat
  // calls the roll (ControllerNode::handle).
  node.send_heartbeat();
  while (!node.everyone_present()) {
    node.receive(std::chrono::milliseconds(10));
    if (stop_requested) return;
    if (monotonic_now() - start > silence_limit)
      throw std::runtime_error(std::string("lockstep: ") +
                               (state.controller_seen ? "no start from the harness" : "no controller heartbeat") +
                               " within " + std::to_string(silence_limit) + " s");
  }
  while (!stop_requested && (duration <= 0.0 || state.time < duration - 0.5 * period)) {
    node.step();
    const double asked = monotonic_now();
    while (!node.answered()) {
      node.receive(std::chrono::milliseconds(10));
      if (stop_requested) return;
      if (monotonic_now() - asked > silence_limit)
        throw std::runtime_error("lockstep: no answer to sensor frame " + std::to_string(state.sensor_counter) +
                                 " at t = " + std::to_string(state.time) + " s within " +
                                 std::to_string(silence_limit) + " s");
    }
    log.update(state, monotonic_now() - start);
    if (!bus.error().empty()) throw std::runtime_error(bus.error());
  }
}

/// The bus served from this process on "ADDRESS:PORT", its port written to `port_file` (if given) once listening.
std::unique_ptr<protocol::Transport> serve_here(const std::string& address_port, const std::string& port_file,
                                                protocol::HostedBus::Serving serving,
                                                const protocol::TransportOptions& options) {
  const size_t colon = address_port.rfind(':');
  char* end = nullptr;
  const long port = colon == std::string::npos ? -1 : std::strtol(address_port.c_str() + colon + 1, &end, 10);
  if (colon == std::string::npos || end == address_port.c_str() + colon + 1 || *end != '\0' || port < 0 || port > 65535)
    throw std::invalid_argument("--serve-bus " + address_port + ": expected ADDRESS:PORT, PORT in 0..65535");
  auto bus = std::make_unique<protocol::HostedBus>(address_port.substr(0, colon), static_cast<std::uint16_t>(port),
                                                   "vcan0", serving, options);
  if (!port_file.empty()) protocol::write_port_file(port_file, bus->port());
  if (!bus->loopback_only())
    spdlog::warn("--serve-bus {} is reachable from other hosts: anyone there can send any frame on this bus, the "
                 "valve's included (docs/wire-protocol.md)",
                 address_port);
  return bus;
}

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"pta-emulator: the PTA rig (valve driver, sensor node, plant) on a CAN bus"};
  pta::program::set_up(app, "pta-emulator");
  const emulator::EmulatorOptions options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pta::usage_exit(app, e);
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  try {
    const emulator::EmulatorCommandLine line = options.command_line();
    const emulator::RigSettings& settings = line.rig.settings;
    const model::Plant plant = file::load_plant(line.rig.plant_path);
    const emulator::Rig rig(plant, settings);
    emulator::RigState state = rig.start(line.rig.initial_pressure);
    const std::unique_ptr<protocol::Transport> bus =
        line.serve_bus.empty() ? protocol::open_transport(line.transport, line.transport_options)
                               : serve_here(line.serve_bus, line.port_file,
                                            line.lockstep ? protocol::HostedBus::Serving::callers_thread
                                                          : protocol::HostedBus::Serving::own_thread,
                                            line.transport_options);
    spdlog::info("{} on {}{}{}", line.rig.plant_path, bus->describe(), line.lockstep ? ", lockstep" : ", real time",
                 settings.test_mode ? ", test mode" : "");
    emulator::LatencyHistogram latency;
    std::uint64_t overruns = 0;
    if (line.lockstep) run_lockstep(*bus, rig, state, line.duration, line.lockstep_harness, line.silence_limit);
    else overruns = run_real_time(*bus, rig, state, line.duration, latency);
    spdlog::info("ran {:.3f} s emulated; valve commands {}; bad frames {}; malformed transport input {}", state.time,
                 state.valve_commands, total_bad(state), bus->malformed_input());
    if (const auto* served = dynamic_cast<const protocol::HostedBus*>(bus.get()))
      if (const std::string trouble = protocol::describe_trouble(served->counters()); !trouble.empty())
        spdlog::warn("served bus: {}", trouble);
    if (!line.lockstep)
      spdlog::info("wake-up latency p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us; overruns {}",
                   latency.quantile(0.5) * 1e6, latency.quantile(0.99) * 1e6, latency.max() * 1e6, overruns);
    if (!line.stats_path.empty()) {
      const nlohmann::json stats = {{"emulated_s", state.time},
                                    {"valve_commands", state.valve_commands},
                                    {"bad_frames", total_bad(state)},
                                    {"latency_p50_s", latency.quantile(0.5)},
                                    {"latency_p99_s", latency.quantile(0.99)},
                                    {"latency_p999_s", latency.quantile(0.999)},
                                    {"late_ticks", latency.later_than(settings.period)},
                                    {"latency_max_s", latency.max()},
                                    {"overruns", overruns},
                                    {"watchdog_tripped", state.watchdog_tripped}};
      common::write_file(line.stats_path, stats.dump() + '\n');
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return pta::exit_bad_input;
  }
  return 0;
}
