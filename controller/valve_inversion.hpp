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

/// v for the mass flow u (kg/s) at state x: C^-1(u / (psi rho_a p_1)) inside the limits, +-1 outside (eq 23).
[[nodiscard]] ValveCommand invert_valve(const model::Plant& model, const model::PlantState& x, double u);

} // namespace pta::controller
