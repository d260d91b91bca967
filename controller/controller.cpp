#include "controller/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#ifndef PTA_FEEDBACK_SIGN
// Only a test build sets it to -1: a deliberately wrong controller that the harness must reject (tests/CMakeLists).
#define PTA_FEEDBACK_SIGN 1
#endif

namespace pta::controller {

Controller::Controller(const model::Plant& model, const ControllerSettings& settings)
    : settings_(settings), model_(model::with_effects(model, settings.compensation.effects)),
      terms_{.friction = settings.compensation.effects.friction,
             .leak_conductance = settings.compensation.effects.leak_conductance,
             .heat_time_constant = settings.compensation.effects.heat_time_constant},
      droop_{settings.compensation.effects.supply_droop, settings.compensation.effects.valve_dead_band} {
  if (!(settings_.control_period > 0.0)) throw std::invalid_argument("control period must be positive");
}

bool Controller::plausible(const SensorSample& sample) const {
  const SafetyLimits& l = settings_.limits;
  return sample.valid && std::isfinite(sample.z) && std::isfinite(sample.p_rel) && sample.z >= l.sensor_z_min &&
         sample.z <= l.sensor_z_max && sample.p_rel >= l.sensor_p_rel_min && sample.p_rel <= l.sensor_p_rel_max;
}

double Controller::integral_rate(double position_error, const ValveCommand& valve) const {
  switch (settings_.anti_windup.mode) {
  case AntiWindupMode::none: return position_error;
  case AntiWindupMode::conditional:
    // cut > 0: the valve cannot fill as fast as asked; a positive error would ask for still more.
    return valve.saturated && valve.cut * position_error > 0.0 ? 0.0 : position_error;
  case AntiWindupMode::back_calculation: {
    // The pressure reference the valve can realise differs from the one asked for by cut / k_p (Pa); fed back
    // through k_I with time constant Tt it unwinds the integrator to it.
    const FeedbackGains& g = settings_.gains;
    return position_error - valve.cut / (g.pressure * g.integral * settings_.anti_windup.tracking_time);
  }
  }
  return position_error;
}

const FeedforwardPoint& Controller::kept_feedforward(KeptFeedforward& kept, const Reference& reference,
                                                     const FeedforwardTerms& terms) const {
  // The gas's estimated temperature changes from step to step, and the feedforward with it.
  const bool repeats = kept.valid && reference == kept.reference && !(terms.heat_time_constant > 0.0);
  if (!repeats) kept = {reference, feedforward(model_, reference, terms), true};
  return kept.point;
}

double Controller::gas_temperature(const ControllerState& state) const {
  return state.gas_temperature > 0.0 ? state.gas_temperature : model_.gas().temperature;
}

void Controller::estimate_gas_temperature(ControllerState& state, const model::PlantState& x, double dt,
                                          double z_dot) const {
  const double time_constant = settings_.compensation.effects.heat_time_constant;
  if (!(time_constant > 0.0)) return;
  const model::Gas& gas = model_.gas();
  const double temperature = gas_temperature(state);
  // The model's energy balance driven by the readings, the travel's rate along the reference and the flow of the
  // last command: stable, since the wall pulls the gas to its temperature.
  const double p = x.p_rel + gas.ambient_pressure;
  const model::MapSample volume = model_.maps().evaluate(x.z, x.p_rel).volume;
  const double flow = model_.valve_mass_flow(x, state.last_valve);
  const model::HeatExchangingGas heat{gas.temperature, temperature, time_constant, gas.gas_constant};
  const double inflow = std::max(flow, 0.0), outflow = std::min(flow, 0.0);
  // The volume changes with the travel and with the pressure, whose rate the same balance gives.
  const double p_dot = model::heat_exchanging_pressure_rate(heat, volume, p, z_dot, inflow, outflow);
  const double rate = model::heat_exchanging_temperature_rate(
      heat, volume.value, p, volume.d_dz * z_dot + volume.d_dp * p_dot, inflow, outflow);
  state.gas_temperature = std::clamp(temperature + dt * rate, 0.5 * gas.temperature, 2.0 * gas.temperature);
}

model::PlantState Controller::without_sensor_lags(ControllerState& state, double dt, const Reference& reference,
                                                  double x3_d) const {
  const Compensation& c = settings_.compensation;
  model::PlantState x = state.measured;
  // The first step starts the lagged reference where the reference is: a plant at rest reads what it is.
  const auto predicted = [&](double reading, double& lagged, double target, double lag) {
    if (!(lag > 0.0)) return reading;
    lagged = state.has_stepped ? model::lag_step(lagged, target, dt, lag) : target;
    return reading + (target - lagged);
  };
  x.z = predicted(x.z, state.lagged_reference_z, reference.y, c.position_sensor_lag);
  x.p_rel = predicted(x.p_rel, state.lagged_reference_p_rel, x3_d, c.pressure_sensor_lag);
  return x;
}

double Controller::friction_toward_target(const model::PlantState& x, const Reference& reference,
                                          double position_error) const {
  const model::Friction& friction = terms_.friction;
  if (friction.coulomb == 0.0 && friction.stribeck == 0.0) return 0.0;
  // s: of 5, 10, 20, 50, 100 and 200 ms, 20 ms tracked the three friction scenarios best together
  // (docs/compensation.md); shorter, the error's noise steps the force asked for at every hold.
  constexpr double closing = 0.02;
  const double force = friction_force(friction, reference.y_dot + position_error / closing).value -
                       friction_force(friction, reference.y_dot).value;
  const double gain = model_.maps().evaluate(x.z, x.p_rel).force.d_dp; // N/Pa
  return gain > 0.0 ? force / gain : 0.0;
}

ControllerOutput Controller::step(ControllerState& state, double t, const MotionPlan& plan, const SensorSample& sample,
                                  bool emergency_stop) const {
  const SafetyLimits& limits = settings_.limits;
  const FeedbackGains& gains = settings_.gains;
  const Reference reference = plan.at(t);
  ControllerOutput out;
  out.reference = reference;

  if (plausible(sample)) {
    const Compensation& c = settings_.compensation;
    state.measured = {sample.z - c.position_offset, 0.0, sample.p_rel - c.pressure_offset};
    state.last_sample_time = t;
    state.has_sample = true;
  } else {
    ++state.rejected_samples;
    out.safety = out.safety | SafetyAction::sample_rejected;
  }
  // A step that goes back in time or follows a long gap integrates nothing more than one period.
  const double dt = state.has_stepped ? std::clamp(t - state.last_step_time, 0.0, 2.0 * settings_.control_period) : 0.0;

  FeedforwardTerms terms = terms_;
  terms.gas_temperature = gas_temperature(state);
  const FeedforwardPoint& now = kept_feedforward(state.feedforward_now, reference, terms);
  // The valve acts lead() late: what it is commanded now, it feeds forward for then.
  const FeedforwardPoint& ahead =
      lead() > 0.0 ? kept_feedforward(state.feedforward_ahead, plan.at(t + lead()), terms) : now;
  out.x3_d = now.x_d.p_rel;
  out.inverse = now.status;
  // A reference the maps cannot reach has no meaningful feedforward: feedback alone then acts.
  out.u_ff = ahead.status == InverseStatus::ok && std::isfinite(ahead.u_ff) ? ahead.u_ff : 0.0;
  const model::PlantState x = without_sensor_lags(state, dt, reference, out.x3_d);
  estimate_gas_temperature(state, x, dt, reference.y_dot);
  state.last_step_time = t;
  state.has_stepped = true;

  const bool silent = !state.has_sample || t - state.last_sample_time > limits.sensor_timeout;
  if (emergency_stop || silent) {
    out.safety = out.safety | (emergency_stop ? SafetyAction::emergency_stop : SafetyAction::sensor_timeout);
    out.valve.v = emergency_stop ? limits.emergency_valve : limits.timeout_valve;
    out.integral = state.integral;
    out.pressure_reference = out.x3_d + gains.integral * state.integral;
    state.last_valve = out.valve.v;
    return out;
  }

  const double position_error = reference.y - x.z;
  out.pressure_reference =
      out.x3_d + gains.integral * state.integral + friction_toward_target(x, reference, position_error);
  out.u_fb = PTA_FEEDBACK_SIGN * gains.pressure * (out.pressure_reference - x.p_rel);
  out.u = out.u_ff + out.u_fb;
  out.valve = invert_valve(model_, x, out.u, droop_);
  if (!std::isfinite(out.valve.v)) out.valve.v = 0.0;

  const double integral_bound = gains.integral > 0.0 ? limits.integrator_pressure_limit / gains.integral : 0.0;
  state.integral =
      std::clamp(state.integral + dt * integral_rate(position_error, out.valve), -integral_bound, integral_bound);
  out.integral = state.integral;

  // The limits judge both the reading and its lag predicted away: whichever is nearer a limit.
  const model::PlantState& read = state.measured;
  if (std::max(x.p_rel, read.p_rel) > limits.p_rel_max && out.valve.v > 0.0) {
    out.valve.v = 0.0;
    out.safety = out.safety | SafetyAction::pressure_limit;
  }
  if ((std::max(x.z, read.z) > limits.z_max && out.valve.v > 0.0) ||
      (std::min(x.z, read.z) < limits.z_min && out.valve.v < 0.0)) {
    out.valve.v = 0.0;
    out.safety = out.safety | SafetyAction::travel_limit;
  }
  out.valve.v = std::clamp(out.valve.v, -1.0, 1.0);
  state.last_valve = out.valve.v;
  return out;
}

} // namespace pta::controller
