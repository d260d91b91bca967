#pragma once
// Effects the nominal model of eqs (2), (7), (9) lacks, for the emulator's hidden effects and for diagnosing measured
// data (docs/background.md section 4). With every effect off, RigPhysics is the nominal Plant to rounding.

#include "model/plant.hpp"

#include <algorithm>
#include <cmath>

namespace pta::model {

/// Coulomb friction with a Stribeck peak, with stick: sliding, F = -(F_c + F_s exp(-(z'/v_s)^2)) sign(z'); at rest
/// the mass sticks while the other forces on it stay within the breakaway force F_c + F_s (RigPhysics::advance).
struct Friction {
  double coulomb = 0.0;            ///< F_c in N
  double stribeck = 0.0;           ///< F_s in N: extra breakaway force near rest
  double stribeck_velocity = 1e-3; ///< v_s in m/s
  bool operator==(const Friction&) const = default;
};

/// The rig's departures from the plant file, each declared with its field in emulator/conditions.hpp.
struct Effects {
  Friction friction;
  double mass_error = 0.0;                ///< relative: the true m1 is m1 (1 + error)
  double stiffness_error = 0.0;           ///< relative: the true k1 is k1 (1 + error)
  double damping_error = 0.0;             ///< relative: the true d1 is d1 (1 + error)
  double force_gain = 1.0;                ///< the true force is gain F(z, p)
  double volume_error = 0.0;              ///< relative: the true volume is V(z, p) (1 + error) + dead_volume
  double dead_volume = 0.0;               ///< m^3 of hoses and fittings beyond the volume map
  double polytropic_exponent = 0.0;       ///< the true chi; 0 keeps the plant file's
  double temperature_offset = 0.0;        ///< K: the true gas (supply and wall) temperature is T + offset
  double leak_conductance = 0.0;          ///< m^3/(s Pa): orifice from the chamber to ambient
  double valve_dead_band = 0.0;           ///< |v| below which the spool passes no air; C is stretched over the rest
  double inflow_conductance_error = 0.0;  ///< relative: the true C(v > 0) is C(v) (1 + error)
  double exhaust_conductance_error = 0.0; ///< relative: the true C(v < 0) is C(v) (1 + error)
  double supply_pressure_offset = 0.0;    ///< Pa: the true p_s is p_s + offset
  double supply_droop = 0.0;              ///< relative drop of the supply pressure at full inflow: p_s (1 - droop v)
  double supply_loss = 0.0;               ///< relative supply pressure lost at any opening (a fault: a failing supply)
  /// s; > 0 makes the gas adiabatic (kappa 1.4) exchanging heat with the wall at the gas temperature T of the plant
  /// file, with this time constant: the pressure relaxes for seconds after a fast fill or vent.
  double heat_time_constant = 0.0;
  bool operator==(const Effects&) const = default;
};

/// The chamber's volume map with the effects' volume error and dead volume, and its force map with their gain, as the
/// rig has them.
[[nodiscard]] inline MapSample corrected_volume(const MapSample& volume, const Effects& e) {
  const double gain = 1.0 + e.volume_error;
  return {gain * volume.value + e.dead_volume, gain * volume.d_dz, gain * volume.d_dp, volume.in_range};
}
[[nodiscard]] inline MapSample corrected_force(const MapSample& force, const Effects& e) {
  return {e.force_gain * force.value, e.force_gain * force.d_dz, e.force_gain * force.d_dp, force.in_range};
}

/// The nominal plant with the effects its own equations can hold folded into its parameters: the load's errors, the
/// force gain, the volume error and dead volume, the temperature offset, the polytropic exponent, the valve's
/// conductance errors and dead band and the supply pressure offset. Friction, leak, supply droop and loss and heat
/// exchange act beyond a Plant's equations and are left out. With those effects off it is the nominal plant.
[[nodiscard]] Plant with_effects(const Plant& nominal, const Effects& effects);

/// The rig's relief valve: an orifice to ambient that opens above a pressure.
struct Relief {
  double pressure = 0.0;    ///< Pa relative; 0: no relief valve
  double conductance = 0.0; ///< m^3/(s Pa) when open
  bool operator==(const Relief&) const = default;
};

/// One period dt (s) of a first-order lag of time constant tau (s) from `held` towards a `target` held over the
/// period; tau 0: the target. The emulator's sensors and spool and the diagnosis's replay of them step alike.
[[nodiscard]] inline double lag_step(double held, double target, double dt, double tau) {
  return tau > 0.0 ? target + (held - target) * std::exp(-dt / tau) : target;
}

/// One period of a reading with play (backlash) of full width `play` (m) from `held` towards `target`: it stays while
/// the target is within play / 2 of it, else it is dragged along at that distance; play 0: the target.
[[nodiscard]] inline double play_step(double held, double target, double play) {
  return std::clamp(held, target - play / 2, target + play / 2);
}

/// A gas exchanging heat with the chamber's wall (the effect heat_time_constant): adiabatic, kappa 1.4, its
/// temperature relaxing to the wall's, which is also the supplied air's.
struct HeatExchangingGas {
  static constexpr double kappa = 1.4;
  double wall_temperature = 0.0; ///< K
  double temperature = 0.0;      ///< K: the gas's
  double time_constant = 0.0;    ///< s
  double gas_constant = 0.0;     ///< J/(kg K)
};
/// Its pressure's rate in Pa/s at absolute pressure p (Pa), volume sample `volume` (m^3 and partials), travel rate
/// z_dot (m/s), mass flows in from the supply `inflow` (>= 0) and out `outflow` (<= 0, at the gas's temperature), in
/// kg/s: (V + kappa p V_p) p' = kappa R (T_w inflow + T outflow) - kappa p V_z z' + p V (T_w - T) / (T tau).
[[nodiscard]] inline double heat_exchanging_pressure_rate(const HeatExchangingGas& gas, const MapSample& volume,
                                                          double p, double z_dot, double inflow, double outflow) {
  constexpr double kappa = HeatExchangingGas::kappa;
  const double enthalpy_flow = gas.wall_temperature * inflow + gas.temperature * outflow;
  const double heat =
      p * volume.value * (gas.wall_temperature - gas.temperature) / (gas.temperature * gas.time_constant);
  return (kappa * gas.gas_constant * enthalpy_flow - kappa * p * volume.d_dz * z_dot + heat) /
         (volume.value + kappa * p * volume.d_dp);
}
/// Its temperature's rate in K/s, the same quantities with the volume's rate V' (m^3/s): the energy balance
/// m c_v T' = inflow (c_p T_w - c_v T) + outflow R T - p V' + m c_v (T_w - T) / tau, with m = p V / (R T).
[[nodiscard]] inline double heat_exchanging_temperature_rate(const HeatExchangingGas& gas, double volume, double p,
                                                             double volume_rate, double inflow, double outflow) {
  constexpr double kappa = HeatExchangingGas::kappa;
  const double t = gas.temperature;
  return gas.gas_constant * t / (p * volume) *
             (inflow * (kappa * gas.wall_temperature - t) + (kappa - 1.0) * t * outflow) -
         (kappa - 1.0) * t * volume_rate / volume + (gas.wall_temperature - t) / gas.time_constant;
}

/// The physical state with the gas mass, which heat transfer needs (T = p V / (m R)).
struct RigPhysicsState {
  PlantState plant;
  double gas_mass = 0.0; ///< kg of air in the chamber
};
RigPhysicsState operator+(const RigPhysicsState& a, const RigPhysicsState& b);
RigPhysicsState operator*(double factor, const RigPhysicsState& x);

class RigPhysics {
public:
  RigPhysics(const Plant& nominal, const Effects& effects, const Relief& relief);

  /// The state at x with the gas at the plant file's temperature.
  [[nodiscard]] RigPhysicsState at(const PlantState& x) const;
  [[nodiscard]] RigPhysicsState derivative(const RigPhysicsState& x, double valve) const;
  /// Mass flows in kg/s into the chamber at spool v: through the valve, and through leak and relief (negative).
  [[nodiscard]] double valve_mass_flow(const PlantState& x, double valve) const;
  [[nodiscard]] double loss_mass_flow(const PlantState& x) const;
  /// Gas temperature in K.
  [[nodiscard]] double gas_temperature(const RigPhysicsState& x) const;
  /// K: of the supplied air and of the wall, the plant file's T with the temperature offset.
  [[nodiscard]] double wall_temperature() const { return wall_temperature_; }
  /// RK4 over dt (s) in `substeps` steps with the valve held. With friction, each step slides against the friction of
  /// its start's direction of motion; a step that would end moving the other way is taken again at rest from its
  /// start (else RK4 carried the mass on past its stop by up to F dt^2 / 2m, 2 um), and a mass at rest sticks
  /// (z' = 0, z held) while the other forces stay within the breakaway force, else slides off in their direction. A
  /// smooth sign (tanh) in its place made the mechanics too stiff for RK4 at the period: the mass chattered at every
  /// hold instead of sticking, and a replay from a noisy start could not follow it.
  [[nodiscard]] RigPhysicsState advance(const RigPhysicsState& x, double valve, double dt, int substeps) const;

  /// Whether every effect that acts in the derivative is off: all but those of the valve's opening and the supply.
  [[nodiscard]] bool derivative_is_nominal() const { return derivative_is_nominal_; }
  [[nodiscard]] bool has_friction() const;
  [[nodiscard]] const Plant& nominal() const { return nominal_; }
  [[nodiscard]] const Effects& effects() const { return effects_; }

private:
  /// What a held spool position sets for a period: the valve's conductance and the supply pressure behind it.
  struct Opening {
    double conductance = 0.0; ///< m^3/(s Pa), after dead band and exhaust error
    double supply = 0.0;      ///< Pa absolute, after loss and droop
  };
  [[nodiscard]] Opening opening(double valve) const;
  /// The chamber's volume with its error and dead volume.
  [[nodiscard]] MapSample volume(const MapSample& map) const { return corrected_volume(map, effects_); }
  [[nodiscard]] double valve_mass_flow(const PlantState& x, const Opening& opening) const;
  /// With `only_relief`, the effects that act in the derivative are known to be off (the usual case: faults and
  /// hidden effects mostly act on the valve's opening), and their terms are not computed. Friction acts against
  /// `sliding` (+1, -1; 0: stuck, no motion and no acceleration).
  template <bool only_relief = false>
  [[nodiscard]] RigPhysicsState derivative(const RigPhysicsState& x, const Opening& opening,
                                           const ChamberSample& chamber, double sliding) const;
  /// N: what friction opposes at speed z' (m/s), F_c + F_s exp(-(z'/v_s)^2); at rest, the breakaway force.
  [[nodiscard]] double friction_level(double z_dot) const;

  const Plant& nominal_;
  Effects effects_;
  Relief relief_;
  double wall_temperature_; ///< K
  double inverse_mass_;     ///< 1/kg: of the true mass
  bool derivative_is_nominal_;
};

} // namespace pta::model
