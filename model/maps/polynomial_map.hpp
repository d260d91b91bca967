#pragma once
// Polynomial maps of the paper's eq (1): F, V = sum_ij c_ij z^i p_rel^j on the data range they were fitted on.

#include "model/maps/maps.hpp"

#include <array>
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
  /// The same without in_range.
  [[nodiscard]] MapSample evaluate_unflagged(double z, double p_rel) const;
  /// a_j(z) = sum_i c_ij z^i for j <= 2 (Horner in z, as evaluate): the surface as a polynomial in p at this z.
  /// Needs degree_p <= 2.
  [[nodiscard]] std::array<double, 3> coefficients_in_p(double z) const;
};

/// PolynomialSurface::coefficients_in_p over coefficients c_ij at index i * (degree_p + 1) + j. Inline: with the
/// degrees constants (PolynomialSampler) the loops unroll.
[[nodiscard]] inline std::array<double, 3> coefficients_in_p(const double* c, int degree_z, int degree_p, double z) {
  std::array<double, 3> a{};
  for (int j = 0; j <= degree_p && j < 3; ++j) {
    a[j] = c[degree_z * (degree_p + 1) + j];
    for (int i = degree_z - 1; i >= 0; --i) a[j] = a[j] * z + c[i * (degree_p + 1) + j];
  }
  return a;
}

/// sum c_ij z^i p^j with its partials, degrees fixed at compile time so that the loops unroll: Horner in z for each
/// power of p, giving a_j(z) and a_j'(z), then Horner in p. Inline, so that a caller using the value alone (the
/// plant's force) does not pay for the partials.
template <int degree_z, int degree_p>
[[nodiscard]] inline MapSample horner(const double* c, double z, double p) {
  // Each sum starts at its leading term rather than at 0 * z + c: the compiler may not drop a multiplication by zero
  // (z could be infinite), and the plant's step would pay for it.
  const auto coefficient = [c](int i, int j) { return c[i * (degree_p + 1) + j]; };
  MapSample out;
  for (int j = degree_p; j >= 0; --j) {
    double a = coefficient(degree_z, j), a_z = 0.0;
    for (int i = degree_z - 1; i >= 0; --i) {
      a_z = i == degree_z - 1 ? a : a_z * z + a;
      a = a * z + coefficient(i, j);
    }
    if (j == degree_p) {
      out.value = a;
      out.d_dz = a_z;
    } else {
      out.d_dp = j == degree_p - 1 ? out.value : out.d_dp * p + out.value;
      out.value = out.value * p + a;
      out.d_dz = out.d_dz * p + a_z;
    }
  }
  return out;
}

/// Eq (1a) and (1b). Force is clamped at zero: a PTA transmits tension only, whatever the fit says outside its range.
class PolynomialMaps final : public ChamberMaps {
public:
  PolynomialMaps(PolynomialSurface force, PolynomialSurface volume);
  [[nodiscard]] ChamberSample evaluate(double z, double p_rel) const override;
  /// The chamber sample from the two surfaces' values at (z, p_rel): range flags, and tension only.
  [[nodiscard]] ChamberSample sample(MapSample force, MapSample volume, double z, double p_rel) const {
    force.in_range = force_.range.contains(z, p_rel);
    volume.in_range = volume_.range.contains(z, p_rel);
    if (force.value < 0.0) force = {0.0, 0.0, 0.0, false};
    return {force, volume};
  }
  /// The intersection of the force and volume data ranges.
  [[nodiscard]] MapRange range() const override;
  [[nodiscard]] const PolynomialSurface& force() const { return force_; }
  [[nodiscard]] const PolynomialSurface& volume() const { return volume_; }

private:
  PolynomialSurface force_;
  PolynomialSurface volume_;
};

} // namespace pta::model
