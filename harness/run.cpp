#include "harness/run.hpp"

#include "controller/file/controller_file.hpp"
#include "controller/node.hpp"
#include "emulator/command_line.hpp"
#include "emulator/node.hpp"
#include "emulator/rig.hpp"
#include "harness/child_process.hpp"
#include "harness/recorder.hpp"
#include "harness/signals_csv.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/candump_log.hpp"
#include "protocol/text_digits.hpp"
#include "protocol/transport.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <thread>

#include <unistd.h>

namespace pta::harness {
namespace {

using namespace protocol;
namespace fs = std::filesystem;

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



/// The emulator's missed deadlines from its statistics file; an error when the file is missing or not its JSON.
double read_overruns(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, false);
  if (stats.is_discarded() || !stats.contains("overruns") || !stats["overruns"].is_number())
    throw std::runtime_error(path + ": no emulator statistics (\"overruns\") in it");
  return stats["overruns"].get<double>();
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

namespace {


/// What every target needs before it starts: the controller's file and model, the rig the scenario asks for.
struct RunSetup {
  file::ControllerFile controller_file;
  model::Plant controller_model;
  model::Plant rig_plant;
  emulator::RigDescription rig;
};

RunSetup prepare(const Scenario& s) {
  file::ControllerFile controller_file = file::load_controller(s.controller_path);
  model::Plant controller_model = file::load_plant(controller_file.model_path);
  // Acceptance runs usually give the controller the rig's own plant file: read once.
  std::error_code ignored;
  model::Plant rig_plant = fs::equivalent(controller_file.model_path, s.plant_path, ignored)
                               ? controller_model
                               : file::load_plant(s.plant_path);
  emulator::RigDescription rig = describe_rig(s, rig_plant);
  const double control_period = controller_file.settings.control_period;
  if (control_period != rig.settings.period)
    throw std::runtime_error(s.controller_path + ": control_period " + emulator::exact_text(control_period) +
                             " s differs from the rig's sensor period " + emulator::exact_text(rig.settings.period) +
                             " s: the controller steps once per sensor frame");
  return {std::move(controller_file), std::move(controller_model), std::move(rig_plant), std::move(rig)};
}

/// The checks and the files every run leaves, whichever target ran it.
void finish(const Scenario& s, const std::string& out, RunResult& result,
            std::chrono::steady_clock::time_point wall_start) {
  write_signals(out + "/signals.csv", result.trace);
  result.checks =
      evaluate_checks(s, result.trace, {result.overruns, static_cast<double>(result.sensor_frames_lost)});
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
}

template <class Handler>
void drain(Transport& bus, const Handler& handle) {
  while (const auto frame = bus.receive(std::chrono::nanoseconds(0))) handle(*frame);
}

/// The inproc target: the rig, the controller node and the recorder in this thread, on an in-process bus with the
/// same codec and the same frames as the processes; each period runs the rig's step, then every node's frames.
RunResult run_inproc(const Scenario& s, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const std::string out = options.out_dir;
  const RunSetup setup = prepare(s);
  const emulator::Rig rig(setup.rig_plant, setup.rig.settings);
  emulator::RigState state = rig.start(setup.rig.initial_pressure);
  const double period = setup.rig.settings.period;
  const controller::Controller controller(setup.controller_model, setup.controller_file.settings);

  static std::atomic<unsigned> runs{0};
  const std::string bus_name = "inproc:run-" + std::to_string(::getpid()) + "-" + std::to_string(runs++);
  const auto emulator_bus = open_transport(bus_name), controller_bus = open_transport(bus_name),
             harness_bus = open_transport(bus_name);
  controller::ControllerNode node(controller, *controller_bus);
  RunResult result;
  LogWriter log(out + "/frames.log", "vcan0");
  bool killed = false;
  // The loop runs the nodes in turn, so nothing waits for the harness's lockstep answers: none are sent (they would
  // be a quarter of the frames).
  Recorder recorder(s, period, setup.controller_model, *harness_bus, log, result, false, [&](double now) {
    if (!killed && s.kill_controller_at >= 0.0 && now >= s.kill_controller_at) {
      killed = true;
      result.processes.push_back({"controller build", "killed mid-run by the scenario (in-process: stopped)", true,
                                  now, out + "/frames.log"});
    }
  });
  node.announce();
  (void)harness_bus->send(test_control(TestCommand::lockstep_start, 0));
  emulator::RigNode rig_node(rig, state, *emulator_bus, false);
  while (!recorder.finished() && state.time < s.duration - 0.5 * period) {
    rig_node.receive_pending();
    rig_node.step();
    drain(*controller_bus, [&](const CanFrame& frame) {
      if (!killed) node.handle(frame);
    });
    drain(*harness_bus, [&](const CanFrame& frame) { recorder.on_frame(frame); });
  }
  drain(*harness_bus, [&](const CanFrame& frame) { recorder.on_frame(frame); });
  finish(s, out, result, wall_start);
  return result;
}

/// The emulator and rig targets: the bus, the emulator and the controller build as processes (or the rig's bus).
RunResult run_processes(const Scenario& s, const RunOptions& options) {
  const std::string bin = options.bin_dir;
  const std::string controller_build =
      s.controller_build.empty() ? bin + "/pta-controller" : fs::absolute(s.controller_build).string();
  std::vector<std::string> programs = {controller_build};
  if (s.target == Target::emulator) programs.push_back(bin + "/pta-emulator");
  if (s.target == Target::emulator && options.bus.empty()) programs.push_back(bin + "/pta-bus");
  for (const std::string& program : programs)
    if (!fs::exists(program))
      throw std::runtime_error("missing executable " + program + " (build the project first)");
  const std::string out = options.out_dir;
  const RunSetup setup = prepare(s);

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
    std::vector<std::string> args = {bin + "/pta-emulator"};
    for (std::string& arg : emulator::rig_arguments(setup.rig)) args.push_back(std::move(arg));
    args.insert(args.end(), {"--transport", transport, "--duration", emulator::exact_text(s.duration), "--stats",
                             out + "/emulator.json"});
    if (lockstep) args.insert(args.end(), {"--lockstep", "--lockstep-harness"});
    children.push_back(std::make_unique<ChildProcess>("pta-emulator", args, out + "/emulator.log"));
    emulator = children.back().get();
  }
  children.push_back(std::make_unique<ChildProcess>(
      "controller build", std::vector<std::string>{controller_build, s.controller_path, "--transport", transport},
      out + "/controller.log"));
  controller = children.back().get();

  const auto bus = open_transport(transport);
  LogWriter log(out + "/frames.log", "vcan0");
  bool killed = false;
  auto last_progress = std::chrono::steady_clock::now();
  Recorder recorder(s, setup.rig.settings.period, setup.controller_model, *bus, log, result, lockstep,
                    [&](double now) {
    if (!killed && s.kill_controller_at >= 0.0 && now >= s.kill_controller_at) {
      controller->kill_now();
      killed = true;
      // A controller that dies mid-move fails the run, even when the scenario itself killed it: the report shows
      // what the rig did about it (the valve watchdog).
      result.processes.push_back({controller->name(), controller->how_it_ended() + " (killed mid-run by the scenario)",
                                  true, now, out + "/controller.log"});
    }
    if (options.progress && std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(2)) {
      last_progress = std::chrono::steady_clock::now();
      const std::vector<CheckResult> so_far = evaluate_finished_checks(s, result.trace, now);
      const auto failed = std::find_if(so_far.begin(), so_far.end(), [](const CheckResult& c) { return !c.passed; });
      const auto passing = std::count_if(so_far.begin(), so_far.end(), [](const CheckResult& c) { return c.passed; });
      spdlog::info("{}: {:.1f} of {:.1f} s emulated, {:.1f} s wall; checks so far: {} of {} pass{}", s.name, now,
                   s.duration, std::chrono::duration<double>(last_progress - wall_start).count(), passing,
                   so_far.size(), failed == so_far.end() ? "" : " (" + failed->name + ": " + failed->message + ")");
    }
  });
  auto last_sensor = std::chrono::steady_clock::now();
  const auto log_of = [&](const ChildProcess& child) {
    return out + "/" + (&child == emulator ? "emulator" : &child == controller ? "controller" : "bus") + ".log";
  };
  const auto note_ended = [&](ChildProcess& child) {
    // The emulator ends by itself at the scenario's duration; the last frames may have been dropped by a fault.
    const bool expected = &child == emulator && child.ended_cleanly();
    result.processes.push_back({child.name(), child.how_it_ended(), !expected, recorder.now(), log_of(child)});
  };
  std::vector<ChildProcess*> watched;
  for (auto& c : children) watched.push_back(c.get());

  std::optional<CanFrame> first_frame;
  if (lockstep) {
    // The start signal until the first sensor frame arrives (the emulator waits for the controller and for us).
    while (!first_frame && result.error.empty()) {
      (void)bus->send(test_control(TestCommand::lockstep_start, 0));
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

  while (result.error.empty() && !recorder.finished()) {
    const auto frame = first_frame ? std::exchange(first_frame, std::nullopt) : bus->receive(std::chrono::milliseconds(20));
    const double t = recorder.now();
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
    if (frame->id == Message<Sensor>::spec.id) last_sensor = std::chrono::steady_clock::now();
    recorder.on_frame(*frame);
  }
  // The last period's controller status and valve command follow its sensor frame; wait briefly for them so that the
  // last row is as complete as the others (and as the inproc target's).
  const auto tail_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  while (result.error.empty() && !result.trace.empty() && !result.trace.back().valve_answered && !killed &&
         std::chrono::steady_clock::now() < tail_end)
    if (const auto frame = bus->receive(std::chrono::milliseconds(10)); frame && frame->id != Message<Sensor>::spec.id)
      recorder.on_frame(*frame);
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
                                recorder.now(), log_of(*child)});
  }
  if (emulator != nullptr && result.error.empty()) {
    try {
      result.overruns = read_overruns(out + "/emulator.json");
    } catch (const std::exception& e) {
      result.error = e.what();
    }
  }
  finish(s, out, result, wall_start);
  return result;
}

} // namespace

emulator::RigDescription describe_rig(const Scenario& s, const model::Plant& rig_plant) {
  emulator::RigDescription rig;
  rig.plant_path = s.plant_path;
  emulator::RigSettings& settings = rig.settings;
  settings.test_mode = true;
  settings.seed = s.seed;
  settings.conditions.sensor.position_noise = s.position_noise;
  settings.conditions.sensor.pressure_noise = s.pressure_noise;
  for (const auto& [name, value] : s.effects) emulator::condition_named(name)->field(settings.conditions) = value;
  const std::optional<double> rest = rig_plant.rest_pressure(s.initial_position);
  if (!rest)
    throw std::runtime_error(s.file + ": initial_position " + emulator::exact_text(s.initial_position) +
                             " m: the plant " + s.plant_path + " rests there at no pressure of its maps' range");
  rig.initial_pressure = *rest;
  return rig;
}

RunResult run_scenario(const Scenario& s, const RunOptions& options) {
  if (s.target == Target::rig && !options.rig_allowed)
    throw std::runtime_error(s.file + ": target is a rig: run with --rig to drive real hardware");
  if (s.target != Target::emulator && !options.bus.empty())
    throw std::runtime_error(s.file + ": a rig brings its own bus (rig_transport) and inproc has its own; --bus is "
                             "for the emulator");
  fs::create_directories(options.out_dir);
  return s.target == Target::inproc ? run_inproc(s, options) : run_processes(s, options);
}

} // namespace pta::harness
