// Every analytic partial of the maps against central finite differences over a grid of the data range.

#include "model/maps/geometry_map.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pta::model {
namespace {

struct Partial {
  const char* name;
  double analytic, numeric;
};

/// Compares d/dz and d/dp of force and volume on an n x n grid strictly inside `range`.
/// Relative error is taken against the larger of |analytic| and 1e-3 of the partial's largest magnitude on the grid,
/// so that a partial crossing zero is still checked to the same absolute precision.
void expect_partials_match(const ChamberMaps& maps, const MapRange& range, double dz, double dp) {
  constexpr int n = 24;
  std::vector<std::vector<Partial>> rows;
  double largest[4] = {0, 0, 0, 0};
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const double z = range.z_min + (range.z_max - range.z_min) * i / n;
      const double p = range.p_min + (range.p_max - range.p_min) * j / n;
      const ChamberSample at = maps.evaluate(z, p);
      const ChamberSample zp = maps.evaluate(z + dz, p), zm = maps.evaluate(z - dz, p);
      const ChamberSample pp = maps.evaluate(z, p + dp), pm = maps.evaluate(z, p - dp);
      rows.push_back({{"dF/dz", at.force.d_dz, (zp.force.value - zm.force.value) / (2 * dz)},
                      {"dF/dp", at.force.d_dp, (pp.force.value - pm.force.value) / (2 * dp)},
                      {"dV/dz", at.volume.d_dz, (zp.volume.value - zm.volume.value) / (2 * dz)},
                      {"dV/dp", at.volume.d_dp, (pp.volume.value - pm.volume.value) / (2 * dp)}});
      for (int k = 0; k < 4; ++k) largest[k] = std::max(largest[k], std::abs(rows.back()[k].analytic));
    }
  double worst = 0.0;
  for (const auto& row : rows)
    for (int k = 0; k < 4; ++k) {
      const double scale = std::max(std::abs(row[k].analytic), 1e-3 * largest[k]);
      const double relative = std::abs(row[k].analytic - row[k].numeric) / scale;
      worst = std::max(worst, relative);
      EXPECT_LT(relative, 1e-6) << row[k].name << ": analytic " << row[k].analytic << " numeric " << row[k].numeric;
    }
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(MapPartials, PolynomialPartialsMatchCentralDifferences) {
  const Plant plant = test::pta200();
  expect_partials_match(plant.maps(), plant.maps().range(), 1e-6, 1.0);
}

TEST(MapPartials, GeometryPartialsMatchCentralDifferences) {
  const Plant plant = test::pta200_geometry();
  expect_partials_match(plant.maps(), {0.002, 0.07, 1e3, 1e5}, 1e-7, 0.1);
}

TEST(MapPartials, SeriesChambersPartialsMatchCentralDifferences) {
  const GeometryMap map({0.3, 0.2, 2, 1.0e-6, 3e-5, 1e5});
  expect_partials_match(map, {0.004, 0.14, 1e3, 1e5}, 1e-7, 0.1);
}

} // namespace
} // namespace pta::model
