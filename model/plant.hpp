#pragma once
// The PTA rig in state space: eqs (2), (7), (12) of the paper, with the gravity sign of eq (2) (docs/background.md
// section 1: eq (12a) misprints -g). State x = [z, z_dot, p - p_a], input u = mdot.

#include "model/maps/maps.hpp"
#include "model/maps/polynomial_map.hpp"
#include "model/valve.hpp"

#include <array>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>

namespace pta::model {

inline constexpr double standard_gravity = 9.80665; ///< g in m/s^2, acting along +z (eq 2)
inline constexpr double air_gas_constant = 287.058; ///< R_s of dry air in J/(kg K)

/// x of eq (10).
struct PlantState {
  double z = 0.0;     ///< travel x1 in m
  double z_dot = 0.0; ///< velocity x2 in m/s
  double p_rel = 0.0; ///< chamber pressure above ambient x3 in Pa
};
inline PlantState operator+(const PlantState& a, const PlantState& b) {
  return {a.z + b.z, a.z_dot + b.z_dot, a.p_rel + b.p_rel};
}
inline PlantState operator*(double factor, const PlantState& x) {
  return {factor * x.z, factor * x.z_dot, factor * x.p_rel};
}

/// Mass-spring-damper of eq (2).
struct Load {
  double mass = 10.0;     ///< m1 in kg
  double stiffness = 4e4; ///< k1 in N/m
  double damping = 400.0; ///< d1 in N s/m
};

struct Gas {
  double polytropic_exponent = 1.2;       ///< chi in [1, 1.4]
  double temperature = 293.15;            ///< T in K
  double ambient_pressure = 101325.0;     ///< p_a in Pa absolute
  double ambient_density = 1.204;         ///< rho_a in kg/m^3
  double gas_constant = air_gas_constant; ///< R_s in J/(kg K)
};

/// f(x) and g(x) of eq (12) with the map samples they were computed from (the controller needs F's partials).
struct ControlAffine {
  std::array<double, 3> f{};
  std::array<double, 3> g{};
  ChamberSample chamber;
  /// dx/dt = f(x) + g(x) u for a mass flow u in kg/s.
  [[nodiscard]] PlantState derivative(double mass_flow) const { return {f[0], f[1], f[2] + g[2] * mass_flow}; }
};

/// What a simulation reports beside the state.
struct PlantOutputs {
  double mass_flow = 0.0; ///< kg/s into the chamber
  double force = 0.0;     ///< N
  double volume = 0.0;    ///< m^3
  bool maps_in_range = true;
};

/// The plant: const after construction; the state lives in PlantState.
class Plant {
public:
  Plant(std::shared_ptr<const ChamberMaps> maps, Load load, Gas gas, Valve valve);

  /// f(x), g(x) of eq (12).
  [[nodiscard]] ControlAffine control_affine(const PlantState& x) const;
  /// f(x), g(x) of eq (12) from the maps already sampled at x (of the force, only the value is used).
  [[nodiscard]] ControlAffine control_affine(const PlantState& x, const ChamberSample& chamber) const {
    ControlAffine out;
    out.chamber = chamber;
    const double p = x.p_rel + gas_.ambient_pressure;
    const double chi = gas_.polytropic_exponent;
    const double chi_over_capacity = chi / (chamber.volume.value + chi * p * chamber.volume.d_dp); // V + chi p V_p
    out.f[0] = x.z_dot;
    out.f[1] =
        (chamber.force.value - load_.stiffness * x.z - load_.damping * x.z_dot) * inverse_mass_ + standard_gravity;
    out.f[2] = -x.z_dot * p * chamber.volume.d_dz * chi_over_capacity;
    out.g[2] = gas_.gas_constant * gas_.temperature * chi_over_capacity;
    return out;
  }
  /// dx/dt = f(x) + g(x) u for a mass flow u in kg/s.
  [[nodiscard]] PlantState derivative(const PlantState& x, double mass_flow) const;
  /// dx/dt with the valve at spool position v (eq 9 feeding eq 12).
  [[nodiscard]] PlantState derivative_at_valve(const PlantState& x, double valve) const;
  /// dx/dt at a valve conductance c = C(v) in m^3/(s Pa) already looked up (it is constant over a held period).
  [[nodiscard]] PlantState derivative_at_conductance(const PlantState& x, double conductance) const;
  /// The same from the maps already sampled at x.
  [[nodiscard]] PlantState derivative_at_conductance(const PlantState& x, double conductance,
                                                     const ChamberSample& chamber) const {
    return control_affine(x, chamber)
        .derivative(valve_.mass_flow_at_conductance(conductance, x.p_rel + gas_.ambient_pressure, gas_.ambient_pressure,
                                                    gas_.ambient_density));
  }
  /// Calls visit(sample) with sample(z, p_rel) = maps().evaluate(z, p_rel), of a type fixed at compile time where
  /// the maps are polynomials of common degrees (PolynomialSampler): an integrator that inlines it evaluates the
  /// maps in registers and skips the partials it does not use. Equal to evaluate to rounding.
  template <class Visitor>
  decltype(auto) visit_maps(Visitor&& visit) const;
  /// Mass flow of eq (9) in kg/s at spool position v and state x.
  [[nodiscard]] double valve_mass_flow(const PlantState& x, double valve) const;
  /// The valve's limits at x, valve_mass_flow at v = 1 and v = -1, in kg/s: what the controller's valve inversion
  /// and the recorder need every period, inline.
  struct FlowLimits {
    double inflow;  ///< u_max, kg/s: fully open to the supply
    double outflow; ///< u_min, kg/s (negative): fully open to the exhaust
  };
  [[nodiscard]] FlowLimits valve_flow_limits(const PlantState& x) const {
    const double p = x.p_rel + gas_.ambient_pressure;
    const auto at = [&](double conductance) {
      return valve_.mass_flow_at_conductance(conductance, p, gas_.ambient_pressure, gas_.ambient_density);
    };
    return {at(valve_.conductance.max()), at(valve_.conductance.min())};
  }
  [[nodiscard]] PlantOutputs outputs(const PlantState& x, double valve) const;
  /// phi(x) of eq (15): [y, y', y''].
  [[nodiscard]] std::array<double, 3> flat_coordinates(const PlantState& x) const;
  /// The rest state at relative pressure p_rel: F(z, p) = k1 z - m1 g solved for z by bisection.
  [[nodiscard]] PlantState rest_state(double p_rel) const;
  /// The relative pressure in Pa at which the plant rests at travel z (m): F(z, p) = k1 z - m1 g solved for p by
  /// bisection over the maps' pressure range, to 1e-9 relative; nullopt when no pressure of that range holds it.
  [[nodiscard]] std::optional<double> rest_pressure(double z) const;

  [[nodiscard]] const ChamberMaps& maps() const { return *maps_; }
  /// The maps, shared: a plant built over them (model::with_effects) keeps them alive.
  [[nodiscard]] const std::shared_ptr<const ChamberMaps>& shared_maps() const { return maps_; }
  /// maps().range(), found once.
  [[nodiscard]] const MapRange& map_range() const { return map_range_; }
  /// The maps when they are polynomials (eq 1), else null: found once, not by a cast per call.
  [[nodiscard]] const PolynomialMaps* polynomial_maps() const { return polynomial_maps_; }
  [[nodiscard]] const Load& load() const { return load_; }
  /// 1/m1 in 1/kg, found once: a multiplication in every derivative instead of a division.
  [[nodiscard]] double inverse_mass() const { return inverse_mass_; }
  [[nodiscard]] const Gas& gas() const { return gas_; }
  [[nodiscard]] const Valve& valve() const { return valve_; }

private:
  std::shared_ptr<const ChamberMaps> maps_;
  Load load_;
  Gas gas_;
  Valve valve_;
  double inverse_mass_; ///< 1/m1 in 1/kg: a multiplication in every derivative instead of a division
  const PolynomialMaps* polynomial_maps_;
  MapRange map_range_;
  /// 1 + the index in detail::CompiledSamplers of the maps' degrees; 0 for the general path.
  size_t compiled_sampler_ = 0;
};

/// PolynomialMaps::evaluate for degrees known at compile time (see Plant::visit_maps).
template <int force_z, int force_p, int volume_z, int volume_p>
struct PolynomialSampler {
  const PolynomialMaps& maps;
  static constexpr std::array degrees{force_z, force_p, volume_z, volume_p};
  [[nodiscard]] ChamberSample operator()(double z, double p_rel) const {
    return maps.sample(horner<force_z, force_p>(maps.force().coefficients.data(), z, p_rel),
                       horner<volume_z, volume_p>(maps.volume().coefficients.data(), z, p_rel), z, p_rel);
  }
  /// PolynomialSurface::coefficients_in_p of the force, where it is quadratic in p or less.
  [[nodiscard]] std::array<double, 3> force_in_p(double z) const requires(force_p <= 2) {
    return coefficients_in_p(maps.force().coefficients.data(), force_z, force_p, z);
  }
};

/// The general sampler: the maps behind their interface.
struct InterfaceSampler {
  const ChamberMaps& maps;
  [[nodiscard]] ChamberSample operator()(double z, double p_rel) const { return maps.evaluate(z, p_rel); }
};

namespace detail {
/// The degrees (force z, force p, volume z, volume p) with a sampler of their own: the paper's, and neighbours a
/// fit might choose. Other degrees take the general path.
using CompiledSamplers =
    std::tuple<PolynomialSampler<4, 2, 2, 1>, PolynomialSampler<3, 2, 2, 1>, PolynomialSampler<5, 2, 2, 1>,
               PolynomialSampler<4, 3, 2, 2>, PolynomialSampler<3, 2, 3, 2>>;
} // namespace detail

template <class Visitor>
decltype(auto) Plant::visit_maps(Visitor&& visit) const {
  return [&]<size_t... k>(std::index_sequence<k...>) {
    using Result = decltype(visit(InterfaceSampler{*maps_}));
    Result result{};
    using Samplers = detail::CompiledSamplers;
    const bool compiled =
        ((compiled_sampler_ == k + 1 && (result = visit(std::tuple_element_t<k, Samplers>{*polynomial_maps_}), true)) ||
         ...);
    if (!compiled) result = visit(InterfaceSampler{*maps_});
    return result;
  }
  (std::make_index_sequence<std::tuple_size_v<detail::CompiledSamplers>>{});
}

} // namespace pta::model
