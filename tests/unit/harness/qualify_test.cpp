// Geometry qualification (harness/qualify/qualify): the figures follow the geometry model's scaling laws, the static
// travel holds the load, and the reference chamber's fastest feasible T agrees with the fitted maps of the reference
// rig.

#include "controller/feasibility.hpp"
#include "harness/qualify/qualify.hpp"
#include "tests/unit/test_support.hpp"

#include <cmath>

namespace pta::harness {
namespace {

const model::Plant& geometry_rig() {
  static const model::Plant plant = file::load_plant(test::source_path("scenarios/plants/pta200-geometry.yaml"));
  return plant;
}

model::ChamberGeometry reference_chamber() {
  return static_cast<const model::GeometryMap&>(geometry_rig().maps()).geometry();
}

QualifyRequest request() {
  QualifyRequest r;
  r.pressures = {2e4, 4e4, 6e4, 8e4, 1e5};
  return r;
}

TEST(Qualify, EnvelopeForceScalesWithWidth) {
  model::ChamberGeometry wide = reference_chamber();
  wide.width *= 1.5;
  const Qualification narrow_q = qualify("200x200", geometry_rig(), reference_chamber(), request());
  const Qualification wide_q = qualify("300x200", geometry_rig(), wide, request());
  ASSERT_EQ(narrow_q.envelope.size(), wide_q.envelope.size());
  for (size_t k = 0; k < narrow_q.envelope.size(); ++k)
    EXPECT_NEAR(wide_q.envelope[k].force, 1.5 * narrow_q.envelope[k].force, 1e-9 * narrow_q.peak_force + 1e-9);
  EXPECT_DOUBLE_EQ(wide_q.travel_limit, narrow_q.travel_limit);
}

TEST(Qualify, ChambersInSeriesDoubleTheTravelAtTheSameForce) {
  model::ChamberGeometry two = reference_chamber();
  two.chambers = 2;
  const Qualification one_q = qualify("one", geometry_rig(), reference_chamber(), request());
  const Qualification two_q = qualify("two", geometry_rig(), two, request());
  EXPECT_NEAR(two_q.travel_limit, 2.0 * one_q.travel_limit, 1e-12);
  EXPECT_NEAR(two_q.peak_force, one_q.peak_force, 1e-6 * one_q.peak_force);
  const auto two_maps = plant_with_geometry(geometry_rig(), two);
  for (double z = 0.005; z < one_q.travel_limit; z += 0.01)
    EXPECT_NEAR(two_maps.maps().evaluate(2 * z, 5e4).force.value, geometry_rig().maps().evaluate(z, 5e4).force.value,
                1e-6);
}

TEST(Qualify, StaticTravelHoldsTheLoadAndGrowsWithPressure) {
  const Qualification q = qualify("200x200", geometry_rig(), reference_chamber(), request());
  const model::Load& load = geometry_rig().load();
  double previous = 0.0;
  for (size_t k = 0; k < q.static_travel.size(); ++k) {
    const double z = q.static_travel[k], p = request().pressures[k];
    ASSERT_TRUE(std::isfinite(z)) << "at " << p << " Pa";
    EXPECT_NEAR(geometry_rig().maps().evaluate(z, p).force.value,
                load.stiffness * z - load.mass * model::standard_gravity, 1e-3);
    EXPECT_GT(z, previous);
    previous = z;
  }
}

TEST(Qualify, ReferenceChamberFastestTAgreesWithTheFittedRig) {
  const model::Plant fitted = file::load_plant(test::source_path("scenarios/plants/pta200.yaml"));
  const Qualification q = qualify("200x200", geometry_rig(), reference_chamber(), request());
  const double fitted_inflation = controller::assess_move(fitted, 0.018, 0.026, 1.0, 0.8).shortest_duration;
  const double fitted_deflation = controller::assess_move(fitted, 0.026, 0.018, 1.0, 0.8).shortest_duration;
  EXPECT_NEAR(q.shortest_inflation, fitted_inflation, 0.05 * fitted_inflation);
  EXPECT_NEAR(q.shortest_deflation, fitted_deflation, 0.05 * fitted_deflation);
}

TEST(Qualify, BiggerChambersNeedLongerMovesOnTheSameValve) {
  model::ChamberGeometry longer = reference_chamber();
  longer.length *= 2.0;
  const Qualification reference = qualify("200x200", geometry_rig(), reference_chamber(), request());
  const Qualification big = qualify("200x400", geometry_rig(), longer, request());
  EXPECT_GT(big.shortest_inflation, reference.shortest_inflation);
  EXPECT_GT(big.shortest_deflation, reference.shortest_deflation);
}

} // namespace
} // namespace pta::harness
