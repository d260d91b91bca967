// fit-maps: least squares of eq (1) on grids, and the reference rig's maps as the fit of its stored grid.

#include "harness/io/csv.hpp"
#include "model/maps/map_fit.hpp"
#include "model/maps/polynomial_map.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pta::model {
namespace {

std::vector<MapPoint> sample_grid(const ChamberMaps& maps, const MapRange& r, int nz, int np) {
  std::vector<MapPoint> grid;
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < np; ++j) {
      const double z = r.z_min + (r.z_max - r.z_min) * i / (nz - 1);
      const double p = r.p_min + (r.p_max - r.p_min) * j / (np - 1);
      const ChamberSample s = maps.evaluate(z, p);
      grid.push_back({z, p, s.force.value, s.volume.value});
    }
  return grid;
}

double worst_percent(const std::vector<RegionError>& errors) {
  double worst = 0.0;
  for (const RegionError& e : errors) worst = std::max(worst, e.max_percent_of_full_scale);
  return worst;
}

TEST(MapFit, RecoversAnExactPolynomial) {
  PolynomialSurface truth{3, 2, {}, {0.0, 0.06, 0.0, 1e5}};
  // Terms of order one over the range: c_ij = a_ij / (0.06 m)^i / (1e5 Pa)^j.
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 2; ++j)
      truth.coefficients.push_back((1.0 + i - 0.7 * j) / (std::pow(0.06, i) * std::pow(1e5, j)));
  std::vector<MapPoint> grid;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 7; ++j) {
      const double z = 0.06 * i / 8, p = 1e5 * j / 6;
      grid.push_back({z, p, truth.evaluate(z, p).value, 0.0});
    }
  const SurfaceFit fit = fit_surface(grid, 3, 2, false);
  for (const MapPoint& q : grid) EXPECT_NEAR(fit.surface.evaluate(q.z, q.p_rel).value, q.force, 1e-10 * fit.full_scale);
  EXPECT_LT(fit.residual_rms, 1e-9);
  EXPECT_TRUE(fit.warnings.empty());
  EXPECT_GT(fit.condition_number, 1.0);
}

TEST(MapFit, PaperDegreesReproduceTheGeometryWithinTwoPercentOnTheOperatingRegion) {
  const Plant geometry = test::pta200_geometry();
  const MapRange operating{0.012, 0.05, 1.5e4, 8e4};
  const std::vector<MapPoint> grid = sample_grid(geometry.maps(), operating, 20, 14);
  const std::vector<MapRange> regions = split_range(operating, 3, 3);
  const SurfaceFit force = fit_surface(grid, 4, 2, false);
  const SurfaceFit volume = fit_surface(grid, 2, 1, true);
  const std::vector<RegionError> force_errors = region_errors(grid, force, false, regions);
  const std::vector<RegionError> volume_errors = region_errors(grid, volume, true, regions);
  ASSERT_EQ(force_errors.size(), 9u);
  for (const RegionError& e : force_errors) EXPECT_GT(e.points, 0);
  EXPECT_LT(worst_percent(force_errors), 2.0);
  EXPECT_LT(worst_percent(volume_errors), 2.0);
  // Checked on points between the grid's, too.
  for (double z = 0.013; z < 0.05; z += 0.0037)
    for (double p = 1.6e4; p < 8e4; p += 7.3e3) {
      const ChamberSample truth = geometry.maps().evaluate(z, p);
      EXPECT_LT(std::abs(force.surface.evaluate(z, p).value - truth.force.value), 0.02 * force.full_scale);
      EXPECT_LT(std::abs(volume.surface.evaluate(z, p).value - truth.volume.value), 0.02 * volume.full_scale);
    }
}

TEST(MapFit, GridDownToTheFlatEmptyChamberFitsWorseNearThatCorner) {
  // Near z = 0, p_rel = 0 the force grows like sqrt(p): the quadratic in p cannot follow, and the error report shows
  // where.
  const Plant geometry = test::pta200_geometry();
  const MapRange full{0.0, 0.06, 0.0, 8e4};
  const std::vector<MapPoint> grid = sample_grid(geometry.maps(), full, 31, 17);
  const SurfaceFit force = fit_surface(grid, 4, 2, false);
  const std::vector<RegionError> errors = region_errors(grid, force, false, split_range(full, 3, 3));
  EXPECT_GT(errors.front().max_percent_of_full_scale, 5.0) << "corner z, p low";
  EXPECT_LT(errors[4].max_percent_of_full_scale, 2.0) << "centre region";
  EXPECT_EQ(worst_percent(errors), errors.front().max_percent_of_full_scale);
}

TEST(MapFit, WarnsWhenTheGridIsTooSparseForTheDegrees) {
  const Plant geometry = test::pta200_geometry();
  const std::vector<MapPoint> grid = sample_grid(geometry.maps(), {0.012, 0.05, 1.5e4, 8e4}, 5, 3);
  const SurfaceFit fit = fit_surface(grid, 4, 2, false);
  ASSERT_GE(fit.warnings.size(), 2u);
  EXPECT_NE(fit.warnings[0].find("distinct z"), std::string::npos) << fit.warnings[0];
  EXPECT_NE(fit.warnings[1].find("distinct p_rel"), std::string::npos) << fit.warnings[1];
}

TEST(MapFit, RefusesAGridThatCannotDetermineTheCoefficients) {
  std::vector<MapPoint> one_pressure;
  for (int i = 0; i < 40; ++i) one_pressure.push_back({0.001 * i, 5e4, 100.0 + i, 1e-3});
  EXPECT_THROW((void)fit_surface(one_pressure, 2, 1, false), std::invalid_argument);
  EXPECT_THROW((void)fit_surface({{0, 0, 1, 1}}, 4, 2, false), std::invalid_argument);
}

TEST(MapFit, ReferenceRigMapsAreTheFitOfItsStoredGrid) {
  const harness::CsvTable table = harness::read_csv(test::source_path("scenarios/grids/pta200-operating.csv"));
  std::vector<MapPoint> grid;
  for (size_t k = 0; k < table.rows; ++k)
    grid.push_back({table.columns[0][k], table.columns[1][k], table.columns[2][k], table.columns[3][k]});
  const Plant plant = test::pta200();
  const auto& maps = dynamic_cast<const PolynomialMaps&>(plant.maps());
  const SurfaceFit force = fit_surface(grid, 4, 2, false);
  const SurfaceFit volume = fit_surface(grid, 2, 1, true);
  ASSERT_EQ(maps.force().coefficients.size(), force.surface.coefficients.size());
  ASSERT_EQ(maps.volume().coefficients.size(), volume.surface.coefficients.size());
  // To the rounding of the least-squares solve, which differs with fused multiply-add (a build for the machine's CPU):
  // up to 2e-13 relative there.
  const auto same_fit = [](double stored, double refit) { return std::abs(stored - refit) <= 1e-11 * std::abs(refit); };
  for (size_t k = 0; k < force.surface.coefficients.size(); ++k)
    EXPECT_PRED2(same_fit, maps.force().coefficients[k], force.surface.coefficients[k]) << "force c" << k;
  for (size_t k = 0; k < volume.surface.coefficients.size(); ++k)
    EXPECT_PRED2(same_fit, maps.volume().coefficients[k], volume.surface.coefficients[k]) << "volume c" << k;
  // ... and the grid is the geometry model's.
  const Plant geometry = test::pta200_geometry();
  for (const MapPoint& q : grid) {
    EXPECT_NEAR(geometry.maps().evaluate(q.z, q.p_rel).force.value, q.force, 1e-8 * q.force);
    EXPECT_NEAR(geometry.maps().evaluate(q.z, q.p_rel).volume.value, q.volume, 1e-10 * q.volume);
  }
}

} // namespace
} // namespace pta::model
