#include "emulator/rig.hpp"

#include <boost/random/normal_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pta::emulator {

namespace {

/// Where each named condition lives in RigConditions.
std::vector<std::pair<std::string, double*>> condition_fields(RigConditions& c) {
  model::Effects& e = c.effects;
  return {{"coulomb_friction", &e.friction.coulomb},
          {"stribeck_friction", &e.friction.stribeck},
          {"stribeck_velocity", &e.friction.stribeck_velocity},
          {"leak_conductance", &e.leak_conductance},
          {"valve_dead_band", &e.valve_dead_band},
          {"stiffness_error", &e.stiffness_error},
          {"force_gain", &e.force_gain},
          {"polytropic_exponent", &e.polytropic_exponent},
          {"exhaust_conductance_error", &e.exhaust_conductance_error},
          {"supply_droop", &e.supply_droop},
          {"supply_loss", &e.supply_loss},
          {"heat_time_constant", &e.heat_time_constant},
          {"valve_delay", &c.valve_delay},
          {"position_offset", &c.sensor.position_offset},
          {"pressure_offset", &c.sensor.pressure_offset},
          {"drop_probability", &c.faults.drop_probability},
          {"duplicate_probability", &c.faults.duplicate_probability},
          {"corrupt_probability", &c.faults.corrupt_probability}};
}

} // namespace

const std::vector<std::string>& condition_names() {
  static const std::vector<std::string> names = [] {
    RigConditions any;
    std::vector<std::string> out;
    for (const auto& [name, field] : condition_fields(any)) out.push_back(name);
    return out;
  }();
  return names;
}

bool set_condition(RigConditions& conditions, const std::string& name, double value) {
  for (const auto& [known, field] : condition_fields(conditions))
    if (known == name) {
      *field = value;
      return true;
    }
  return false;
}

std::optional<InjectKind> inject_kind_named(const std::string& name) {
  static const std::pair<const char*, InjectKind> names[] = {
      {"drop", InjectKind::drop}, {"duplicate", InjectKind::duplicate}, {"corrupt", InjectKind::corrupt},
      {"sensor_stuck", InjectKind::sensor_stuck}, {"sensor_dropout", InjectKind::sensor_dropout},
      {"supply_drop", InjectKind::supply_drop}, {"leak", InjectKind::leak},
      {"coulomb_friction", InjectKind::coulomb_friction}, {"stribeck_friction", InjectKind::stribeck_friction},
      {"valve_dead_band", InjectKind::valve_dead_band}, {"valve_delay", InjectKind::valve_delay},
      {"stiffness_error", InjectKind::stiffness_error}, {"force_gain", InjectKind::force_gain},
      {"polytropic_exponent", InjectKind::polytropic_exponent},
      {"exhaust_conductance_error", InjectKind::exhaust_conductance_error},
      {"supply_droop", InjectKind::supply_droop}, {"position_offset", InjectKind::position_offset},
      {"pressure_offset", InjectKind::pressure_offset}, {"heat_time_constant", InjectKind::heat_time_constant}};
  for (const auto& [known, kind] : names)
    if (name == known) return kind;
  return std::nullopt;
}

Rig::Rig(const model::Plant& plant, const RigSettings& settings)
    : plant_(plant), settings_(settings) {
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
  if (frame.id == Message<ValveCommand>::spec.id) {
    ValveCommand command;
    if (decode(frame, command) != DecodeStatus::ok) return refuse(state, BadFrame::out_of_range);
    const bool jumped = state.valve_counter.check(static_cast<std::uint8_t>(command.valve_counter)) ==
                        CounterStatus::jumped;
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
  } else if (static_cast<protocol::TestCommand>(control.test_command) == protocol::TestCommand::reset) {
    const double pressure = control.test_argument; // Pa relative to rest at
    const auto bad = state.bad_frames;
    state = start(pressure);
    state.bad_frames = bad;
  }
}

void Rig::apply_injection(RigState& state, const protocol::TestInject& inject) const {
  const double value = inject.inject_enable != 0.0 ? inject.inject_parameter : 0.0;
  Faults& f = state.conditions.faults;
  model::Effects& e = state.conditions.effects;
  SensorSettings& sensor = state.conditions.sensor;
  switch (static_cast<InjectKind>(inject.inject_kind)) {
  case InjectKind::drop: f.drop_probability = value; break;
  case InjectKind::duplicate: f.duplicate_probability = value; break;
  case InjectKind::corrupt: f.corrupt_probability = value; break;
  case InjectKind::sensor_stuck: f.sensor_stuck = value != 0.0; break;
  case InjectKind::sensor_dropout: f.dropout_start = state.time; f.dropout_duration = value; break;
  case InjectKind::supply_drop: e.supply_loss = value; break;
  case InjectKind::leak: e.leak_conductance = value; break;
  case InjectKind::coulomb_friction: e.friction.coulomb = value; break;
  case InjectKind::stribeck_friction: e.friction.stribeck = value; break;
  case InjectKind::valve_dead_band: e.valve_dead_band = std::clamp(value, 0.0, 0.99); break;
  case InjectKind::valve_delay: state.conditions.valve_delay = std::clamp(value, 0.0, 254 * settings_.period); break;
  case InjectKind::stiffness_error: e.stiffness_error = value; break;
  case InjectKind::force_gain: e.force_gain = inject.inject_enable != 0.0 ? value : 1.0; break;
  case InjectKind::polytropic_exponent: e.polytropic_exponent = value; break;
  case InjectKind::exhaust_conductance_error: e.exhaust_conductance_error = value; break;
  case InjectKind::supply_droop: e.supply_droop = value; break;
  case InjectKind::position_offset: sensor.position_offset = value; break;
  case InjectKind::pressure_offset: sensor.pressure_offset = value; break;
  case InjectKind::heat_time_constant: e.heat_time_constant = value; break;
  default: ++state.bad_frames[static_cast<size_t>(BadFrame::out_of_range)]; return;
  }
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
  const auto lag = static_cast<std::uint32_t>(protocol::round_half_away(state.conditions.valve_delay / period));
  state.applied_valve = state.valve_history[(state.history_index + 256 - lag) % 256];

  model::RigPhysicsState& x = state.physics;
  x = physics(state).advance(x, state.applied_valve, period, settings_.substeps);
  state.time += period;
  state.state_history[state.history_index % 64] = x.plant;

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

  const model::PlantState& seen =
      state.state_history[(state.history_index + 64 - static_cast<std::uint32_t>(sensor.delay_periods)) % 64];
  protocol::Sensor reading;
  if (settings_.test_mode && faults.sensor_stuck) {
    reading = state.last_reading;
  } else {
    boost::random::normal_distribution<double> normal(0.0, 1.0); // ziggurat: one draw per value, mostly
    reading.position = seen.z + sensor.position_offset + sensor.position_noise * normal(state.random);
    reading.pressure = seen.p_rel + sensor.pressure_offset + sensor.pressure_noise * normal(state.random);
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
