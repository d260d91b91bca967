#pragma once
// Flatness-based feedforward, eqs (14)-(19): x_d = phi^-1(x*_d) and u_ff = (y_d''' - alpha(x_d)) / beta(x_d).

#include "controller/trajectory.hpp"
#include "model/plant.hpp"

namespace pta::controller {

enum class InverseStatus {
  ok,          ///< F(z, p) = force solved inside the map's pressure range
  below_range, ///< even the lowest pressure of the range gives more force; p clamped to the bottom
  above_range, ///< even the highest pressure gives less force; p clamped to the top
};

struct PressureSolution {
  double p_rel = 0.0; ///< Pa
  InverseStatus status = InverseStatus::ok;
};

/// Solves F(z, p_rel) = force (N) for p_rel within the range of the model's maps: in closed form where the maps are
/// polynomials of degree <= 2 in p, by bracketed Newton for any other map.
[[nodiscard]] PressureSolution solve_pressure(const model::Plant& model, double z, double force);

struct FeedforwardPoint {
  model::PlantState x_d; ///< desired state, eq (18)
  double u_ff = 0.0;     ///< kg/s, eq (19)
  double alpha = 0.0;    ///< m/s^3, eq (17a)
  double beta = 0.0;     ///< m/s^3 per kg/s, eq (17b)
  InverseStatus status = InverseStatus::ok;
};

/// Eqs (17)-(19) on the controller's model of the plant.
[[nodiscard]] FeedforwardPoint feedforward(const model::Plant& model, const Reference& reference);

} // namespace pta::controller
