#include "model/polynomial_map.hpp"

#include <algorithm>
#include <stdexcept>

namespace pta::model {

MapSample PolynomialSurface::evaluate(double z, double p_rel) const {
  // Horner in z for each power of p gives a_j(z) and a_j'(z); then Horner in p.
  double value = 0.0, d_dz = 0.0, d_dp = 0.0;
  for (int j = degree_p; j >= 0; --j) {
    double a = 0.0, a_z = 0.0;
    for (int i = degree_z; i >= 0; --i) {
      a_z = a_z * z + a;
      a = a * z + coefficient(i, j);
    }
    d_dp = d_dp * p_rel + value;
    value = value * p_rel + a;
    d_dz = d_dz * p_rel + a_z;
  }
  return {value, d_dz, d_dp, range.contains(z, p_rel)};
}

PolynomialMaps::PolynomialMaps(PolynomialSurface force, PolynomialSurface volume)
    : force_(std::move(force)), volume_(std::move(volume)) {
  for (const PolynomialSurface* s : {&force_, &volume_}) {
    if (s->degree_z < 0 || s->degree_p < 0 || s->degree_z > max_polynomial_degree ||
        s->degree_p > max_polynomial_degree ||
        s->coefficients.size() != static_cast<size_t>((s->degree_z + 1) * (s->degree_p + 1)))
      throw std::invalid_argument("polynomial map: coefficient count does not match its degrees");
  }
}

ChamberSample PolynomialMaps::evaluate(double z, double p_rel) const {
  ChamberSample sample{force_.evaluate(z, p_rel), volume_.evaluate(z, p_rel)};
  if (sample.force.value < 0.0) sample.force = {0.0, 0.0, 0.0, false};
  return sample;
}

MapRange PolynomialMaps::range() const {
  const MapRange& f = force_.range;
  const MapRange& v = volume_.range;
  return {std::max(f.z_min, v.z_min), std::min(f.z_max, v.z_max), std::max(f.p_min, v.p_min),
          std::min(f.p_max, v.p_max)};
}

} // namespace pta::model
