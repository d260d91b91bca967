#pragma once
// Least-squares fit of eq (1) to a grid of measured (or sampled) force and volume.

#include "model/maps/polynomial_map.hpp"

#include <string>
#include <vector>

namespace pta::model {

/// One grid point: travel z in m, p_rel in Pa, force in N, volume in m^3.
struct MapPoint {
  double z, p_rel, force, volume;
};

/// Fit error over one rectangle of the data range.
struct RegionError {
  MapRange region;
  int points = 0;
  double max_abs = 0.0; ///< largest |fit - data| in the unit of the value
  double max_percent_of_full_scale = 0.0;
};

struct SurfaceFit {
  PolynomialSurface surface;
  double residual_rms = 0.0;     ///< unit of the value
  double full_scale = 0.0;       ///< largest |value| in the grid
  double condition_number = 0.0; ///< of the scaled design matrix
  std::vector<std::string> warnings;
};

/// Fits sum c_ij z^i p^j with the given degrees by linear least squares (Eigen, column-pivoting QR on a design
/// matrix scaled to [-1, 1]); the data range is the grid's bounding box. Warns when the grid is too sparse for
/// the degrees (too few distinct z or p values, or too few points per coefficient).
/// Throws std::invalid_argument when the system is rank deficient.
[[nodiscard]] SurfaceFit fit_surface(const std::vector<MapPoint>& grid, int degree_z, int degree_p, bool volume);

/// Max error of a fitted surface over each given region of the grid.
[[nodiscard]] std::vector<RegionError> region_errors(const std::vector<MapPoint>& grid, const SurfaceFit& fit,
                                                     bool volume, const std::vector<MapRange>& regions);

/// The data range cut into nz x np equal rectangles.
[[nodiscard]] std::vector<MapRange> split_range(const MapRange& range, int nz, int np);

} // namespace pta::model
