#include "tests/support/reference_moves.hpp"

#include "controller/feedforward.hpp"
#include "controller/valve_inversion.hpp"

#include <cmath>

namespace pta::test {

controller::MotionPlan paper_fig7_plan() {
  controller::MotionPlan plan(0.018);
  plan.add({0.5, 0.026, 2.0, 1});
  plan.add({3.5, 0.018, 2.0, 2});
  plan.add({6.5, 0.026, 0.5, 3});
  plan.add({8.5, 0.018, 0.5, 4});
  return plan;
}

harness::ValveProfile feedforward_valve_profile(const model::Plant& model, const controller::MotionPlan& plan,
                                                double period, double duration) {
  std::vector<double> time, valve;
  const auto periods = std::lround(duration / period);
  for (long k = 0; k < periods; ++k) {
    const double t = static_cast<double>(k) * period;
    const controller::FeedforwardPoint ff = controller::feedforward(model, plan.at(t));
    time.push_back(t);
    valve.push_back(controller::invert_valve(model, ff.x_d, ff.u_ff).v);
  }
  return {time, valve};
}

} // namespace pta::test
