#pragma once
// Closed loop in one process, one thread: the plant integrated between sensor samples, the controller stepped once
// per sample, the valve held over each period. Deterministic; the controller tests and benchmarks use it.

#include "controller/controller.hpp"
#include "model/integrate.hpp"

#include <vector>

namespace pta::test {

struct ClosedLoopSample {
  double t = 0.0;                       ///< s
  model::PlantState state;              ///< the true plant state at t
  controller::ControllerOutput control; ///< what the controller computed from the sample at t
};

/// Runs from the plant's `initial` state for `duration` s; the plan's times are the run's times.
[[nodiscard]] std::vector<ClosedLoopSample> simulate_closed_loop(const model::Plant& plant,
                                                                 const controller::Controller& controller,
                                                                 const controller::MotionPlan& plan,
                                                                 const model::PlantState& initial, double duration,
                                                                 int substeps = 1);

} // namespace pta::test
