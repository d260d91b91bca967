#include "model/maps/polynomial_map.hpp"

#include "model/fma_clones.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <utility>

namespace pta::model {

namespace {

/// A clone with fused multiply-add where the CPU has it (model/fma_clones.hpp).
template <int degree_z, int degree_p>
PTA_FMA_CLONES MapSample horner_kernel(const double* c, double z, double p) {
  return horner<degree_z, degree_p>(c, z, p);
}

using Kernel = MapSample (*)(const double*, double, double);
constexpr int degrees = max_polynomial_degree + 1;

template <size_t... index>
constexpr std::array<Kernel, sizeof...(index)> make_kernels(std::index_sequence<index...>) {
  return {&horner_kernel<static_cast<int>(index) / degrees, static_cast<int>(index) % degrees>...};
}
constexpr std::array<Kernel, degrees* degrees> kernels = make_kernels(std::make_index_sequence<degrees * degrees>{});

} // namespace

std::array<double, 3> PolynomialSurface::coefficients_in_p(double z) const {
  return model::coefficients_in_p(coefficients.data(), degree_z, degree_p, z);
}

MapSample PolynomialSurface::evaluate_unflagged(double z, double p_rel) const {
  return kernels[degree_z * degrees + degree_p](coefficients.data(), z, p_rel);
}

MapSample PolynomialSurface::evaluate(double z, double p_rel) const {
  MapSample out = evaluate_unflagged(z, p_rel);
  out.in_range = range.contains(z, p_rel);
  return out;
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
  return sample(force_.evaluate_unflagged(z, p_rel), volume_.evaluate_unflagged(z, p_rel), z, p_rel);
}

MapRange PolynomialMaps::range() const {
  const MapRange& f = force_.range;
  const MapRange& v = volume_.range;
  return {std::max(f.z_min, v.z_min), std::min(f.z_max, v.z_max), std::max(f.p_min, v.p_min),
          std::min(f.p_max, v.p_max)};
}

} // namespace pta::model
