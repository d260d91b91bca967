#include "model/plant.hpp"

#include <stdexcept>

namespace pta::model {

PlantState operator+(const PlantState& a, const PlantState& b) {
  return {a.z + b.z, a.z_dot + b.z_dot, a.p_rel + b.p_rel};
}
PlantState operator*(double factor, const PlantState& x) {
  return {factor * x.z, factor * x.z_dot, factor * x.p_rel};
}

Plant::Plant(std::shared_ptr<const ChamberMaps> maps, Load load, Gas gas, Valve valve)
    : maps_(std::move(maps)), load_(load), gas_(gas), valve_(std::move(valve)), inverse_mass_(1.0 / load.mass) {
  if (!maps_) throw std::invalid_argument("plant: no maps");
}

ControlAffine Plant::control_affine(const PlantState& x) const {
  ControlAffine out;
  out.chamber = maps_->evaluate(x.z, x.p_rel);
  const MapSample& force = out.chamber.force;
  const MapSample& volume = out.chamber.volume;
  const double p = x.p_rel + gas_.ambient_pressure;
  const double chi = gas_.polytropic_exponent;
  const double chi_over_capacity = chi / (volume.value + chi * p * volume.d_dp); // V + chi p V_p of eq (7)
  out.f[0] = x.z_dot;
  out.f[1] = (force.value - load_.stiffness * x.z - load_.damping * x.z_dot) * inverse_mass_ + standard_gravity;
  out.f[2] = -x.z_dot * p * volume.d_dz * chi_over_capacity;
  out.g[2] = gas_.gas_constant * gas_.temperature * chi_over_capacity;
  return out;
}

PlantState Plant::derivative(const PlantState& x, double mass_flow) const {
  const ControlAffine fg = control_affine(x);
  return {fg.f[0], fg.f[1], fg.f[2] + fg.g[2] * mass_flow};
}

double Plant::valve_mass_flow(const PlantState& x, double valve) const {
  return valve_.mass_flow(valve, x.p_rel + gas_.ambient_pressure, gas_.ambient_pressure, gas_.ambient_density);
}

PlantState Plant::derivative_at_valve(const PlantState& x, double valve) const {
  return derivative_at_conductance(x, valve_.conductance(valve));
}

PlantState Plant::derivative_at_conductance(const PlantState& x, double conductance) const {
  return derivative(x, valve_.mass_flow_at_conductance(conductance, x.p_rel + gas_.ambient_pressure,
                                                       gas_.ambient_pressure, gas_.ambient_density));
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

} // namespace pta::model
