#pragma once
// Effects the nominal model of eqs (2), (7), (9) lacks, for the emulator's hidden effects and for diagnosing measured
// data (NOTES.md section 4). With every effect off, RigPhysics is the nominal Plant to rounding.

#include "model/plant.hpp"

namespace pta::model {

/// Coulomb friction with a Stribeck peak: F = -(F_c + F_s exp(-(z'/v_s)^2)) tanh(z'/v_smooth).
struct Friction {
  double coulomb = 0.0;             ///< F_c in N
  double stribeck = 0.0;            ///< F_s in N: extra breakaway force near rest
  double stribeck_velocity = 1e-3;  ///< v_s in m/s
  double smoothing_velocity = 1e-4; ///< m/s: replaces sign(z') by a smooth step for the solver
  bool operator==(const Friction&) const = default;
};

struct Effects {
  Friction friction;
  double leak_conductance = 0.0;          ///< m^3/(s Pa): orifice from the chamber to ambient
  double valve_dead_band = 0.0;           ///< |v| below which the spool passes no air; C is stretched over the rest
  double stiffness_error = 0.0;           ///< relative: the true k1 is k1 (1 + error)
  double force_gain = 1.0;                ///< the true force is gain F(z, p)
  double polytropic_exponent = 0.0;       ///< the true chi; 0 keeps the plant file's
  double exhaust_conductance_error = 0.0; ///< relative: the true C(v < 0) is C(v) (1 + error)
  double supply_droop = 0.0;              ///< relative drop of the supply pressure at full inflow: p_s (1 - droop v)
  double supply_loss = 0.0;               ///< relative supply pressure lost at any opening (a fault: a failing supply)
  /// s; > 0 makes the gas adiabatic (kappa 1.4) exchanging heat with the wall at the gas temperature T of the plant
  /// file, with this time constant: the pressure relaxes for seconds after a fast fill or vent.
  double heat_time_constant = 0.0;
  bool operator==(const Effects&) const = default;
};

/// The rig's relief valve: an orifice to ambient that opens above a pressure.
struct Relief {
  double pressure = 0.0;    ///< Pa relative; 0: no relief valve
  double conductance = 0.0; ///< m^3/(s Pa) when open
  bool operator==(const Relief&) const = default;
};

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
  /// RK4 over dt (s) in `substeps` steps with the valve held.
  [[nodiscard]] RigPhysicsState advance(const RigPhysicsState& x, double valve, double dt, int substeps) const;

  /// Whether every effect that acts in the derivative is off: friction, leak, stiffness and force errors, chi, heat.
  [[nodiscard]] bool derivative_is_nominal() const;
  [[nodiscard]] const Plant& nominal() const { return nominal_; }
  [[nodiscard]] const Effects& effects() const { return effects_; }

private:
  /// What a held spool position sets for a period: the valve's conductance and the supply pressure behind it.
  struct Opening {
    double conductance = 0.0; ///< m^3/(s Pa), after dead band and exhaust error
    double supply = 0.0;      ///< Pa absolute, after loss and droop
  };
  [[nodiscard]] Opening opening(double valve) const;
  [[nodiscard]] double valve_mass_flow(const PlantState& x, const Opening& opening) const;
  /// With `only_relief`, the effects that act in the derivative are known to be off (the usual case: faults and
  /// hidden effects mostly act on the valve's opening), and their terms are not computed.
  template <bool only_relief = false>
  [[nodiscard]] RigPhysicsState derivative(const RigPhysicsState& x, const Opening& opening,
                                           const ChamberSample& chamber) const;

  const Plant& nominal_;
  Effects effects_;
  Relief relief_;
};

} // namespace pta::model
