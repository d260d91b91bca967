#pragma once
// Polynomial maps of the paper's eq (1): F, V = sum_ij c_ij z^i p_rel^j on the data range they were fitted on.

#include "model/maps.hpp"

#include <vector>

namespace pta::model {

/// Highest degree in z or p accepted for a polynomial surface.
inline constexpr int max_polynomial_degree = 8;

/// sum_{i<=degree_z, j<=degree_p} c_ij z^i p_rel^j; coefficient c_ij at index i * (degree_p + 1) + j.
struct PolynomialSurface {
  int degree_z = 0;
  int degree_p = 0;
  std::vector<double> coefficients; ///< SI: c_ij in (unit of the value) / (m^i Pa^j)
  MapRange range;                   ///< data range of the fit

  [[nodiscard]] double coefficient(int i, int j) const { return coefficients[i * (degree_p + 1) + j]; }
  /// Value and partials at (z, p_rel); in_range tells whether the point lies in the data range.
  [[nodiscard]] MapSample evaluate(double z, double p_rel) const;
};

/// Eq (1a) and (1b). Force is clamped at zero: a PTA transmits tension only, whatever the fit says outside its range.
class PolynomialMaps final : public ChamberMaps {
public:
  PolynomialMaps(PolynomialSurface force, PolynomialSurface volume);
  [[nodiscard]] ChamberSample evaluate(double z, double p_rel) const override;
  /// The intersection of the force and volume data ranges.
  [[nodiscard]] MapRange range() const override;
  [[nodiscard]] const PolynomialSurface& force() const { return force_; }
  [[nodiscard]] const PolynomialSurface& volume() const { return volume_; }

private:
  PolynomialSurface force_;
  PolynomialSurface volume_;
};

} // namespace pta::model
