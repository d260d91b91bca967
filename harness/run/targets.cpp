#include "harness/run/targets.hpp"

#include "controller/node.hpp"
#include "emulator/node.hpp"
#include "harness/io/child_process.hpp"
#include "harness/io/interrupt.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <csignal>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace pta::harness {
namespace {

using namespace protocol;
namespace fs = std::filesystem;
using WallClock = std::chrono::steady_clock;

constexpr double silence_limit = 5.0; // s of wall time without a sensor frame before the run is declared hung

/// The in-process target: the rig node and the controller node in this thread, on an in-process bus with the same
/// codec and the same frames as the processes. When the harness has no frame waiting, the nodes run one period: the
/// rig steps and sends its sensor frames, the controller answers. Nothing waits for the harness's lockstep answers,
/// so none are sent (they would be a quarter of the frames).
class InprocTarget final : public RunTarget {
public:
  InprocTarget(const Scenario& s, const RunSetup& setup, const RunOptions& options)
      : scenario_(s), frames_path_(options.out_dir + "/" + recorded_name(frames_log_name, options.compress)),
        rig_(setup.rig_plant, setup.rig.settings), state_(rig_.start(setup.rig.initial_pressure)),
        controller_(setup.controller_model, setup.controller_file.settings), bus_name_(unique_bus_name()),
        emulator_bus_(open_transport(bus_name_)), controller_bus_(open_transport(bus_name_)),
        harness_bus_(open_transport(bus_name_)), rig_node_(rig_, state_, *emulator_bus_, false),
        controller_node_(controller_, *controller_bus_, true) {}

  Transport& bus() override { return *harness_bus_; }
  bool answers_lockstep() const override { return false; }

  void start(RunResult&) override {
    controller_node_.announce();
    (void)harness_bus_->send(test_control(TestCommand::lockstep_start, 0));
  }

  std::optional<CanFrame> next_frame(double, RunResult&) override {
    const double period = rig_.settings().period;
    while (true) {
      if (auto frame = harness_bus_->receive(std::chrono::nanoseconds(0))) return frame;
      if (state_.time >= scenario_.duration - 0.5 * period) return std::nullopt;
      rig_node_.receive_pending();
      rig_node_.step();
      while (const auto frame = controller_bus_->receive(std::chrono::nanoseconds(0)))
        if (!controller_killed_) controller_node_.handle(*frame);
    }
  }

  void kill_controller(double now, RunResult& result) override {
    controller_killed_ = true;
    result.controller_stopped_at = now;
    result.processes.push_back({controller_process_name, "killed mid-run by the scenario (in-process: stopped)", true,
                                now, frames_path_, true});
  }

  void stop_controller(double now, RunResult& result) override {
    if (controller_killed_) return;
    controller_node_.close_valve();
    controller_killed_ = true;
    result.controller_stopped_at = now;
    result.processes.push_back(
        {controller_process_name, "stopped: the run was cut short (valve closed)", false, now, frames_path_});
  }

  void finish(Recorder& recorder, RunResult&) override {
    while (const auto frame = harness_bus_->receive(std::chrono::nanoseconds(0))) recorder.on_frame(*frame);
  }

private:
  static std::string unique_bus_name() {
    static std::atomic<unsigned> runs{0};
    return "inproc:run-" + std::to_string(::getpid()) + "-" + std::to_string(runs++);
  }

  const Scenario& scenario_;
  std::string frames_path_; ///< the run's frame log, which a stopped controller's report points at
  emulator::Rig rig_;
  emulator::RigState state_;
  controller::Controller controller_;
  std::string bus_name_;
  std::unique_ptr<Transport> emulator_bus_, controller_bus_, harness_bus_;
  emulator::RigNode rig_node_;
  controller::ControllerNode controller_node_;
  bool controller_killed_ = false;
};

/// The emulator's missed deadlines from its statistics file; an error when the file is missing or not its JSON.
double read_overruns(const std::string& path) {
  std::ifstream in(path);
  const nlohmann::json stats = nlohmann::json::parse(in, nullptr, false);
  if (stats.is_discarded() || !stats.contains("overruns") || !stats["overruns"].is_number())
    throw std::runtime_error(path + ": no emulator statistics (\"overruns\") in it");
  return stats["overruns"].get<double>();
}

/// The controller build's command line: CONTROLLER_FILE --transport SPEC, and --test-mode against the emulator (whose
/// lockstep the build must follow); never against a rig, where no test frame is sent.
std::vector<std::string> controller_arguments(const std::string& build, const Scenario& s,
                                              const std::string& transport) {
  std::vector<std::string> args = {build, "--transport", transport};
  if (s.target == Target::emulator) args.emplace_back("--test-mode");
  args.insert(args.end(), {"--", s.controller_path}); // a path is never an option
  return args;
}

/// The emulator and rig targets: the controller build as a process, with pta-emulator on a bus served by the harness
/// against the emulator (or on the bus given with --bus), on the rig's own bus against a rig. Supervises them: a
/// process that ends before the run is over fails it, a silent bus hangs it, and at the end they stop controller first.
/// They share one process group, apart from the terminal's, so that Ctrl-C reaches the harness alone and it stops them
/// in order; each has a parent-death signal for a harness that dies.
class ProcessTarget final : public RunTarget {
public:
  ProcessTarget(const Scenario& s, const RunSetup& setup, const RunOptions& options)
      : out_(options.out_dir), lockstep_(s.clock == Clock::lockstep), duration_(s.duration),
        period_(setup.rig.settings.period), wall_start_(WallClock::now()) {
    const std::string bin = options.bin_dir;
    const std::string controller_build =
        s.controller_build.empty() ? bin + "/pta-controller" : fs::absolute(s.controller_build).string();
    std::vector<std::string> programs = {controller_build};
    if (s.target == Target::emulator) programs.push_back(bin + "/pta-emulator");
    for (const std::string& program : programs)
      if (!fs::exists(program))
        throw std::runtime_error("missing executable " + program + " (build the project first)");
    std::string transport = s.rig_transport;
    if (s.target == Target::emulator && !options.bus.empty()) {
      transport = options.bus;
    } else if (s.target == Target::emulator) {
      // Lockstep: the bus runs whenever the harness waits for a frame, which it always does; real time: in a thread
      // of its own, so that writing the log never holds up a frame between emulator and controller.
      served_ = serve_bus_for_children(out_ + "/bus.port",
                                       lockstep_ ? HostedBus::Serving::callers_thread : HostedBus::Serving::own_thread);
      transport = served_.spec;
    }
    if (s.target == Target::emulator) {
      std::vector<std::string> more = {"--transport", transport, "--duration", emulator::exact_text(s.duration),
                                       "--stats=" + out_ + "/emulator.json"};
      // The emulator waits longer for a silent participant than the harness does, so that the harness names it.
      if (lockstep_)
        more.insert(more.end(), {"--lockstep", "--lockstep-harness", "--lockstep-silence",
                                 emulator::exact_text(2.0 * silence_limit)});
      std::vector<std::string> args = {bin + "/pta-emulator"};
      for (std::string& arg : emulator::rig_arguments(setup.rig, more)) args.push_back(std::move(arg));
      children_.push_back(std::make_unique<ChildProcess>("pta-emulator", args, out_ + "/emulator.log", group_));
      emulator_ = children_.back().get();
      if (group_ == 0) group_ = emulator_->pid();
    }
    children_.push_back(std::make_unique<ChildProcess>(
        controller_process_name, controller_arguments(controller_build, s, transport), out_ + "/controller.log", group_,
        SIGTERM)); // SIGTERM: it closes the valve as it ends
    controller_ = children_.back().get();
    if (group_ == 0) group_ = controller_->pid();
    if (!served_.bus) joined_ = open_transport(transport);
    bus_ = served_.bus ? served_.bus.get() : joined_.get();
  }

  Transport& bus() override { return *bus_; }
  bool answers_lockstep() const override { return lockstep_; }

  void start(RunResult& result) override {
    last_sensor_ = WallClock::now();
    if (!lockstep_) return;
    // The start signal until the first sensor frame arrives (the emulator waits for the controller and for us).
    while (!first_frame_ && result.error.empty()) {
      (void)bus_->send(test_control(TestCommand::lockstep_start, 0));
      if (auto frame = bus_->receive(std::chrono::milliseconds(50)); frame && frame->id == Message<Sensor>::spec.id)
        first_frame_ = frame;
      else if (WallClock::now() - wall_start_ > std::chrono::duration<double>(silence_limit))
        result.error = "the emulator sent no sensor frame within " + std::to_string(silence_limit) + " s";
      for (const auto& child : children_)
        if (result.error.empty() && !child->running())
          result.error =
              child->name() + " " + child->how_it_ended() + " before the run started (see its log in " + out_ + ")";
      if (result.error.empty() && interrupt_signal() != 0) result.error = "interrupted before the run started";
    }
  }

  std::optional<CanFrame> next_frame(double now, RunResult& result) override {
    const bool tail = !result.error.empty(); // a failed run's last frames: until they stop coming
    while (true) {
      const auto frame =
          first_frame_ ? std::exchange(first_frame_, std::nullopt) : bus_->receive(std::chrono::milliseconds(20));
      if (!bus_->error().empty()) {
        if (result.error.empty()) result.error = "bus: " + bus_->error();
        return std::nullopt;
      }
      for (const auto& child : children_)
        if (!child->running() && !reported(result, *child)) {
          // An emulator that ended by itself may have frames still on their way: judged once they stop coming.
          if (child.get() == emulator_ && child->ended_cleanly() && frame) continue;
          note_ended(result, *child, now);
          if (child.get() == controller_) controller_gone(now, result);
          if (result.processes.back().failed && result.error.empty())
            result.error = fmt::format("{} {} at t = {:.3f} s", child->name(), child->how_it_ended(), now);
        }
      if (!result.error.empty() && !tail) {
        // The run is cut short: its tail comes next, starting with this frame. Dropped, a sensor frame went
        // unanswered and lockstep stopped there, without the valve watchdog's frame (one run in three).
        first_frame_ = frame;
        return std::nullopt;
      }
      if (!frame && (tail || (emulator_ != nullptr && !emulator_->running()))) return std::nullopt;
      if (!frame) {
        if (WallClock::now() - last_sensor_ > std::chrono::duration<double>(silence_limit)) {
          // In lockstep the emulator waits for the controller's answer: a silent controller stops the bus.
          result.error =
              lockstep_ && last_valve_ < last_sensor_
                  ? fmt::format("{} sent no valve command for the sensor frame of t = {:.3f} s for {} s of "
                                "wall time: it hangs (lockstep waits for it)",
                                controller_process_name, now, silence_limit)
                  : fmt::format("no sensor frame for {} s at t = {:.3f} s: a process hangs", silence_limit, now);
          return std::nullopt;
        }
        continue;
      }
      if (frame->id == Message<Sensor>::spec.id) last_sensor_ = WallClock::now();
      if (frame->id == Message<ValveCommand>::spec.id) last_valve_ = WallClock::now();
      return frame;
    }
  }

  void kill_controller(double now, RunResult& result) override {
    controller_->kill_now();
    // A controller that dies mid-move fails the run, even when the scenario itself killed it: the report shows what
    // the rig did about it (the valve watchdog).
    result.processes.push_back({controller_->name(), controller_->how_it_ended() + " (killed mid-run by the scenario)",
                                true, now, out_ + "/controller.log", true});
    controller_gone(now, result);
  }

  void stop_controller(double now, RunResult& result) override {
    if (controller_->running()) {
      // SIGTERM: pta-controller sends a closed-valve command as it ends; SIGKILL after a second if it does not end.
      controller_->stop(1.0);
      result.processes.push_back({controller_->name(),
                                  "stopped: the run was cut short (" + controller_->how_it_ended() + ")", false, now,
                                  out_ + "/controller.log"});
    }
    controller_gone(now, result);
  }

  void finish(Recorder& recorder, RunResult& result) override {
    // The last period's controller status and valve command follow its sensor frame; wait briefly for them so that
    // the last row is as complete as the others (and as the inproc target's).
    const auto tail_end = WallClock::now() + std::chrono::milliseconds(200);
    while (!result.cut_short && recorder.current_row() != nullptr && !recorder.current_row()->valve_answered &&
           result.controller_stopped_at < 0.0 && WallClock::now() < tail_end)
      if (const auto frame = bus_->receive(std::chrono::milliseconds(10));
          frame && frame->id != Message<Sensor>::spec.id)
        recorder.on_frame(*frame);
    if (emulator_ != nullptr && !result.cut_short) (void)emulator_->wait(5.0);
    // The controller first, then the emulator; the bus, ours, goes last.
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      ChildProcess& child = **it;
      if (reported(result, child)) continue;
      if (!child.running()) {
        note_ended(result, child, recorder.now());
        continue;
      }
      child.stop();
      result.processes.push_back({child.name(), "stopped at the end of the run (" + child.how_it_ended() + ")", false,
                                  recorder.now(), log_of(child)});
    }
    if (group_ > 0) ::kill(-group_, SIGKILL); // nothing of the run's process group outlives it (-0 is our own)
    if (served_.bus) served_.report_trouble();
    result.senders = served_.bus ? RunResult::Senders::attributed : RunResult::Senders::shared_bus;
    if (served_.bus) result.foreign_frames = describe_foreign_frames(served_.bus->frames_by_client());
    if (emulator_ != nullptr && result.error.empty()) {
      try {
        result.overruns = read_overruns(out_ + "/emulator.json");
      } catch (const std::exception& e) {
        result.error = e.what();
      }
    }
  }

private:
  std::string log_of(const ChildProcess& child) const {
    return out_ + "/" + (&child == emulator_ ? "emulator" : "controller") + ".log";
  }
  static bool reported(const RunResult& result, const ChildProcess& child) {
    return std::any_of(result.processes.begin(), result.processes.end(),
                       [&](const ProcessReport& p) { return p.name == child.name(); });
  }
  static void controller_gone(double now, RunResult& result) {
    if (result.controller_stopped_at < 0.0) result.controller_stopped_at = now;
  }
  void note_ended(RunResult& result, const ChildProcess& child, double now) const {
    // The emulator ends by itself at the scenario's duration, and only then.
    const bool expected = &child == emulator_ && child.ended_cleanly() && now >= duration_ - 0.5 * period_;
    result.processes.push_back({child.name(), child.how_it_ended(), !expected, now, log_of(child)});
  }

  std::string out_;
  bool lockstep_;
  double duration_, period_; ///< s: the scenario's, and between sensor frames
  WallClock::time_point wall_start_, last_sensor_, last_valve_;
  ServedBus served_;                  ///< against the emulator without --bus: the bus of the run, in this process
  std::unique_ptr<Transport> joined_; ///< or the bus given with --bus, or the rig's
  Transport* bus_ = nullptr;
  std::vector<std::unique_ptr<ChildProcess>> children_; ///< in start order: emulator, controller
  ChildProcess* emulator_ = nullptr;
  ChildProcess* controller_ = nullptr;
  std::optional<CanFrame> first_frame_;
  pid_t group_ = 0; ///< the run's process group, led by its first child
};

} // namespace

std::unique_ptr<RunTarget> make_target(const Scenario& s, const RunSetup& setup, const RunOptions& options) {
  if (s.target == Target::inproc) return std::make_unique<InprocTarget>(s, setup, options);
  return std::make_unique<ProcessTarget>(s, setup, options);
}

} // namespace pta::harness
