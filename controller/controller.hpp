#pragma once
// The paper's controller, section 5: flatness-based feedforward (eqs 14-19), cascade feedback (eq 20) and valve
// inversion (eqs 21-23), with anti-windup and safety. Pure: time and samples come in, a valve command goes out; the
// state lives in ControllerState; the step neither allocates nor throws.

#include "controller/feedforward.hpp"
#include "controller/settings.hpp"
#include "controller/trajectory.hpp"
#include "controller/valve_inversion.hpp"

#include <cstdint>

namespace pta::controller {

/// One sensor reading as the controller receives it.
struct SensorSample {
  double z = 0.0;     ///< travel in m
  double p_rel = 0.0; ///< chamber pressure above ambient in Pa
  bool valid = true;  ///< false when the sensor node flagged it bad
};

/// A feedforward kept with its reference: a reference at rest repeats, and so does its feedforward.
struct KeptFeedforward {
  Reference reference;
  FeedforwardPoint point;
  bool valid = false;
};

/// Everything that persists between steps.
struct ControllerState {
  double integral = 0.0;         ///< m s: integral of (x1_d - x1), eq (20)
  double last_step_time = 0.0;   ///< s
  double last_sample_time = 0.0; ///< s: time of the last accepted sample
  model::PlantState measured;    ///< last accepted sample (z, p_rel; z_dot unused)
  bool has_sample = false;
  bool has_stepped = false;
  std::uint64_t rejected_samples = 0;
  KeptFeedforward feedforward_now;   ///< at the reference of t: the pressure reference the feedback tracks
  KeptFeedforward feedforward_ahead; ///< at t + lead(): what the valve command feeds forward
  /// The reference's travel (m) and pressure (Pa) as the lagging sensors would read them: a reading plus what they
  /// hold back of the reference is the reading with its lag predicted away.
  double lagged_reference_z = 0.0, lagged_reference_p_rel = 0.0;
  /// K: the gas's temperature as the controller estimates it, with heat_time_constant compensated; 0 before the first
  /// step (then the model's).
  double gas_temperature = 0.0;
  double last_valve = 0.0; ///< the last step's command, whose flow the temperature's estimate counts
};

/// Safety events of one step: why the valve command was overridden, and whether the sample was rejected.
enum class SafetyAction : std::uint8_t {
  none = 0,
  emergency_stop = 1 << 0,
  sensor_timeout = 1 << 1,
  pressure_limit = 1 << 2,
  travel_limit = 1 << 3,
  sample_rejected = 1 << 4,
};
[[nodiscard]] constexpr SafetyAction operator|(SafetyAction a, SafetyAction b) {
  return static_cast<SafetyAction>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
[[nodiscard]] constexpr bool has(SafetyAction set, SafetyAction flag) {
  return (static_cast<std::uint8_t>(set) & static_cast<std::uint8_t>(flag)) != 0;
}

/// What one step computed: the valve command and everything the status frame and the reports show.
struct ControllerOutput {
  Reference reference;                    ///< y_d and derivatives
  double x3_d = 0.0;                      ///< Pa: pressure reference of eq (18)
  double pressure_reference = 0.0;        ///< Pa: x3_d + k_I integral, what the pressure loop tracks
  double u_ff = 0.0, u_fb = 0.0, u = 0.0; ///< kg/s
  ValveCommand valve;                     ///< v, u_min, u_max, saturation, cut
  double integral = 0.0;                  ///< m s, after the step
  InverseStatus inverse = InverseStatus::ok;
  SafetyAction safety = SafetyAction::none;
};

class Controller {
public:
  /// `model` is the controller's model of the plant (it may differ from the real one); the settings' compensation
  /// folds effects into a copy of it and adds the terms beyond (docs/compensation.md).
  Controller(const model::Plant& model, const ControllerSettings& settings);

  /// One control step at time t (s) along `plan` with the latest sensor sample; `emergency_stop` forces the emergency
  /// valve.
  [[nodiscard]] ControllerOutput step(ControllerState& state, double t, const MotionPlan& plan,
                                      const SensorSample& sample, bool emergency_stop) const;
  /// s: how far ahead of t the valve command's feedforward is taken: the compensated valve delay and spool lag.
  [[nodiscard]] double lead() const { return settings_.compensation.valve_delay + settings_.compensation.spool_lag; }

  [[nodiscard]] const ControllerSettings& settings() const { return settings_; }
  /// The model with the compensated effects folded in.
  [[nodiscard]] const model::Plant& model() const { return model_; }
  [[nodiscard]] const FeedforwardTerms& feedforward_terms() const { return terms_; }
  /// The supply's droop the valve inversion and the feasibility check count.
  [[nodiscard]] const SupplyDroop& supply_droop() const { return droop_; }

private:
  [[nodiscard]] bool plausible(const SensorSample& sample) const;
  [[nodiscard]] double integral_rate(double position_error, const ValveCommand& valve) const;
  [[nodiscard]] const FeedforwardPoint& kept_feedforward(KeptFeedforward& kept, const Reference& reference,
                                                         const FeedforwardTerms& terms) const;
  /// K: the estimate, or the model's temperature before the first step.
  [[nodiscard]] double gas_temperature(const ControllerState& state) const;
  void estimate_gas_temperature(ControllerState& state, const model::PlantState& x, double dt, double z_dot) const;
  /// Pa beyond x3_d: the compensated friction met moving toward the target as well as along the reference. The
  /// feedforward pushes along the desired velocity, which is zero at a hold, so a mass stuck short of its target
  /// would wait for the slow integral and then jump past it; here it is pushed on as if asked to close its error
  /// (m) in a fixed time, the force through the force map's slope in pressure.
  [[nodiscard]] double friction_toward_target(const model::PlantState& x, const Reference& reference,
                                              double position_error) const;
  [[nodiscard]] model::PlantState without_sensor_lags(ControllerState& state, double dt, const Reference& reference,
                                                      double x3_d) const;

  ControllerSettings settings_;
  model::Plant model_;
  FeedforwardTerms terms_;
  SupplyDroop droop_;
};

} // namespace pta::controller
