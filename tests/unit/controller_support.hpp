#pragma once
// Shared by the controller tests: closed loops on the reference rig.

#include "controller/controller.hpp"
#include "test_support.hpp"
#include "tests/support/closed_loop.hpp"
#include "tests/support/reference_moves.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pta::test {

/// The plant at rest at travel z (m), with the pressure the model needs to hold it there.
inline model::PlantState rest_at(const model::Plant& plant, double z) {
  return controller::feedforward(plant, controller::Reference{z, 0.0, 0.0, 0.0}).x_d;
}

/// Max |y_d - z| in m over samples with t in [from, to] s.
inline double max_tracking_error(const std::vector<test::ClosedLoopSample>& trace, double from, double to) {
  double worst = 0.0;
  for (const auto& s : trace)
    if (s.t >= from && s.t <= to) worst = std::max(worst, std::abs(s.control.reference.y - s.state.z));
  return worst;
}

/// How far z went beyond `target` (m) in the direction of travel `direction` (+1 up, -1 down) in [from, to] s.
inline double overshoot(const std::vector<test::ClosedLoopSample>& trace, double target, double direction, double from,
                        double to) {
  double worst = 0.0;
  for (const auto& s : trace)
    if (s.t >= from && s.t <= to) worst = std::max(worst, direction * (s.state.z - target));
  return worst;
}

} // namespace pta::test
