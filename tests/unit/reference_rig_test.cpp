// The reference rig pta200 against the paper's figures and the Fig. 7 valve-limit pattern.

#include "controller/feedforward.hpp"
#include "harness/reference_moves.hpp"
#include "model/geometry_map.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

namespace pta {
namespace {

struct PeakFlow {
  double inflow = 0.0;  ///< peak u_ff / u_max over the move
  double outflow = 0.0; ///< peak u_ff / u_min over the move
};

PeakFlow peak_feedforward(const model::Plant& plant, const controller::MotionPlan& plan, size_t move_index) {
  const controller::Move& move = plan.moves()[move_index];
  PeakFlow peak;
  for (int k = 0; k <= 2000; ++k) {
    const controller::FeedforwardPoint ff =
        controller::feedforward(plant, plan.at(move.start_time + move.duration * k / 2000.0));
    EXPECT_EQ(ff.status, controller::InverseStatus::ok);
    if (ff.u_ff > 0.0) peak.inflow = std::max(peak.inflow, ff.u_ff / plant.valve_mass_flow(ff.x_d, 1.0));
    if (ff.u_ff < 0.0) peak.outflow = std::max(peak.outflow, ff.u_ff / plant.valve_mass_flow(ff.x_d, -1.0));
  }
  return peak;
}

TEST(ReferenceRig, SlowMovesStayUnderEightyPercentAndFastMovesExceedItDeflationMost) {
  for (const model::Plant& plant : {test::pta200(), test::pta200_geometry()}) {
    const controller::MotionPlan plan = harness::paper_fig7_plan();
    const PeakFlow slow_in = peak_feedforward(plant, plan, 0), slow_out = peak_feedforward(plant, plan, 1);
    const PeakFlow fast_in = peak_feedforward(plant, plan, 2), fast_out = peak_feedforward(plant, plan, 3);
    EXPECT_LT(slow_in.inflow, 0.8);
    EXPECT_LT(slow_out.outflow, 0.8);
    EXPECT_GT(fast_in.inflow, 0.8);
    EXPECT_GT(fast_out.outflow, 0.8);
    EXPECT_GT(fast_out.outflow, fast_in.inflow);
    EXPECT_GT(slow_out.outflow, slow_in.inflow);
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
  const controller::MotionPlan plan = harness::paper_fig7_plan();
  for (double t = 0.0; t <= harness::paper_fig7_duration; t += 1e-3) {
    const controller::FeedforwardPoint ff = controller::feedforward(plant, plan.at(t));
    EXPECT_TRUE(plant.maps().range().contains(ff.x_d.z, ff.x_d.p_rel)) << "t = " << t;
  }
}

} // namespace
} // namespace pta
