#include "model/integrate.hpp"

#include <boost/numeric/odeint.hpp>

#include <array>

namespace pta::model {

PlantState Rk4::advance(const Plant& plant, const PlantState& x, double valve, double dt) const {
  const double conductance = plant.valve().conductance(valve);
  return plant.visit_maps([&](const auto& sample) {
    return rk4_steps(x, dt / substeps, substeps, [&](const PlantState& s) {
      return plant.derivative_at_conductance(s, conductance, sample(s.z, s.p_rel));
    });
  });
}

PlantState DormandPrince::advance(const Plant& plant, const PlantState& x, double valve, double dt) const {
  namespace odeint = boost::numeric::odeint;
  using Vector = std::array<double, 3>;
  Vector state{x.z, x.z_dot, x.p_rel};
  const auto system = [&](const Vector& s, Vector& ds, double) {
    const PlantState d = plant.derivative_at_valve({s[0], s[1], s[2]}, valve);
    ds = {d.z, d.z_dot, d.p_rel};
  };
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<Vector>>(absolute_tolerance, relative_tolerance);
  odeint::integrate_adaptive(stepper, system, state, 0.0, dt, dt / 10.0);
  return {state[0], state[1], state[2]};
}

} // namespace pta::model
