#include "harness/run.hpp"

#include "controller/feedforward.hpp"
#include "controller/file/controller_file.hpp"
#include "emulator/rig.hpp"
#include "harness/child_process.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/candump_log.hpp"
#include "protocol/transport.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <utility>
#include <thread>

namespace pta::harness {
namespace {

using namespace protocol;
namespace fs = std::filesystem;

constexpr double period = 1e-3;   // s, the sensor frame period
constexpr double silence_limit = 5.0; // s of wall time without a sensor frame before the run is declared hung

std::string read_port(const std::string& path, ChildProcess& bus) {
  for (int k = 0; k < 200; ++k) {
    if (std::ifstream in(path); in) {
      int port = 0;
      if (in >> port && port > 0) return std::to_string(port);
    }
    if (!bus.running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  throw std::runtime_error("pta-bus did not start (" + bus.how_it_ended() + ")");
}

CanFrame test_control(int command, int argument) {
  TestControl control;
  control.test_command = command;
  control.test_argument = argument;
  CanFrame frame;
  (void)encode(control, frame);
  return frame;
}

/// Sends a frame and records it: the bus does not echo a node's own frames.
void send_recorded(Transport& bus, LogWriter& log, double t, const CanFrame& frame, std::uint64_t& frames) {
  (void)bus.send(frame);
  log.write(t, "vcan0", frame);
  ++frames;
}

void write_signals(const std::string& path, const std::vector<TraceRow>& trace) {
  std::ofstream out(path);
  out << "t,y_d,z,x3_d,p_rel,u_ff,u_fb,u,u_min,u_max,v,integrator,saturated,watchdog\n";
  char line[512];
  for (const TraceRow& r : trace) {
    std::snprintf(line, sizeof line, "%.3f,%.7f,%.7f,%.1f,%.1f,%.8f,%.8f,%.8f,%.8f,%.8f,%.6f,%.1f,%d,%d\n", r.t, r.y_d,
                  r.z, r.x3_d, r.p_rel, r.u_ff, r.u_fb, r.u_ff + r.u_fb, r.u_min, r.u_max, r.v, r.integrator,
                  r.saturated ? 1 : 0, r.watchdog ? 1 : 0);
    out << line;
  }
}

double read_overruns(const std::string& stats) {
  std::ifstream in(stats);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("\"overruns\": ");
  return at == std::string::npos ? 0.0 : std::stod(text.substr(at + 12));
}

} // namespace

bool RunResult::passed() const {
  if (!error.empty()) return false;
  for (const auto& p : processes)
    if (p.failed) return false;
  for (const auto& c : checks)
    if (!c.passed && !c.check.probe) return false;
  return true;
}

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  if (s.target == Target::rig && !options.rig_allowed)
    throw std::runtime_error(s.file + ": target is a rig: run with --rig to drive real hardware");
  const std::string bin = options.bin_dir;
  const std::string controller_build =
      s.controller_build.empty() ? bin + "/pta-controller" : fs::absolute(s.controller_build).string();
  if (s.target == Target::rig && !options.bus.empty())
    throw std::runtime_error(s.file + ": a rig brings its own bus (rig_transport); --bus is for the emulator");
  std::vector<std::string> programs = {controller_build};
  if (s.target == Target::emulator) programs.push_back(bin + "/pta-emulator");
  if (s.target == Target::emulator && options.bus.empty()) programs.push_back(bin + "/pta-bus");
  for (const std::string& program : programs)
    if (!fs::exists(program))
      throw std::runtime_error("missing executable " + program + " (build the project first)");
  fs::create_directories(options.out_dir);
  const std::string out = options.out_dir;

  const file::ControllerFile controller_file = file::load_controller(s.controller_path);
  const model::Plant controller_model = file::load_plant(controller_file.model_path);
  const model::Plant rig_plant = file::load_plant(s.plant_path);
  const double initial_pressure =
      controller::feedforward(rig_plant, controller::Reference{s.initial_position, 0.0, 0.0, 0.0}).x_d.p_rel;

  RunResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<ChildProcess>> children;
  ChildProcess* emulator = nullptr;
  ChildProcess* controller = nullptr;
  std::string transport = s.rig_transport;
  const bool lockstep = s.clock == Clock::lockstep;
  if (s.target == Target::emulator && !options.bus.empty()) {
    transport = options.bus;
  } else if (s.target == Target::emulator) {
    fs::remove(out + "/bus.port"); // a previous run's port is not this bus's
    auto bus = std::make_unique<ChildProcess>(
        "pta-bus", std::vector<std::string>{bin + "/pta-bus", "--port", "0", "--port-file", out + "/bus.port"},
        out + "/bus.log");
    transport = "socketcand://127.0.0.1:" + read_port(out + "/bus.port", *bus) + "/vcan0";
    children.push_back(std::move(bus));
  }
  if (s.target == Target::emulator) {
    std::vector<std::string> args = {bin + "/pta-emulator", s.plant_path, "--transport", transport, "--test-mode",
                                     "--duration", std::to_string(s.duration), "--initial-pressure",
                                     std::to_string(initial_pressure), "--seed", std::to_string(s.seed),
                                     "--position-noise", std::to_string(s.position_noise), "--pressure-noise",
                                     std::to_string(s.pressure_noise), "--stats", out + "/emulator.json"};
    if (lockstep) args.insert(args.end(), {"--lockstep", "--lockstep-harness"});
    for (const auto& [name, value] : s.effects) args.insert(args.end(), {"--effect", name + "=" + std::to_string(value)});
    children.push_back(std::make_unique<ChildProcess>("pta-emulator", args, out + "/emulator.log"));
    emulator = children.back().get();
  }
  children.push_back(std::make_unique<ChildProcess>(
      "controller build", std::vector<std::string>{controller_build, s.controller_path, "--transport", transport},
      out + "/controller.log"));
  controller = children.back().get();

  const auto bus = open_transport(transport);
  LogWriter log(out + "/frames.log");
  const auto steps = static_cast<std::uint64_t>(std::llround(s.duration / period));
  std::uint64_t sensors = 0;
  size_t next_move = 0, next_injection = 0;
  bool killed = false;
  CounterCheck sensor_counter;
  TraceRow row;
  auto last_sensor = std::chrono::steady_clock::now();
  auto last_progress = last_sensor;
  const auto log_of = [&](const ChildProcess& child) {
    return out + "/" + (&child == emulator ? "emulator" : &child == controller ? "controller" : "bus") + ".log";
  };
  const auto note_ended = [&](ChildProcess& child) {
    // The emulator ends by itself at the scenario's duration; the last frames may have been dropped by a fault.
    const bool expected = &child == emulator && child.ended_cleanly();
    result.processes.push_back({child.name(), child.how_it_ended(), !expected, static_cast<double>(sensors) * period,
                                log_of(child)});
  };
  std::vector<ChildProcess*> watched;
  for (auto& c : children) watched.push_back(c.get());

  std::optional<CanFrame> first_frame;
  if (lockstep) {
    // The start signal until the first sensor frame arrives (the emulator waits for the controller and for us).
    while (!first_frame && result.error.empty()) {
      (void)bus->send(test_control(3, 0));
      if (auto frame = bus->receive(std::chrono::milliseconds(50)); frame && frame->id == Message<Sensor>::spec.id)
        first_frame = frame;
      else if (std::chrono::steady_clock::now() - wall_start > std::chrono::duration<double>(silence_limit))
        result.error = "the emulator sent no sensor frame within " + std::to_string(silence_limit) + " s";
      for (ChildProcess* child : watched)
        if (result.error.empty() && !child->running())
          result.error = child->name() + " " + child->how_it_ended() + " before the run started (see its log in " +
                         out + ")";
    }
  }

  while (result.error.empty() && sensors < steps) {
    const auto frame = first_frame ? std::exchange(first_frame, std::nullopt) : bus->receive(std::chrono::milliseconds(20));
    const double t = static_cast<double>(sensors) * period;
    if (!bus->error().empty()) {
      result.error = "bus: " + bus->error();
      break;
    }
    for (ChildProcess* child : watched)
      if (!child->running() && std::none_of(result.processes.begin(), result.processes.end(),
                                            [&](const ProcessReport& p) { return p.name == child->name(); })) {
        note_ended(*child);
        if (result.processes.back().failed) result.error = child->name() + " " + child->how_it_ended() +
                                                           " at t = " + std::to_string(t) + " s";
      }
    if (!result.error.empty()) break;
    if (!frame && emulator != nullptr && !emulator->running()) break; // its last frames have all arrived
    if (!frame) {
      if (std::chrono::steady_clock::now() - last_sensor > std::chrono::duration<double>(silence_limit)) {
        result.error = "no sensor frame for " + std::to_string(silence_limit) + " s at t = " + std::to_string(t) +
                       " s: a process hangs";
        break;
      }
      continue;
    }
    ++result.frames;
    if (frame->id != Message<Sensor>::spec.id) {
      log.write(t, "vcan0", *frame);
      if (result.trace.empty()) continue;
      TraceRow& current = result.trace.back();
      if (ControllerStatusA a; decode(*frame, a) == DecodeStatus::ok) {
        current.y_d = a.reference_position;
        current.x3_d = a.pressure_reference;
        current.saturated = a.saturated != 0.0;
        current.has_status = true;
      } else if (ControllerStatusB b; decode(*frame, b) == DecodeStatus::ok) {
        current.u_ff = b.feedforward_flow;
        current.u_fb = b.feedback_flow;
        current.integrator = b.integrator_pressure;
        current.has_status = true;
      } else if (ValveCommand v; decode(*frame, v) == DecodeStatus::ok) {
        current.v = v.spool_position;
        current.valve_answered = true;
      }
      continue;
    }
    Sensor sensor;
    if (decode(*frame, sensor) != DecodeStatus::ok) {
      // A corrupted sensor frame (a fault): recorded, not a period of its own, but answered in lockstep.
      log.write(t, "vcan0", *frame);
      if (lockstep) send_recorded(*bus, log, t, test_control(2, 0), result.frames);
      continue;
    }
    const CounterStatus counter = sensor_counter.check(static_cast<std::uint8_t>(sensor.sensor_counter));
    if (counter == CounterStatus::repeated) continue;
    sensors += counter == CounterStatus::jumped ? 1 + static_cast<std::uint64_t>(sensor_counter.missed) : 1;
    last_sensor = std::chrono::steady_clock::now();
    const double now = static_cast<double>(sensors) * period;
    log.write(now, "vcan0", *frame);
    // The new period starts from the last one's controller status (it updates at 500 Hz per frame kind).
    row = result.trace.empty() ? TraceRow{} : result.trace.back();
    row.t = now;
    row.z = sensor.position;
    row.p_rel = sensor.pressure;
    row.watchdog = sensor.valve_watchdog != 0.0;
    row.valve_answered = false;
    const model::PlantState measured{row.z, 0.0, row.p_rel};
    row.u_max = controller_model.valve_mass_flow(measured, 1.0);
    row.u_min = controller_model.valve_mass_flow(measured, -1.0);
    result.trace.push_back(row);
    while (next_move < s.moves.size() && now + 0.5 * period >= s.moves[next_move].at) {
      MotionCommand command;
      command.target_position = s.moves[next_move].target;
      command.transition_time = s.moves[next_move].duration;
      command.move_id = static_cast<double>(++next_move);
      CanFrame out_frame;
      if (encode(command, out_frame)) send_recorded(*bus, log, now, out_frame, result.frames);
    }
    while (next_injection < s.injections.size() && now + 0.5 * period >= s.injections[next_injection].at) {
      const Injection& injection = s.injections[next_injection++];
      TestInject inject;
      inject.inject_kind = static_cast<double>(*emulator::inject_kind_named(injection.kind));
      inject.inject_enable = 1;
      inject.inject_parameter = injection.value;
      CanFrame out_frame;
      if (encode(inject, out_frame)) send_recorded(*bus, log, now, out_frame, result.frames);
    }
    if (!killed && s.kill_controller_at >= 0.0 && now >= s.kill_controller_at) {
      controller->kill_now();
      killed = true;
      // A controller that dies mid-move fails the run, even when the scenario itself killed it: the report shows
      // what the rig did about it (the valve watchdog).
      result.processes.push_back({controller->name(), controller->how_it_ended() + " (killed mid-run by the scenario)",
                                  true, now, out + "/controller.log"});
    }
    if (lockstep) send_recorded(*bus, log, now, test_control(2, static_cast<int>(sensor.sensor_counter)), result.frames);
    if (options.progress && std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      last_progress = std::chrono::steady_clock::now();
      spdlog::info("{}: {:.1f} of {:.1f} s emulated, {:.1f} s wall", s.name, now, s.duration,
                   std::chrono::duration<double>(last_progress - wall_start).count());
    }
  }
  if (emulator != nullptr) (void)emulator->wait(5.0);
  // The controller first and the bus last, so that no process sees the bus vanish under it.
  for (auto it = watched.rbegin(); it != watched.rend(); ++it) {
    ChildProcess* child = *it;
    const bool reported = std::any_of(result.processes.begin(), result.processes.end(),
                                      [&](const ProcessReport& p) { return p.name == child->name(); });
    if (reported) continue;
    if (!child->running()) {
      note_ended(*child);
      continue;
    }
    child->stop();
    result.processes.push_back({child->name(), "stopped at the end of the run (" + child->how_it_ended() + ")", false,
                                static_cast<double>(sensors) * period, log_of(*child)});
  }
  write_signals(out + "/signals.csv", result.trace);
  if (emulator != nullptr) result.overruns = read_overruns(out + "/emulator.json");
  result.checks = evaluate_checks(s, result.trace, result.overruns);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

} // namespace pta::harness
