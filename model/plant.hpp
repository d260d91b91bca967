#pragma once
// The PTA rig in state space: eqs (2), (7), (12) of the paper, with the gravity sign of eq (2) (NOTES.md section 1:
// eq (12a) misprints -g). State x = [z, z_dot, p - p_a], input u = mdot.

#include "model/maps.hpp"
#include "model/valve.hpp"

#include <array>
#include <memory>

namespace pta::model {

inline constexpr double standard_gravity = 9.80665;  ///< g in m/s^2, acting along +z (eq 2)
inline constexpr double air_gas_constant = 287.058;  ///< R_s of dry air in J/(kg K)

/// x of eq (10).
struct PlantState {
  double z = 0.0;     ///< travel x1 in m
  double z_dot = 0.0; ///< velocity x2 in m/s
  double p_rel = 0.0; ///< chamber pressure above ambient x3 in Pa
};
PlantState operator+(const PlantState& a, const PlantState& b);
PlantState operator*(double factor, const PlantState& x);

/// Mass-spring-damper of eq (2).
struct Load {
  double mass = 10.0;       ///< m1 in kg
  double stiffness = 4e4;   ///< k1 in N/m
  double damping = 400.0;   ///< d1 in N s/m
};

struct Gas {
  double polytropic_exponent = 1.2;     ///< chi in [1, 1.4]
  double temperature = 293.15;          ///< T in K
  double ambient_pressure = 101325.0;   ///< p_a in Pa absolute
  double ambient_density = 1.204;       ///< rho_a in kg/m^3
  double gas_constant = air_gas_constant; ///< R_s in J/(kg K)
};

/// f(x) and g(x) of eq (12) with the map samples they were computed from (the controller needs F's partials).
struct ControlAffine {
  std::array<double, 3> f{};
  std::array<double, 3> g{};
  ChamberSample chamber;
};

/// What a simulation reports beside the state.
struct PlantOutputs {
  double mass_flow = 0.0; ///< kg/s into the chamber
  double force = 0.0;     ///< N
  double volume = 0.0;    ///< m^3
  bool maps_in_range = true;
};

/// The plant: const after construction; the state lives in PlantState.
class Plant {
public:
  Plant(std::shared_ptr<const ChamberMaps> maps, Load load, Gas gas, Valve valve);

  /// f(x), g(x) of eq (12).
  [[nodiscard]] ControlAffine control_affine(const PlantState& x) const;
  /// dx/dt = f(x) + g(x) u for a mass flow u in kg/s.
  [[nodiscard]] PlantState derivative(const PlantState& x, double mass_flow) const;
  /// dx/dt with the valve at spool position v (eq 9 feeding eq 12).
  [[nodiscard]] PlantState derivative_at_valve(const PlantState& x, double valve) const;
  /// dx/dt at a valve conductance c = C(v) in m^3/(s Pa) already looked up (it is constant over a held period).
  [[nodiscard]] PlantState derivative_at_conductance(const PlantState& x, double conductance) const;
  /// Mass flow of eq (9) in kg/s at spool position v and state x.
  [[nodiscard]] double valve_mass_flow(const PlantState& x, double valve) const;
  [[nodiscard]] PlantOutputs outputs(const PlantState& x, double valve) const;
  /// phi(x) of eq (15): [y, y', y''].
  [[nodiscard]] std::array<double, 3> flat_coordinates(const PlantState& x) const;
  /// The rest state at relative pressure p_rel: F(z, p) = k1 z - m1 g solved for z by bisection.
  [[nodiscard]] PlantState rest_state(double p_rel) const;

  [[nodiscard]] const ChamberMaps& maps() const { return *maps_; }
  [[nodiscard]] const Load& load() const { return load_; }
  [[nodiscard]] const Gas& gas() const { return gas_; }
  [[nodiscard]] const Valve& valve() const { return valve_; }

private:
  std::shared_ptr<const ChamberMaps> maps_;
  Load load_;
  Gas gas_;
  Valve valve_;
  double inverse_mass_; ///< 1/m1 in 1/kg: a multiplication in every derivative instead of a division
};

} // namespace pta::model
