// The reference rig pta200 against the paper's figures and the Fig. 7 valve-limit pattern.

#include "controller/feasibility.hpp"
#include "controller/feedforward.hpp"
#include "model/maps/geometry_map.hpp"
#include "tests/support/reference_moves.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

namespace pta {
namespace {

/// Peak u_ff over move k of the plan as fractions of the valve's limits (the controller's feasibility check).
controller::Feasibility peak_feedforward(const model::Plant& plant, const controller::MotionPlan& plan, size_t k) {
  const controller::Move& move = plan.moves()[k];
  const controller::Feasibility f =
      controller::assess_move(plant, plan.start_position(k), move.target, move.duration, 0.8);
  EXPECT_TRUE(f.reference_in_range) << "move " << k + 1;
  return f;
}

TEST(ReferenceRig, SlowMovesStayUnderEightyPercentAndFastMovesExceedItDeflationMost) {
  for (const model::Plant& plant : {test::pta200(), test::pta200_geometry()}) {
    const controller::MotionPlan plan = test::paper_fig7_plan();
    const auto slow_in = peak_feedforward(plant, plan, 0), slow_out = peak_feedforward(plant, plan, 1);
    const auto fast_in = peak_feedforward(plant, plan, 2), fast_out = peak_feedforward(plant, plan, 3);
    EXPECT_LT(slow_in.peak_inflow_fraction, 0.8);
    EXPECT_LT(slow_out.peak_outflow_fraction, 0.8);
    EXPECT_GT(fast_in.peak_inflow_fraction, 0.8);
    EXPECT_GT(fast_out.peak_outflow_fraction, 0.8);
    EXPECT_GT(fast_out.peak_outflow_fraction, fast_in.peak_inflow_fraction);
    EXPECT_GT(slow_out.peak_outflow_fraction, slow_in.peak_inflow_fraction);
  }
}

TEST(ReferenceRig, TravelRangeAndForceMatchThePaper) {
  const model::Plant plant = test::pta200_geometry();
  const auto& geometry = dynamic_cast<const model::GeometryMap&>(plant.maps());
  EXPECT_NEAR(geometry.travel_limit(), 0.070, 0.005); // paper: about 70 mm
  EXPECT_NEAR(plant.maps().evaluate(0.0, 7e4).force.value, 3500.0, 350.0);
}

TEST(ReferenceRig, Fig7MovesStayInsideTheFittedMaps) {
  const model::Plant plant = test::pta200();
  const controller::MotionPlan plan = test::paper_fig7_plan();
  for (double t = 0.0; t <= test::paper_fig7_duration; t += 1e-3) {
    const controller::FeedforwardPoint ff = controller::feedforward(plant, plan.at(t));
    EXPECT_TRUE(plant.maps().range().contains(ff.x_d.z, ff.x_d.p_rel)) << "t = " << t;
  }
}

} // namespace
} // namespace pta
