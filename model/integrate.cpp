#include "model/integrate.hpp"

#include <boost/numeric/odeint.hpp>

#include <array>

namespace pta::model {

namespace {

/// Compiled with fused multiply-add where the CPU has it, and with the rate inlined: for polynomial maps the
/// whole step stays in registers (Plant::visit_rate).
template <class Rate>
__attribute__((target_clones("arch=x86-64-v3", "default"), flatten)) PlantState
rk4_steps(const Rate& rate, PlantState x, double h, int substeps) {
  for (int k = 0; k < substeps; ++k) x = rk4_step(x, h, rate);
  return x;
}

} // namespace

PlantState Rk4::advance(const Plant& plant, const PlantState& x, double valve, double dt) const {
  return plant.visit_rate(plant.valve().conductance(valve),
                          [&](const auto& rate) { return rk4_steps(rate, x, dt / substeps, substeps); });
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
