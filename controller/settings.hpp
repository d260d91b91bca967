#pragma once
// What a controller file sets (docs/controller-file.md): gains, anti-windup, limits, control period, feasibility rule.

#include "model/effects.hpp"

#include <limits>

namespace pta::controller {

/// Eq (20): u_fb = k_p (x3_d - x3 + k_I integral(x1_d - x1)).
struct FeedbackGains {
  double pressure = 1e-6; ///< k_p in kg/(s Pa): mass flow per pressure error
  double integral = 1e7;  ///< k_I in Pa/(m s): pressure-reference correction per integrated position error
  bool operator==(const FeedbackGains&) const = default;
};

enum class AntiWindupMode {
  none,             ///< the paper's baseline: the position integrator always integrates
  conditional,      ///< hold the integrator while the valve saturates and the error drives further into saturation
  back_calculation, ///< feed the unrealisable part of the pressure reference back to the integrator (docs/background.md
                    ///< section 5)
};

struct AntiWindup {
  AntiWindupMode mode = AntiWindupMode::none;
  /// Tt in s for back-calculation: how fast the integrator unwinds to the pressure reference the valve can realise.
  double tracking_time = 0.05;
  bool operator==(const AntiWindup&) const = default;
};

/// Safety limits. The valve positions are normalised spool positions in [-1, 1] (0 closed, -1 vent fully).
struct SafetyLimits {
  double p_rel_max = 9e4;        ///< Pa: above it the valve may not fill
  double z_min = 0.0;            ///< m: below it the valve may not vent; motion targets below are refused
  double z_max = 0.07;           ///< m: above it the valve may not fill; motion targets above are refused
  double sensor_timeout = 0.02;  ///< s without a valid sensor sample before the valve goes to timeout_valve
  double timeout_valve = 0.0;    ///< spool position held while the sensor is silent
  double emergency_valve = -1.0; ///< spool position while the emergency stop is active
  /// Readings outside these ranges (or not finite) are rejected as implausible, like a missing sample.
  double sensor_z_min = -0.01, sensor_z_max = 0.2;          ///< m
  double sensor_p_rel_min = -1.1e5, sensor_p_rel_max = 1e6; ///< Pa
  /// |k_I integral| in Pa is held within this bound in every anti-windup mode, so the state stays finite.
  double integrator_pressure_limit = 1e5;
  bool operator==(const SafetyLimits&) const = default;
};

/// The rig's effects the controller compensates (docs/compensation.md): those of its model's plant file that the
/// controller file's `compensate` names. All off by default: the paper's controller.
struct Compensation {
  model::Effects effects;       ///< folded into the model (model::with_effects); friction and leak fed forward
  double position_offset = 0.0; ///< m: subtracted from every travel reading
  double pressure_offset = 0.0; ///< Pa: subtracted from every pressure reading
  /// s: the valve acts this late (its delay line and its spool's lag): the feedforward is taken that far ahead.
  double valve_delay = 0.0, spool_lag = 0.0;
  /// s: the sensors' first-order lags, predicted away along the reference.
  double position_sensor_lag = 0.0, pressure_sensor_lag = 0.0;
  bool operator==(const Compensation&) const = default;
};

struct ControllerSettings {
  FeedbackGains gains;
  AntiWindup anti_windup;
  SafetyLimits limits;
  double control_period = 1e-3;       ///< s: the sensor frame period the controller steps at
  double feasibility_threshold = 0.8; ///< largest u_ff / u_limit along a planned move before a warning (paper: 80 %)
  Compensation compensation;
  bool operator==(const ControllerSettings&) const = default;
};

} // namespace pta::controller
