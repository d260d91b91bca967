#include "tests/support/closed_loop.hpp"

#include <cmath>

namespace pta::test {

std::vector<ClosedLoopSample> simulate_closed_loop(const model::Plant& plant, const controller::Controller& controller,
                                                   const controller::MotionPlan& plan, const model::PlantState& initial,
                                                   double duration, int substeps) {
  const double period = controller.settings().control_period;
  const auto steps = static_cast<size_t>(std::lround(duration / period));
  const model::Rk4 integrator{substeps};
  controller::ControllerState state;
  model::PlantState x = initial;
  std::vector<ClosedLoopSample> trace;
  trace.reserve(steps + 1);
  for (size_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * period;
    const controller::ControllerOutput out = controller.step(state, t, plan, {x.z, x.p_rel, true}, false);
    trace.push_back({t, x, out});
    x = integrator.advance(plant, x, out.valve.v, period);
  }
  return trace;
}

} // namespace pta::test
