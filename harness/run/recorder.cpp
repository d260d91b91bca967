#include "harness/run/recorder.hpp"

#include <spdlog/spdlog.h>

#include "emulator/rig.hpp"

namespace pta::harness {

using namespace protocol;

CanFrame test_control(TestCommand command, int argument) {
  TestControl control;
  control.test_command = static_cast<double>(command);
  control.test_argument = argument;
  CanFrame frame;
  (void)encode(control, frame);
  return frame;
}

void Recorder::on_frame(const CanFrame& frame) {
  ++result_.frames;
  if (frame.id != Message<Sensor>::spec.id) {
    log_.write(now(), frame);
    if (rows_recorded_ > 0) decode_status(frame, current_);
    return;
  }
  Sensor sensor;
  if (decode(frame, sensor) != DecodeStatus::ok) {
    // A corrupted sensor frame (a fault): recorded, not a period of its own, but answered in lockstep.
    log_.write(now(), frame);
    if (lockstep_) send(test_control(TestCommand::lockstep_answer, 0));
    return;
  }
  const CounterStatus counter = sensor_counter_.check(static_cast<std::uint8_t>(sensor.sensor_counter));
  if (counter == CounterStatus::repeated) return;
  if (counter == CounterStatus::jumped)
    result_.sensor_frames_lost += static_cast<std::uint64_t>(sensor_counter_.missed);
  sensors_ += counter == CounterStatus::jumped ? 1 + static_cast<std::uint64_t>(sensor_counter_.missed) : 1;
  const double t = now();
  log_.write(t, frame);
  if (s_.clock == Clock::real_time) {
    const auto arrived = std::chrono::steady_clock::now();
    if (last_sensor_) {
      const double gap = std::chrono::duration<double>(arrived - *last_sensor_).count();
      if (gap > result_.longest_sensor_gap) {
        result_.longest_sensor_gap = gap;
        result_.longest_sensor_gap_at = t;
      }
    }
    last_sensor_ = arrived;
  }
  // The new period starts from the last one's controller status (it updates at 500 Hz per frame kind).
  if (rows_recorded_ > 0) rows_.add(current_);
  ++rows_recorded_;
  TraceRow& row = current_;
  row.t = t;
  row.z = sensor.position;
  row.p_rel = sensor.pressure;
  row.watchdog = sensor.valve_watchdog != 0.0;
  row.valve_answered = false;
  row.reference_fresh = false;
  const model::PlantState measured{row.z, 0.0, row.p_rel};
  const model::Plant::FlowLimits limits = model_.valve_flow_limits(measured);
  row.u_max = limits.inflow;
  row.u_min = limits.outflow;
  result_.emulated = t;
  if (commanding_) send_due(t);
  if (lockstep_) send(test_control(TestCommand::lockstep_answer, static_cast<int>(sensor.sensor_counter)));
}

void Recorder::finish_rows() {
  if (rows_recorded_ > 0 && !rows_finished_) rows_.add(current_);
  rows_finished_ = true;
}

void Recorder::send_due(double t) {
  while (next_move_ < s_.moves.size() && t + 0.5 * period_ >= s_.moves[next_move_].at) {
    MotionCommand command;
    command.target_position = s_.moves[next_move_].target;
    command.transition_time = s_.moves[next_move_].duration;
    command.move_id = static_cast<double>(++next_move_);
    spdlog::debug("{}: t = {:.3f} s: move {} to {:.6f} m in {} s", s_.name, t, next_move_, command.target_position,
                  command.transition_time);
    if (CanFrame out; encode(command, out)) send(out);
  }
  while (next_injection_ < s_.injections.size() && t + 0.5 * period_ >= s_.injections[next_injection_].at) {
    const Injection& injection = s_.injections[next_injection_++];
    TestInject inject;
    inject.inject_kind = static_cast<double>(emulator::injection_named(injection.kind)->kind);
    inject.inject_enable = 1;
    inject.inject_parameter = injection.value;
    spdlog::debug("{}: t = {:.3f} s: injection {} = {}", s_.name, t, injection.kind, injection.value);
    if (CanFrame out; encode(inject, out)) send(out);
  }
  on_period_(t);
}

void Recorder::decode_status(const CanFrame& frame, TraceRow& current) {
  if (ControllerStatusA a; decode(frame, a) == DecodeStatus::ok) {
    current.y_d = a.reference_position;
    current.x3_d = a.pressure_reference;
    current.saturated = a.saturated != 0.0;
    current.reference_fresh = true;
    status_a_seen_ = true;
  } else if (ControllerStatusB b; decode(frame, b) == DecodeStatus::ok) {
    current.u_ff = b.feedforward_flow;
    current.u_fb = b.feedback_flow;
    current.integrator = b.integrator_pressure;
    status_b_seen_ = true;
  } else if (ValveCommand v; decode(frame, v) == DecodeStatus::ok) {
    current.v = v.spool_position;
    current.valve_answered = true;
  }
  // Until both halves have come, one half's values would stand beside the other's zeros (a y_d of 0 m on the plot).
  current.has_status = status_a_seen_ && status_b_seen_;
}

void Recorder::send(const CanFrame& frame) {
  (void)bus_.send(frame);
  log_.write(now(), frame);
  ++result_.frames;
}

} // namespace pta::harness
