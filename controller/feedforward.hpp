#pragma once
// Flatness-based feedforward, eqs (14)-(19): x_d = phi^-1(x*_d) and u_ff = (y_d''' - alpha(x_d)) / beta(x_d).

#include "controller/trajectory.hpp"
#include "model/effects.hpp"
#include "model/plant.hpp"

#include <array>

namespace pta::controller {

enum class InverseStatus {
  ok,          ///< F(z, p) = force solved inside the map's pressure range
  below_range, ///< even the lowest pressure of the range gives more force; p clamped to the bottom
  above_range, ///< even the highest pressure gives less force; p clamped to the top
};

struct PressureSolution {
  double p_rel = 0.0; ///< Pa
  InverseStatus status = InverseStatus::ok;
};

/// Solves F(z, p_rel) = force (N) for p_rel within the range of the model's maps: in closed form where the maps are
/// polynomials of degree <= 2 in p, by bracketed Newton for any other map.
[[nodiscard]] PressureSolution solve_pressure(const model::Plant& model, double z, double force);

/// What the feedforward adds to eqs (14)-(19) for effects beyond a Plant's equations (docs/compensation.md).
struct FeedforwardTerms {
  model::Friction friction;      ///< its force against the desired velocity is added to the force asked for
  double leak_conductance = 0.0; ///< m^3/(s Pa): the flow the leak loses at the desired state is fed in
  /// s; > 0: the gas exchanges heat with the wall (model::HeatExchangingGas) and eq (17)'s alpha and beta take its
  /// pressure rate at `gas_temperature` (K), the controller's estimate, with the wall at the model's temperature.
  double heat_time_constant = 0.0;
  double gas_temperature = 0.0;
};

/// The friction force a desired velocity v (m/s) meets, in N, and its slope in N s/m: F_c + F_s exp(-(v/v_s)^2) times
/// the sign of v smoothed through zero as tanh(v / 0.3 mm/s), so that a move's start and end ask for no step in force.
struct FrictionForce {
  double value = 0.0; ///< N
  double slope = 0.0; ///< N s/m
};
[[nodiscard]] FrictionForce friction_force(const model::Friction& friction, double v);

struct FeedforwardPoint {
  model::PlantState x_d; ///< desired state, eq (18)
  double u_ff = 0.0;     ///< kg/s, eq (19)
  double alpha = 0.0;    ///< m/s^3, eq (17a)
  double beta = 0.0;     ///< m/s^3 per kg/s, eq (17b)
  InverseStatus status = InverseStatus::ok;
};

namespace detail {

/// solve_pressure for a force a[0] + a[1] p + a[2] p^2 at this z (N; the polynomial maps' force at fixed z).
[[nodiscard]] PressureSolution solve_quadratic_pressure(const model::Plant& model, const std::array<double, 3>& a,
                                                        double z, double force);

/// feedforward with the maps sampled by `sample` (a sampler of Plant::visit_maps): a loop over many references
/// visits the maps once and has the polynomials' degrees as constants.
template <class Sampler>
[[nodiscard]] FeedforwardPoint feedforward(const model::Plant& model, const Sampler& sample, const Reference& reference,
                                           const FeedforwardTerms& terms) {
  const model::Load& load = model.load();
  const FrictionForce friction = friction_force(terms.friction, reference.y_dot);
  // Eq (15) solved for F: m1 (y'' - g) + d1 y' + k1 y, and the friction the motion meets.
  const double force = load.mass * (reference.y_ddot - model::standard_gravity) + load.damping * reference.y_dot +
                       load.stiffness * reference.y + friction.value;
  PressureSolution pressure;
  if constexpr (requires { sample.force_in_p(reference.y); })
    pressure = solve_quadratic_pressure(model, sample.force_in_p(reference.y), reference.y, force);
  else pressure = solve_pressure(model, reference.y, force);
  FeedforwardPoint out;
  out.status = pressure.status;
  out.x_d = {reference.y, reference.y_dot, pressure.p_rel};
  const model::ControlAffine fg = model.control_affine(out.x_d, sample(out.x_d.z, out.x_d.p_rel));
  const model::MapSample& f = fg.chamber.force;
  const model::Gas& gas = model.gas();
  // The acceleration x_d has, friction taken off eq (12)'s, and its rate through damping and friction's slope.
  const double acceleration = fg.f[1] - friction.value / load.mass;
  // p' = f2 + g2 u: eq (12)'s, or the heat-exchanging gas's, whose g2 differs by the flow's direction (air comes in
  // at the wall's temperature and leaves at the gas's).
  const auto pressure_rate = [&](double inflow, double outflow) {
    const model::HeatExchangingGas heat{gas.temperature, terms.gas_temperature, terms.heat_time_constant,
                                        gas.gas_constant};
    return model::heat_exchanging_pressure_rate(heat, fg.chamber.volume, out.x_d.p_rel + gas.ambient_pressure,
                                                out.x_d.z_dot, inflow, outflow);
  };
  const bool heat = terms.heat_time_constant > 0.0;
  const double f2 = heat ? pressure_rate(0.0, 0.0) : fg.f[2];
  out.alpha =
      ((f.d_dz - load.stiffness) * fg.f[0] - (load.damping + friction.slope) * acceleration + f.d_dp * f2) / load.mass;
  const double leak =
      model::orifice_mass_flow(model.valve().flow_function, terms.leak_conductance,
                               out.x_d.p_rel + gas.ambient_pressure, gas.ambient_pressure, gas.ambient_density);
  const auto fed = [&](double g2) {
    out.beta = f.d_dp * g2 / load.mass;
    out.u_ff = (reference.y_dddot - out.alpha) / out.beta + leak;
  };
  fed(heat ? pressure_rate(1.0, 0.0) - f2 : fg.g[2]);
  if (heat && out.u_ff - leak < 0.0) fed(pressure_rate(0.0, 1.0) - f2);
  return out;
}

} // namespace detail

/// Eqs (17)-(19) on the controller's model of the plant, with the terms it compensates.
[[nodiscard]] inline FeedforwardPoint feedforward(const model::Plant& model, const Reference& reference,
                                                  const FeedforwardTerms& terms = {}) {
  return model.visit_maps([&](const auto& sample) { return detail::feedforward(model, sample, reference, terms); });
}

} // namespace pta::controller
