#include "emulator/rig.hpp"

#include "common/text_digits.hpp"

#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pta::emulator {

Rig::Rig(const model::Plant& plant, const RigSettings& settings) : plant_(plant), settings_(settings) {
  if (!(settings_.period > 0.0) || settings_.substeps < 1) throw std::invalid_argument("rig: period and substeps");
  const RigConditions& c = settings_.conditions;
  if (c.sensor.delay_periods < 0 || c.sensor.delay_periods >= 64)
    throw std::invalid_argument("rig: sensor delay must be 0..63 periods");
  if (c.valve_delay < 0.0 || c.valve_delay / settings_.period >= 255.0)
    throw std::invalid_argument("rig: valve delay must be below 255 periods");
}

model::RigPhysics Rig::physics(const RigState& state) const {
  return {plant_, state.conditions.effects, settings_.relief};
}

RigState Rig::start(double p_rel) const {
  RigState state;
  state.conditions = settings_.conditions;
  state.physics = physics(state).at(plant_.rest_state(p_rel));
  state.state_history.fill(state.physics.plant);
  state.sensed = state.physics.plant;
  state.position_reading = state.sensed.z;
  state.random.seed(settings_.seed);
  return state;
}

bool Rig::refuse(RigState& state, BadFrame why) const {
  ++state.bad_frames[static_cast<size_t>(why)];
  return false;
}

bool Rig::receive(RigState& state, const protocol::CanFrame& frame) const {
  using namespace protocol;
  const MessageSpec* spec = find_message(frame.id);
  if (spec == nullptr || frame.extended) return refuse(state, BadFrame::unknown_id);
  if (frame.dlc != spec->dlc) return refuse(state, BadFrame::wrong_length);
  if (protocol::sent_by(frame.id, "Rig")) return refuse(state, BadFrame::own_id_from_another_sender);
  if (frame.id == Message<ValveCommand>::spec.id) {
    ValveCommand command;
    if (decode(frame, command) != DecodeStatus::ok) return refuse(state, BadFrame::out_of_range);
    const bool jumped =
        state.valve_counter.check(static_cast<std::uint8_t>(command.valve_counter)) == CounterStatus::jumped;
    state.commanded_valve = command.spool_position; // a jump is counted, the command still holds
    state.last_command_time = state.time;
    state.last_answered_sensor = static_cast<std::uint8_t>(command.sensor_counter_echo);
    state.watchdog_tripped = false;
    ++state.valve_commands;
    return jumped ? refuse(state, BadFrame::counter_jump) : true;
  }
  if (frame.id == Message<EmergencyStop>::spec.id) {
    EmergencyStop stop;
    if (decode(frame, stop) != DecodeStatus::ok) return refuse(state, BadFrame::out_of_range);
    state.emergency_stop = stop.stop_active != 0.0;
    return true;
  }
  if (frame.id == Message<TestControl>::spec.id || frame.id == Message<TestInject>::spec.id) {
    if (!settings_.test_mode) return refuse(state, BadFrame::test_frame_refused);
    if (frame.id == Message<TestControl>::spec.id) {
      TestControl control;
      if (decode(frame, control) != DecodeStatus::ok) return refuse(state, BadFrame::out_of_range);
      apply_test_control(state, control);
    } else {
      TestInject inject;
      if (decode(frame, inject) != DecodeStatus::ok) return refuse(state, BadFrame::out_of_range);
      apply_injection(state, inject);
    }
    return true;
  }
  if (frame.id == Message<HeartbeatController>::spec.id) state.controller_seen = true;
  return true; // other nodes' frames (status, motion commands) are not the rig's business
}

void Rig::apply_test_control(RigState& state, const protocol::TestControl& control) const {
  if (static_cast<protocol::TestCommand>(control.test_command) == protocol::TestCommand::lockstep_start) {
    state.harness_started = true;
  } else if (static_cast<protocol::TestCommand>(control.test_command) == protocol::TestCommand::lockstep_answer) {
    ++state.harness_answers;
  } else if (static_cast<protocol::TestCommand>(control.test_command) == protocol::TestCommand::controller_gone) {
    state.controller_gone = true;
  } else if (static_cast<protocol::TestCommand>(control.test_command) == protocol::TestCommand::reset) {
    const double pressure = control.test_argument; // Pa relative to rest at
    const auto bad = state.bad_frames;
    state = start(pressure);
    state.bad_frames = bad;
  }
}

void Rig::apply_injection(RigState& state, const protocol::TestInject& inject) const {
  const auto kind = static_cast<InjectKind>(inject.inject_kind);
  const auto entry = std::find_if(condition_table.begin(), condition_table.end(),
                                  [kind](const Condition& c) { return c.kind == kind && kind != InjectKind::none; });
  if (entry == condition_table.end()) {
    ++state.bad_frames[static_cast<size_t>(BadFrame::out_of_range)];
    return;
  }
  const bool enable = inject.inject_enable != 0.0;
  if (enable && !entry->allows(inject.inject_parameter)) {
    ++state.bad_frames[static_cast<size_t>(BadFrame::out_of_range)];
    return;
  }
  Faults& f = state.conditions.faults;
  if (entry->field == nullptr) { // sensor_stuck
    f.sensor_stuck = enable && inject.inject_parameter != 0.0;
    return;
  }
  double& field = entry->field(state.conditions);
  field = enable ? inject.inject_parameter : entry->disabled();
  // What the rig's nodes cannot do is limited to what they can: a spool that still opens, a delay line's length.
  if (kind == InjectKind::valve_dead_band) field = std::clamp(field, 0.0, 0.99);
  if (kind == InjectKind::valve_delay) field = std::clamp(field, 0.0, 254 * settings_.period);
  if (kind == InjectKind::sensor_dropout) f.dropout_start = state.time;
}

SensorOutput Rig::step(RigState& state) const {
  const Faults& faults = state.conditions.faults;
  const SensorSettings& sensor = state.conditions.sensor;
  const double period = settings_.period;
  // Valve driver: watchdog, emergency stop, then the delay line of valve and tube.
  if (state.time - state.last_command_time > settings_.watchdog_timeout) state.watchdog_tripped = true;
  const double command = state.watchdog_tripped || state.emergency_stop ? 0.0 : state.commanded_valve;
  state.history_index = (state.history_index + 1) % 256;
  state.valve_history[state.history_index] = command;
  const auto delay = static_cast<std::uint32_t>(protocol::round_half_away(state.conditions.valve_delay / period));
  state.applied_valve =
      model::lag_step(state.applied_valve, state.valve_history[(state.history_index + 256 - delay) % 256], period,
                      state.conditions.spool_lag);

  model::RigPhysicsState& x = state.physics;
  x = physics(state).advance(x, state.applied_valve, period, settings_.substeps);
  state.time += period;
  state.state_history[state.history_index % 64] = x.plant;
  // The transducers follow the (delayed) plant whether or not their frame goes out.
  const model::PlantState& seen =
      state.state_history[(state.history_index + 64 - static_cast<std::uint32_t>(sensor.delay_periods)) % 64];
  state.sensed.z = model::lag_step(state.sensed.z, seen.z, period, sensor.position_lag);
  state.sensed.p_rel = model::lag_step(state.sensed.p_rel, seen.p_rel, period, sensor.pressure_lag);
  state.position_reading = model::play_step(state.position_reading, state.sensed.z, sensor.position_backlash);

  SensorOutput out;
  // The sensor node counts every sample, sent or not: a lost frame shows as a counter jump to whoever listens.
  const auto counter = ++state.sensor_counter;
  const bool dropout = faults.dropout_start >= 0.0 && state.time >= faults.dropout_start &&
                       state.time < faults.dropout_start + faults.dropout_duration;
  // A fault of probability zero draws nothing: the noise is the run's only use of the generator then.
  const auto happens = [&state](double probability) {
    return probability > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(state.random) < probability;
  };
  if (settings_.test_mode && (dropout || happens(faults.drop_probability))) return out;

  protocol::Sensor reading;
  if (settings_.test_mode && faults.sensor_stuck) {
    reading = state.last_reading;
  } else {
    boost::random::normal_distribution<double> normal(0.0, 1.0); // ziggurat: one draw per value, mostly
    reading.position = state.position_reading + sensor.position_offset + sensor.position_noise * normal(state.random);
    reading.pressure = state.sensed.p_rel + sensor.pressure_offset + sensor.pressure_noise * normal(state.random);
  }
  reading.sensor_counter = counter;
  reading.valve_watchdog = state.watchdog_tripped ? 1.0 : 0.0;
  reading.relief_open = settings_.relief.pressure > 0.0 && x.plant.p_rel > settings_.relief.pressure ? 1.0 : 0.0;
  reading.test_mode = settings_.test_mode ? 1.0 : 0.0;
  // A reading beyond the sensor's range saturates there, as a transducer's output does, and is flagged.
  const auto& position_spec = protocol::Message<protocol::Sensor>::spec.signals[0];
  const auto& pressure_spec = protocol::Message<protocol::Sensor>::spec.signals[1];
  const double position = std::clamp(reading.position, position_spec.minimum, position_spec.maximum);
  const double pressure = std::clamp(reading.pressure, pressure_spec.minimum, pressure_spec.maximum);
  reading.sensor_fault = position != reading.position || pressure != reading.pressure ? 1.0 : 0.0;
  reading.position = position;
  reading.pressure = pressure;
  state.last_reading = reading;
  if (!protocol::encode(reading, out.frames[0])) return out;
  out.count = 1;
  if (settings_.test_mode && happens(faults.corrupt_probability))
    out.frames[0].data[state.random() % 8] ^= static_cast<std::uint8_t>(1 + state.random() % 255);
  if (settings_.test_mode && happens(faults.duplicate_probability)) {
    out.frames[1] = out.frames[0];
    out.count = 2;
  }
  return out;
}

} // namespace pta::emulator
