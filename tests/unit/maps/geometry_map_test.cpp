// The geometry map: the pouch-motor relations of docs/background.md section 3.

#include "model/maps/geometry_map.hpp"
#include "model/maps/polynomial_map.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pta::model {
namespace {

TEST(GeometryMap, ForceIsPressureTimesVolumeSlopeWithoutStrain) {
  const GeometryMap map({0.2, 0.2, 1, 0.0, 2e-5, 1e5});
  for (double z = 0.005; z < 0.072; z += 0.005)
    for (double p = 1e4; p <= 1e5; p += 3e4) {
      const ChamberSample s = map.evaluate(z, p);
      const double h = 1e-7;
      const double slope = (map.evaluate(z + h, p).volume.value - map.evaluate(z - h, p).volume.value) / (2 * h);
      EXPECT_NEAR(s.force.value, p * slope, 1e-6 * s.force.value) << "z " << z << " p " << p;
    }
}

TEST(GeometryMap, ForceVanishesAsArcsBecomeHalfCircles) {
  const GeometryMap map({0.2, 0.2, 1, 1.2e-6, 2e-5, 1e5});
  const double limit = map.travel_limit();
  double previous = map.evaluate(0.9 * limit, 7e4).force.value;
  for (const double gap : {1e-3, 1e-4, 1e-5, 1e-6}) {
    const double force = map.evaluate(limit - gap, 7e4).force.value;
    EXPECT_LT(force, previous);
    previous = force;
  }
  EXPECT_LT(previous, 1e-2 * map.evaluate(0.0, 7e4).force.value);
  EXPECT_EQ(map.evaluate(limit + 1e-4, 7e4).force.value, 0.0);
}

TEST(GeometryMap, TravelLimitIsOneMinusTwoOverPiOfLength) {
  for (const int chambers : {1, 3}) {
    const GeometryMap map({0.2, 0.25, chambers, 1.2e-6, 2e-5, 1e5});
    EXPECT_NEAR(map.travel_limit(), chambers * 0.25 * (1.0 - 2.0 / std::numbers::pi), 1e-15);
    for (const double p : {3e4, 9e4}) {
      EXPECT_GT(map.evaluate(map.travel_limit() * (1 - 1e-6), p).force.value, 0.0);
      EXPECT_EQ(map.evaluate(map.travel_limit() * (1 + 1e-9), p).force.value, 0.0);
    }
  }
}

TEST(GeometryMap, ChambersInSeriesMultiplyTravelAndVolumeNotForce) {
  const GeometryMap one({0.2, 0.2, 1, 1.2e-6, 0.0, 1e5});
  const GeometryMap three({0.2, 0.2, 3, 1.2e-6, 0.0, 1e5});
  for (const double z : {0.005, 0.02, 0.05})
    for (const double p : {2e4, 7e4}) {
      const ChamberSample a = one.evaluate(z, p), b = three.evaluate(3 * z, p);
      EXPECT_NEAR(b.force.value, a.force.value, 1e-9 * a.force.value);
      EXPECT_NEAR(b.volume.value, 3 * a.volume.value, 1e-9 * a.volume.value);
    }
}

TEST(GeometryMap, ReferenceChamberForceMatchesPaperFigure) {
  // Paper: a 200 x 200 mm PTA transmits up to 3500 N at about 0.7 bar.
  const Plant plant = test::pta200_geometry();
  EXPECT_NEAR(plant.maps().evaluate(0.0, 7e4).force.value, 3500.0, 350.0);
}

TEST(GeometryMap, VacuumLeavesTheChamberSlackAndOutOfRange) {
  const GeometryMap map({0.2, 0.2, 1, 1.2e-6, 2e-5, 1e5});
  const ChamberSample s = map.evaluate(0.02, -1e4);
  EXPECT_EQ(s.force.value, 0.0);
  EXPECT_FALSE(s.force.in_range);
}

TEST(PolynomialMaps, OutsideTheDataRangeIsFlaggedAndForceNeverNegative) {
  const Plant plant = test::pta200();
  const MapRange r = plant.maps().range();
  EXPECT_TRUE(plant.maps().evaluate(0.5 * (r.z_min + r.z_max), 0.5 * (r.p_min + r.p_max)).force.in_range);
  EXPECT_FALSE(plant.maps().evaluate(r.z_max + 1e-3, r.p_max).force.in_range);
  EXPECT_FALSE(plant.maps().evaluate(r.z_min, r.p_min - 1.0).volume.in_range);
  // Somewhere outside the range the fitted polynomial turns negative; the map clamps it to zero and flags it.
  const auto& polynomial = dynamic_cast<const PolynomialMaps&>(plant.maps());
  int negative = 0;
  for (double z = -0.05; z < 0.2; z += 0.001)
    for (double p = -1e5; p <= 3e5; p += 1e4) {
      const ChamberSample s = plant.maps().evaluate(z, p);
      EXPECT_GE(s.force.value, 0.0);
      if (polynomial.force().evaluate(z, p).value < 0.0) {
        ++negative;
        EXPECT_FALSE(s.force.in_range);
      }
    }
  EXPECT_GT(negative, 0) << "the test should reach points where the raw polynomial is negative";
}

} // namespace
} // namespace pta::model
