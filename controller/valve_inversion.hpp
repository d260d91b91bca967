#pragma once
// Valve inversion, eqs (21)-(23), with the erratum of docs/background.md section 1: psi and rho_a take the absolute
// pressure p = x3 + p_a, not x3.

#include "model/plant.hpp"

namespace pta::controller {

struct ValveCommand {
  double v = 0.0;         ///< normalised spool position in [-1, 1]
  double u_min = 0.0;     ///< kg/s, eq (22b): the most the valve can vent now
  double u_max = 0.0;     ///< kg/s, eq (22a): the most the valve can fill now
  bool saturated = false; ///< u lay outside [u_min, u_max]
  double cut = 0.0;       ///< kg/s, u minus the flow the valve can realise (0 when not saturated)
};

/// The supply's droop under inflow (docs/compensation.md): the rig's supply pressure is p_s (1 - droop s) at spool
/// s, the command past the valve's dead band. All zero: the model's supply pressure at every opening.
struct SupplyDroop {
  double droop = 0.0;     ///< relative drop at full inflow
  double dead_band = 0.0; ///< |v| below which the spool passes no air
  /// Pa absolute: the supply pressure at command v for a nominal one of `supply_pressure`.
  [[nodiscard]] double supply(double supply_pressure, double v) const {
    const double spool = v > dead_band ? (v - dead_band) / (1.0 - dead_band) : 0.0;
    return supply_pressure * (1.0 - droop * spool);
  }
};

/// The mass flow (kg/s) fully open to the supply at state x, with the supply's droop.
[[nodiscard]] double inflow_limit(const model::Plant& model, const model::PlantState& x, const SupplyDroop& droop);

/// v for the mass flow u (kg/s) at state x: C^-1(u / (psi rho_a p_1)) inside the limits, +-1 outside (eq 23). With a
/// supply droop, p_1 depends on v: the inversion is iterated from the undrooped supply to its fixed point.
[[nodiscard]] ValveCommand invert_valve(const model::Plant& model, const model::PlantState& x, double u,
                                        const SupplyDroop& droop = {});

} // namespace pta::controller
