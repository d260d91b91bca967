#include "controller/node.hpp"

#include "controller/feasibility.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace pta::controller {

ControllerNode::ControllerNode(const Controller& controller, protocol::Transport& bus, bool test_mode)
    : controller_(controller), bus_(bus), plan_(0.0), test_mode_(test_mode) {}

void ControllerNode::handle(const protocol::CanFrame& frame) {
  using namespace protocol;
  if (sent_by(frame.id, "Controller")) {
    ++foreign_own_id_frames_;
  } else if (frame.id == Message<Sensor>::spec.id) {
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
    const DecodeStatus status = decode(frame, command);
    if (status == DecodeStatus::ok) {
      accept_move(command);
      return;
    }
    ++bad_frames_;
    // The move id is readable whatever the other fields hold: the sender learns its move was refused.
    if (status == DecodeStatus::out_of_range) refuse_move(command, "a value outside pta.dbc's range");
  } else if (frame.id == Message<EmergencyStop>::spec.id) {
    EmergencyStop stop;
    if (decode(frame, stop) == DecodeStatus::ok) emergency_stop_ = stop.stop_active != 0.0;
    else ++bad_frames_;
  } else if (frame.id == Message<HeartbeatRig>::spec.id) {
    // An emulator that joins a lockstep run calls the roll: the announcement it missed is repeated, once, by a node
    // that went quiet after announcing (should_announce), so that no wall-clock heartbeat follows the first sensor.
    if (steps_ == 0 && lockstep_ && announced_) announce();
  } else if (frame.id == Message<TestControl>::spec.id) {
    // An emulator's lockstep run (test mode): sensor frames come when every participant has answered, so a pause of
    // the bus is the run waiting, not a lost sensor.
    TestControl control;
    if (!test_mode_) ++test_frames_refused_;
    else if (decode(frame, control) == DecodeStatus::ok &&
             static_cast<TestCommand>(control.test_command) == TestCommand::lockstep_start)
      lockstep_ = true;
  } else if (find_message(frame.id) == nullptr) {
    ++bad_frames_;
  }
}

void ControllerNode::announce() {
  protocol::HeartbeatController beat;
  beat.controller_heartbeat_counter = heartbeat_counter_++;
  protocol::CanFrame frame;
  if (protocol::encode(beat, frame)) (void)bus_.send(frame);
  announced_ = true;
}

void ControllerNode::close_valve() {
  protocol::ValveCommand command;
  command.spool_position = 0.0;
  command.valve_counter = valve_counter_++;
  command.sensor_counter_echo = last_sensor_counter_;
  protocol::CanFrame frame;
  if (protocol::encode(command, frame)) (void)bus_.send(frame);
}

void ControllerNode::silence(double seconds) {
  step({std::nan(""), std::nan(""), false}, 0, last_sensor_counter_, seconds);
}

void ControllerNode::step(const SensorSample& sample, int periods, std::uint8_t counter, double extra_time) {
  const double period = controller_.settings().control_period;
  time_ += periods * period;
  const double t = time_ + extra_time; // silence is not sensor time: the counter tells how many frames were missed
  if (!started_ && std::isfinite(sample.z) && sample.valid) {
    plan_ = MotionPlan(sample.z); // hold where the plant is until the first move
    started_ = true;
  }
  last_sensor_counter_ = counter;
  const ControllerOutput out = controller_.step(state_, t, plan_, sample, emergency_stop_);
  ++steps_;
  if (out.valve.saturated) ++saturated_steps_;
  publish(out, counter);
}

void ControllerNode::publish(const ControllerOutput& out, std::uint8_t sensor_counter) {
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
    a.safety_override = has(out.safety, SafetyAction::pressure_limit) || has(out.safety, SafetyAction::travel_limit);
    a.sensor_timeout = has(out.safety, SafetyAction::sensor_timeout);
    a.emergency_stopped = has(out.safety, SafetyAction::emergency_stop);
    a.reference_out_of_maps = out.inverse != InverseStatus::ok;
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
    beat.controller_state =
        static_cast<double>(started_ ? protocol::ControllerState::running : protocol::ControllerState::waiting);
    beat.controller_heartbeat_counter = heartbeat_counter_++;
    if (encode(beat, frame)) (void)bus_.send(frame);
  }
  protocol::ValveCommand command;
  command.spool_position = out.valve.v;
  command.valve_counter = valve_counter_++;
  command.sensor_counter_echo = sensor_counter;
  if (encode(command, frame)) (void)bus_.send(frame);
}

void ControllerNode::accept_move(const protocol::MotionCommand& command) {
  const ControllerSettings& s = controller_.settings();
  protocol::MoveFeedback feedback;
  feedback.move_id_echo = command.move_id;
  const double start = std::max(time_, plan_.end_time());
  const double from = plan_.at(start).y;
  const bool inside = command.target_position >= s.limits.z_min && command.target_position <= s.limits.z_max;
  if (!started_ || !inside)
    return refuse_move(command, started_ ? "target outside limits.travel" : "no sensor frame yet");
  // The feedforward inverts the model's maps; beyond their data it would extrapolate (the harness refuses such a
  // scenario before the run, harness/run/run.cpp).
  if (!controller_.model().rest_pressure(command.target_position))
    return refuse_move(command, "the model rests there at no pressure of its maps' range, where the feedforward "
                                "extrapolates");
  const Feasibility f =
      assess_move(controller_.model(), from, command.target_position, command.transition_time, s.feasibility_threshold,
                  controller_.feedforward_terms(), controller_.supply_droop());
  plan_.add({start, command.target_position, command.transition_time, static_cast<int>(command.move_id)});
  feedback.move_accepted = 1;
  feedback.feasibility_warning = f.warning ? 1 : 0;
  feedback.peak_flow_fraction = std::min(f.peak_fraction(), 65.535);
  feedback.shortest_transition = std::isfinite(f.shortest_duration) ? std::min(f.shortest_duration, 1677.0) : 0.0;
  if (f.warning)
    spdlog::warn("move {} ({:.1f} -> {:.1f} mm in {:.3f} s) needs {:.0f} % of the valve's flow (limit {:.0f} %){};"
                 " {}",
                 command.move_id, from * 1e3, command.target_position * 1e3, command.transition_time,
                 100 * feedback.peak_flow_fraction, 100 * s.feasibility_threshold,
                 f.reference_in_range ? "" : " and leaves the maps' pressure range, where it has no feedforward",
                 std::isfinite(f.shortest_duration)
                     ? fmt::format("the shortest T that fits is {:.3f} s", f.shortest_duration)
                     : std::string("no T up to 60 s fits"));
  pending_feedback_ = feedback; // sent with the next step's frames
}

void ControllerNode::refuse_move(const protocol::MotionCommand& command, const char* why) {
  spdlog::warn("move {} to {:.6f} m refused: {}", command.move_id, command.target_position, why);
  protocol::MoveFeedback feedback;
  feedback.move_id_echo = command.move_id;
  feedback.move_accepted = 0;
  pending_feedback_ = feedback; // sent with the next step's frames
}

} // namespace pta::controller
