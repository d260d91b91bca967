// pta-controller: the paper's controller as a process on the rig's bus. It steps once per sensor frame, answers with
// a valve command, accepts motion commands and publishes its status. It cannot tell the emulator from the rig.

#include "controller/controller.hpp"
#include "controller/feasibility.hpp"
#include "controller/file/controller_file.hpp"
#include "model/file/plant_file.hpp"
#include "protocol/transport.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <optional>

namespace {

using namespace pta;

std::atomic<bool> stop_requested{false};
void request_stop(int) { stop_requested = true; }

class ControllerNode {
public:
  ControllerNode(const controller::Controller& controller, protocol::Transport& bus)
      : controller_(controller), bus_(bus), plan_(0.0) {}

  /// Handles one frame; returns false for frames it could not use (counted).
  void handle(const protocol::CanFrame& frame) {
    using namespace protocol;
    if (frame.id == Message<Sensor>::spec.id) {
      Sensor sensor;
      if (decode(frame, sensor) != DecodeStatus::ok) {
        ++bad_frames_;
        step({std::nan(""), std::nan(""), false}, 0);
        return;
      }
      const auto counter = static_cast<std::uint8_t>(sensor.sensor_counter);
      const CounterStatus status = sensor_counter_.check(counter);
      if (status == CounterStatus::repeated) return; // a duplicate: already answered
      const int periods = status == CounterStatus::jumped ? 1 + sensor_counter_.missed : 1;
      if (status == CounterStatus::jumped) missed_sensor_frames_ += static_cast<std::uint64_t>(sensor_counter_.missed);
      step({sensor.position, sensor.pressure, sensor.sensor_fault == 0.0}, periods, counter);
    } else if (frame.id == Message<MotionCommand>::spec.id) {
      MotionCommand command;
      if (decode(frame, command) != DecodeStatus::ok) {
        ++bad_frames_;
        return;
      }
      accept_move(command);
    } else if (frame.id == Message<EmergencyStop>::spec.id) {
      EmergencyStop stop;
      if (decode(frame, stop) == DecodeStatus::ok) emergency_stop_ = stop.stop_active != 0.0;
      else ++bad_frames_;
    } else if (find_message(frame.id) == nullptr) {
      ++bad_frames_;
    }
  }

  /// Before the first sensor frame: tell the bus the controller is there (the emulator's lockstep waits for it).
  void announce() {
    protocol::HeartbeatController beat;
    beat.controller_heartbeat_counter = heartbeat_counter_++;
    protocol::CanFrame frame;
    if (protocol::encode(beat, frame)) (void)bus_.send(frame);
  }

  /// No sensor frame for a while: step on the silence so that the timeout acts.
  void silence(double seconds) { step({std::nan(""), std::nan(""), false}, 0, last_sensor_counter_, seconds); }

  [[nodiscard]] std::uint64_t bad_frames() const { return bad_frames_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  [[nodiscard]] std::uint64_t missed_sensor_frames() const { return missed_sensor_frames_; }
  [[nodiscard]] std::uint64_t saturated_steps() const { return saturated_steps_; }

private:
  void step(const controller::SensorSample& sample, int periods, std::uint8_t counter = 0, double extra_time = 0.0) {
    const double period = controller_.settings().control_period;
    time_ += periods * period;
    const double t = time_ + extra_time; // silence is not sensor time: the counter tells how many frames were missed
    if (!started_ && std::isfinite(sample.z) && sample.valid) {
      plan_ = controller::MotionPlan(sample.z); // hold where the plant is until the first move
      started_ = true;
    }
    last_sensor_counter_ = counter;
    const controller::ControllerOutput out = controller_.step(state_, t, plan_.at(t), sample, emergency_stop_);
    ++steps_;
    if (out.valve.saturated) ++saturated_steps_;
    publish(out, counter);
  }

  /// Everything a step sends, the valve command last: in lockstep the emulator steps on it, so whatever the
  /// controller sent before it lands on the bus before the next sensor frame, in the same order every run.
  void publish(const controller::ControllerOutput& out, std::uint8_t sensor_counter) {
    using namespace protocol;
    CanFrame frame;
    if (pending_feedback_) {
      if (encode(*pending_feedback_, frame)) (void)bus_.send(frame);
      pending_feedback_.reset();
    }
    // Status alternates A and B, 500 Hz each, to keep the bus under 50 % (docs/wire-protocol.md).
    if (status_counter_ % 2 == 0) {
      ControllerStatusA a;
      a.reference_position = std::clamp(out.reference.y, -0.01, 0.2);
      a.pressure_reference = std::clamp(out.x3_d, -110000.0, 1e6);
      a.status_counter = static_cast<std::uint8_t>(status_counter_ / 2);
      a.saturated = out.valve.saturated;
      a.move_active = plan_.move_at(time_) != nullptr && time_ < plan_.end_time();
      a.safety_override = has(out.safety, controller::SafetyAction::pressure_limit) ||
                          has(out.safety, controller::SafetyAction::travel_limit);
      a.sensor_timeout = has(out.safety, controller::SafetyAction::sensor_timeout);
      a.emergency_stopped = has(out.safety, controller::SafetyAction::emergency_stop);
      a.reference_out_of_maps = out.inverse != controller::InverseStatus::ok;
      if (encode(a, frame)) (void)bus_.send(frame);
    } else {
      ControllerStatusB b;
      b.feedforward_flow = std::clamp(out.u_ff, -0.016384, 0.0163835);
      b.feedback_flow = std::clamp(out.u_fb, -0.016384, 0.0163835);
      b.integrator_pressure = std::clamp(out.pressure_reference - out.x3_d, -65536.0, 65534.0);
      b.status_counter_b = static_cast<std::uint8_t>(status_counter_ / 2);
      if (encode(b, frame)) (void)bus_.send(frame);
    }
    ++status_counter_;
    if (steps_ % 100 == 0) {
      HeartbeatController beat;
      beat.controller_state = started_ ? 1 : 0;
      beat.controller_heartbeat_counter = heartbeat_counter_++;
      if (encode(beat, frame)) (void)bus_.send(frame);
    }
    ValveCommand command;
    command.spool_position = out.valve.v;
    command.valve_counter = valve_counter_++;
    command.sensor_counter_echo = sensor_counter;
    if (encode(command, frame)) (void)bus_.send(frame);
  }

  void accept_move(const protocol::MotionCommand& command) {
    const controller::ControllerSettings& s = controller_.settings();
    protocol::MoveFeedback feedback;
    feedback.move_id_echo = command.move_id;
    const double start = std::max(time_, plan_.end_time());
    const double from = plan_.at(start).y;
    const bool inside = command.target_position >= s.limits.z_min && command.target_position <= s.limits.z_max;
    if (!started_ || !inside) {
      spdlog::warn("move {} to {:.6f} m refused: {}", command.move_id, command.target_position,
                   started_ ? "target outside limits.travel" : "no sensor frame yet");
    } else {
      const controller::Feasibility f =
          controller::assess_move(controller_.model(), from, command.target_position, command.transition_time,
                                  s.feasibility_threshold);
      plan_.add({start, command.target_position, command.transition_time, static_cast<int>(command.move_id)});
      feedback.move_accepted = 1;
      feedback.feasibility_warning = f.warning ? 1 : 0;
      feedback.peak_flow_fraction = std::min(std::max(f.peak_inflow_fraction, f.peak_outflow_fraction), 65.535);
      feedback.shortest_transition = std::isfinite(f.shortest_duration) ? std::min(f.shortest_duration, 1677.0) : 0.0;
      if (f.warning)
        spdlog::warn("move {} ({:.1f} -> {:.1f} mm in {:.3f} s) needs {:.0f} % of the valve's flow (limit {:.0f} %);"
                     " {}", command.move_id, from * 1e3, command.target_position * 1e3, command.transition_time,
                     100 * feedback.peak_flow_fraction, 100 * s.feasibility_threshold,
                     std::isfinite(f.shortest_duration)
                         ? fmt::format("the shortest T that fits is {:.3f} s", f.shortest_duration)
                         : std::string("no T up to 60 s fits"));
    }
    pending_feedback_ = feedback; // sent with the next step's frames
  }

  const controller::Controller& controller_;
  protocol::Transport& bus_;
  controller::MotionPlan plan_;
  controller::ControllerState state_;
  protocol::CounterCheck sensor_counter_;
  std::optional<protocol::MoveFeedback> pending_feedback_;
  double time_ = 0.0;
  bool started_ = false;
  bool emergency_stop_ = false;
  std::uint8_t last_sensor_counter_ = 0;
  std::uint8_t valve_counter_ = 0;
  std::uint8_t heartbeat_counter_ = 0;
  std::uint64_t status_counter_ = 0;
  std::uint64_t steps_ = 0, saturated_steps_ = 0, bad_frames_ = 0, missed_sensor_frames_ = 0;
};

} // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("pta-controller"));
  CLI::App app{"pta-controller: the paper's PTA controller with anti-windup, on a CAN bus"};
  std::string controller_path, transport = "socketcand://127.0.0.1:29536/vcan0";
  app.add_option("controller", controller_path, "controller file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--transport", transport, "socketcan:IFACE, socketcand://HOST:PORT/CHANNEL or inproc:NAME")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  try {
    const file::ControllerFile config = file::load_controller(controller_path);
    const model::Plant model = file::load_plant(config.model_path);
    const controller::Controller controller(model, config.settings);
    const auto bus = protocol::open_transport(transport);
    spdlog::info("{} (model {}) on {}", controller_path, config.model_path, bus->describe());
    ControllerNode node(controller, *bus);
    const auto timeout = std::chrono::duration<double>(config.settings.limits.sensor_timeout);
    auto last_frame = std::chrono::steady_clock::now();
    while (!stop_requested) {
      const auto frame = bus->receive(std::chrono::duration_cast<std::chrono::nanoseconds>(timeout));
      if (!bus->error().empty()) throw std::runtime_error(bus->error());
      if (frame) {
        if (frame->id == protocol::Message<protocol::Sensor>::spec.id) last_frame = std::chrono::steady_clock::now();
        node.handle(*frame);
      } else if (node.steps() == 0) {
        node.announce();
      } else {
        const double silent = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_frame).count();
        node.silence(silent);
        last_frame = std::chrono::steady_clock::now();
      }
    }
    spdlog::info("steps {}, saturated {}, missed sensor frames {}, bad frames {}", node.steps(),
                 node.saturated_steps(), node.missed_sensor_frames(), node.bad_frames());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
