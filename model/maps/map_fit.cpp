#include "model/maps/map_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace pta::model {
namespace {

double value_of(const MapPoint& point, bool volume) { return volume ? point.volume : point.force; }

MapRange bounding_box(const std::vector<MapPoint>& grid) {
  MapRange r{grid.front().z, grid.front().z, grid.front().p_rel, grid.front().p_rel};
  for (const MapPoint& q : grid) {
    r.z_min = std::min(r.z_min, q.z), r.z_max = std::max(r.z_max, q.z);
    r.p_min = std::min(r.p_min, q.p_rel), r.p_max = std::max(r.p_max, q.p_rel);
  }
  return r;
}

} // namespace

SurfaceFit fit_surface(const std::vector<MapPoint>& grid, int degree_z, int degree_p, bool volume) {
  if (degree_z < 0 || degree_p < 0 || degree_z > max_polynomial_degree || degree_p > max_polynomial_degree)
    throw std::invalid_argument("degrees must lie in 0.." + std::to_string(max_polynomial_degree));
  const int terms = (degree_z + 1) * (degree_p + 1);
  if (grid.size() < static_cast<size_t>(terms))
    throw std::invalid_argument("grid has " + std::to_string(grid.size()) + " points, fewer than the " +
                                std::to_string(terms) + " coefficients asked");
  SurfaceFit fit;
  fit.surface.degree_z = degree_z;
  fit.surface.degree_p = degree_p;
  fit.surface.range = bounding_box(grid);
  const MapRange& r = fit.surface.range;

  std::set<double> distinct_z, distinct_p;
  for (const MapPoint& q : grid) distinct_z.insert(q.z), distinct_p.insert(q.p_rel);
  if (distinct_z.size() <= static_cast<size_t>(degree_z) + 1)
    fit.warnings.push_back("only " + std::to_string(distinct_z.size()) + " distinct z values for degree " +
                           std::to_string(degree_z) + " in z: the fit interpolates and cannot show its error");
  if (distinct_p.size() <= static_cast<size_t>(degree_p) + 1)
    fit.warnings.push_back("only " + std::to_string(distinct_p.size()) + " distinct p_rel values for degree " +
                           std::to_string(degree_p) + " in p: the fit interpolates and cannot show its error");
  if (grid.size() < 3 * static_cast<size_t>(terms))
    fit.warnings.push_back(std::to_string(grid.size()) + " points for " + std::to_string(terms) +
                           " coefficients: fewer than 3 per coefficient");

  // Scale to s, t in [-1, 1] so the Vandermonde columns are comparable; map back afterwards.
  const double zc = 0.5 * (r.z_max + r.z_min), zh = std::max(0.5 * (r.z_max - r.z_min), 1e-300);
  const double pc = 0.5 * (r.p_max + r.p_min), ph = std::max(0.5 * (r.p_max - r.p_min), 1e-300);
  Eigen::MatrixXd design(grid.size(), terms);
  Eigen::VectorXd values(grid.size());
  for (size_t row = 0; row < grid.size(); ++row) {
    const double s = (grid[row].z - zc) / zh, t = (grid[row].p_rel - pc) / ph;
    for (int i = 0; i <= degree_z; ++i)
      for (int j = 0; j <= degree_p; ++j)
        design(static_cast<Eigen::Index>(row), i * (degree_p + 1) + j) = std::pow(s, i) * std::pow(t, j);
    values(static_cast<Eigen::Index>(row)) = value_of(grid[row], volume);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < terms)
    throw std::invalid_argument("the grid does not determine " + std::to_string(terms) + " coefficients (rank " +
                                std::to_string(qr.rank()) + ")");
  const Eigen::VectorXd scaled = qr.solve(values);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design);
  fit.condition_number = svd.singularValues()(0) / svd.singularValues()(svd.singularValues().size() - 1);

  // c_ij of z^i p^j from a_kl of s^k t^l with s = (z - zc)/zh, t = (p - pc)/ph: binomial expansion.
  const auto binomial = [](int n, int k) {
    double b = 1.0;
    for (int m = 1; m <= k; ++m) b = b * (n - k + m) / m;
    return b;
  };
  fit.surface.coefficients.assign(terms, 0.0);
  for (int k = 0; k <= degree_z; ++k)
    for (int l = 0; l <= degree_p; ++l) {
      const double a = scaled(k * (degree_p + 1) + l) / (std::pow(zh, k) * std::pow(ph, l));
      for (int i = 0; i <= k; ++i)
        for (int j = 0; j <= l; ++j)
          fit.surface.coefficients[i * (degree_p + 1) + j] +=
              a * binomial(k, i) * std::pow(-zc, k - i) * binomial(l, j) * std::pow(-pc, l - j);
    }

  double sum_sq = 0.0;
  for (const MapPoint& q : grid) {
    const double e = fit.surface.evaluate(q.z, q.p_rel).value - value_of(q, volume);
    sum_sq += e * e;
    fit.full_scale = std::max(fit.full_scale, std::abs(value_of(q, volume)));
  }
  fit.residual_rms = std::sqrt(sum_sq / static_cast<double>(grid.size()));
  return fit;
}

std::vector<RegionError> region_errors(const std::vector<MapPoint>& grid, const SurfaceFit& fit, bool volume,
                                       const std::vector<MapRange>& regions) {
  std::vector<RegionError> out;
  for (const MapRange& region : regions) {
    RegionError e{region};
    for (const MapPoint& q : grid) {
      if (!region.contains(q.z, q.p_rel)) continue;
      ++e.points;
      e.max_abs = std::max(e.max_abs, std::abs(fit.surface.evaluate(q.z, q.p_rel).value - value_of(q, volume)));
    }
    e.max_percent_of_full_scale = fit.full_scale > 0.0 ? 100.0 * e.max_abs / fit.full_scale : 0.0;
    out.push_back(e);
  }
  return out;
}

std::vector<MapRange> split_range(const MapRange& range, int nz, int np) {
  std::vector<MapRange> out;
  const double dz = (range.z_max - range.z_min) / nz, dp = (range.p_max - range.p_min) / np;
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < np; ++j)
      out.push_back(
          {range.z_min + i * dz, range.z_min + (i + 1) * dz, range.p_min + j * dp, range.p_min + (j + 1) * dp});
  return out;
}

} // namespace pta::model
