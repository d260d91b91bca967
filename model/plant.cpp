#include "model/plant.hpp"

#include <stdexcept>

namespace pta::model {

Plant::Plant(std::shared_ptr<const ChamberMaps> maps, Load load, Gas gas, Valve valve)
    : maps_(std::move(maps)), load_(load), gas_(gas), valve_(std::move(valve)), inverse_mass_(1.0 / load.mass),
      polynomial_maps_(dynamic_cast<const PolynomialMaps*>(maps_.get())) {
  if (!maps_) throw std::invalid_argument("plant: no maps");
  map_range_ = maps_->range();
  if (const PolynomialMaps* polynomial = polynomial_maps_) {
    const std::array degrees{polynomial->force().degree_z, polynomial->force().degree_p, polynomial->volume().degree_z,
                             polynomial->volume().degree_p};
    [&]<size_t... k>(std::index_sequence<k...>) {
      using Samplers = detail::CompiledSamplers;
      (void)((degrees == std::tuple_element_t<k, Samplers>::degrees && (compiled_sampler_ = k + 1) > 0) || ...);
    }
    (std::make_index_sequence<std::tuple_size_v<detail::CompiledSamplers>>{});
  }
}

ControlAffine Plant::control_affine(const PlantState& x) const {
  return visit_maps([&](const auto& sample) { return control_affine(x, sample(x.z, x.p_rel)); });
}

PlantState Plant::derivative(const PlantState& x, double mass_flow) const {
  return control_affine(x).derivative(mass_flow);
}

double Plant::valve_mass_flow(const PlantState& x, double valve) const {
  return valve_.mass_flow(valve, x.p_rel + gas_.ambient_pressure, gas_.ambient_pressure, gas_.ambient_density);
}

PlantState Plant::derivative_at_valve(const PlantState& x, double valve) const {
  return derivative_at_conductance(x, valve_.conductance(valve));
}

PlantState Plant::derivative_at_conductance(const PlantState& x, double conductance) const {
  return derivative_at_conductance(x, conductance, maps_->evaluate(x.z, x.p_rel));
}

PlantOutputs Plant::outputs(const PlantState& x, double valve) const {
  const ChamberSample chamber = maps_->evaluate(x.z, x.p_rel);
  return {valve_mass_flow(x, valve), chamber.force.value, chamber.volume.value,
          chamber.force.in_range && chamber.volume.in_range};
}

std::array<double, 3> Plant::flat_coordinates(const PlantState& x) const {
  return {x.z, x.z_dot, control_affine(x).f[1]};
}

PlantState Plant::rest_state(double p_rel) const {
  // Net pull F + m1 g - k1 z falls from positive at the lowest z to negative at high z.
  const auto net = [&](double z) {
    return maps_->evaluate(z, p_rel).force.value + load_.mass * standard_gravity - load_.stiffness * z;
  };
  double lo = 0.0;
  double hi = (maps_->evaluate(0.0, p_rel).force.value + load_.mass * standard_gravity) / load_.stiffness;
  while (net(hi) > 0.0) hi *= 2.0;
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (net(mid) > 0.0 ? lo : hi) = mid;
  }
  return {0.5 * (lo + hi), 0.0, p_rel};
}

std::optional<double> Plant::rest_pressure(double z) const {
  // The PTA holds the spring against the weight: F(z, p) = k1 z - m1 g, F rising with p over the maps' range.
  const double needed = load_.stiffness * z - load_.mass * standard_gravity;
  const auto excess = [&](double p_rel) { return maps_->evaluate(z, p_rel).force.value - needed; };
  double lo = map_range_.p_min, hi = map_range_.p_max;
  if (excess(lo) > 0.0 || excess(hi) < 0.0) return std::nullopt;
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-9 * std::max(1.0, hi); ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

} // namespace pta::model
