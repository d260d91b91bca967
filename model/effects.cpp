#include "model/effects.hpp"

#include "model/integrate.hpp"

#include <algorithm>
#include <cmath>

namespace pta::model {

namespace {

/// Maps with the effects' force gain, volume error and dead volume.
class CorrectedMaps final : public ChamberMaps {
public:
  CorrectedMaps(std::shared_ptr<const ChamberMaps> nominal, const Effects& effects)
      : nominal_(std::move(nominal)), effects_(effects) {}
  [[nodiscard]] ChamberSample evaluate(double z, double p_rel) const override {
    const ChamberSample at = nominal_->evaluate(z, p_rel);
    return {corrected_force(at.force, effects_), corrected_volume(at.volume, effects_)};
  }
  [[nodiscard]] MapRange range() const override { return nominal_->range(); }

private:
  std::shared_ptr<const ChamberMaps> nominal_;
  Effects effects_;
};

/// The valve's table as the rig has it: each side's conductance scaled by its gain, and a dead band b closing the
/// spool within |v| <= b with C stretched over the rest, C'(v) = C(sign(v) (|v| - b) / (1 - b)) (RigPhysics::opening).
ConductanceTable rig_table(const ConductanceTable& nominal, double band, double inflow_gain, double exhaust_gain) {
  std::vector<double> spool = nominal.positions();
  if (!std::ranges::binary_search(spool, 0.0)) spool.insert(std::ranges::upper_bound(spool, 0.0), 0.0);
  std::vector<double> position, conductance;
  for (const double s : spool) {
    const double c = nominal(s) * (nominal(s) < 0.0 ? exhaust_gain : inflow_gain);
    const auto add = [&](double v) {
      position.push_back(v);
      conductance.push_back(c);
    };
    if (s == 0.0 && band > 0.0) {
      add(-band);
      add(band);
    } else add(s == 0.0 ? 0.0 : std::copysign(band + (1.0 - band) * std::abs(s), s));
  }
  return {std::move(position), std::move(conductance)};
}

} // namespace

Plant with_effects(const Plant& nominal, const Effects& e) {
  Load load = nominal.load();
  load.mass *= 1.0 + e.mass_error;
  load.stiffness *= 1.0 + e.stiffness_error;
  load.damping *= 1.0 + e.damping_error;
  Gas gas = nominal.gas();
  gas.temperature += e.temperature_offset;
  if (e.polytropic_exponent > 0.0) gas.polytropic_exponent = e.polytropic_exponent;
  Valve valve = nominal.valve();
  valve.supply_pressure += e.supply_pressure_offset;
  if (e.valve_dead_band != 0.0 || e.inflow_conductance_error != 0.0 || e.exhaust_conductance_error != 0.0)
    valve.conductance = rig_table(nominal.valve().conductance, e.valve_dead_band, 1.0 + e.inflow_conductance_error,
                                  1.0 + e.exhaust_conductance_error);
  const bool maps_nominal = e.force_gain == 1.0 && e.volume_error == 0.0 && e.dead_volume == 0.0;
  return {maps_nominal ? nominal.shared_maps() : std::make_shared<CorrectedMaps>(nominal.shared_maps(), e), load, gas,
          std::move(valve)};
}

RigPhysicsState operator+(const RigPhysicsState& a, const RigPhysicsState& b) {
  return {a.plant + b.plant, a.gas_mass + b.gas_mass};
}
RigPhysicsState operator*(double factor, const RigPhysicsState& x) { return {factor * x.plant, factor * x.gas_mass}; }

namespace {
/// Whether every effect that acts in the derivative is off. The effects that act only on the valve's opening and the
/// supply behind it (RigPhysics::opening), and the Stribeck velocity without a Stribeck force, leave it nominal; any
/// other field of Effects, a new one too, makes it the general derivative.
bool acts_nominally_in_the_derivative(const Effects& effects) {
  Effects acting = effects;
  acting.valve_dead_band = acting.inflow_conductance_error = acting.exhaust_conductance_error = 0.0;
  acting.supply_pressure_offset = acting.supply_droop = acting.supply_loss = 0.0;
  acting.friction.stribeck_velocity = Friction{}.stribeck_velocity;
  return acting == Effects{};
}
} // namespace

RigPhysics::RigPhysics(const Plant& nominal, const Effects& effects, const Relief& relief)
    : nominal_(nominal), effects_(effects), relief_(relief),
      wall_temperature_(nominal.gas().temperature + effects.temperature_offset),
      inverse_mass_(nominal.inverse_mass() / (1.0 + effects.mass_error)),
      derivative_is_nominal_(acts_nominally_in_the_derivative(effects)) {}

RigPhysicsState RigPhysics::at(const PlantState& x) const {
  const Gas& gas = nominal_.gas();
  const double v = volume(nominal_.maps().evaluate(x.z, x.p_rel).volume).value;
  return {x, (x.p_rel + gas.ambient_pressure) * v / (gas.gas_constant * wall_temperature_)};
}

double RigPhysics::gas_temperature(const RigPhysicsState& x) const {
  const Gas& gas = nominal_.gas();
  const double v = volume(nominal_.maps().evaluate(x.plant.z, x.plant.p_rel).volume).value;
  return (x.plant.p_rel + gas.ambient_pressure) * v / (x.gas_mass * gas.gas_constant);
}

RigPhysics::Opening RigPhysics::opening(double valve) const {
  const Valve& nominal = nominal_.valve();
  const double band = effects_.valve_dead_band;
  const double magnitude = std::abs(valve) <= band ? 0.0 : (std::abs(valve) - band) / (1.0 - band);
  const double spool = std::copysign(magnitude, valve);
  Opening out{nominal.conductance(spool), 0.0};
  out.conductance *=
      1.0 + (out.conductance < 0.0 ? effects_.exhaust_conductance_error : effects_.inflow_conductance_error);
  const double supply = (nominal.supply_pressure + effects_.supply_pressure_offset) * (1.0 - effects_.supply_loss) *
                        (1.0 - effects_.supply_droop * std::max(spool, 0.0));
  out.supply = std::max(supply, nominal_.gas().ambient_pressure);
  return out;
}

double RigPhysics::valve_mass_flow(const PlantState& x, const Opening& opening) const {
  const Gas& gas = nominal_.gas();
  return model::valve_mass_flow(nominal_.valve().flow_function, opening.conductance, opening.supply,
                                x.p_rel + gas.ambient_pressure, gas.ambient_pressure, gas.ambient_density);
}

double RigPhysics::valve_mass_flow(const PlantState& x, double valve) const {
  return valve_mass_flow(x, opening(valve));
}

double RigPhysics::loss_mass_flow(const PlantState& x) const {
  const Gas& gas = nominal_.gas();
  const double p = x.p_rel + gas.ambient_pressure;
  double conductance = effects_.leak_conductance;
  if (relief_.pressure > 0.0 && x.p_rel > relief_.pressure) conductance += relief_.conductance;
  if (conductance == 0.0) return 0.0;
  return -orifice_mass_flow(nominal_.valve().flow_function, conductance, p, gas.ambient_pressure, gas.ambient_density);
}

RigPhysicsState RigPhysics::derivative(const RigPhysicsState& state, double valve) const {
  const double z_dot = state.plant.z_dot;
  return derivative(state, opening(valve), nominal_.maps().evaluate(state.plant.z, state.plant.p_rel),
                    z_dot > 0.0   ? 1.0
                    : z_dot < 0.0 ? -1.0
                                  : 0.0);
}

double RigPhysics::friction_level(double z_dot) const {
  const Friction& f = effects_.friction;
  return f.coulomb + f.stribeck * std::exp(-std::pow(z_dot / f.stribeck_velocity, 2));
}

bool RigPhysics::has_friction() const { return effects_.friction.coulomb != 0.0 || effects_.friction.stribeck != 0.0; }

template <bool only_relief>
RigPhysicsState RigPhysics::derivative(const RigPhysicsState& state, const Opening& opening,
                                       const ChamberSample& chamber, double sliding) const {
  const PlantState& x = state.plant;
  const Load& load = nominal_.load();
  const Gas& gas = nominal_.gas();
  const double friction = only_relief || sliding == 0.0 ? 0.0 : -sliding * friction_level(x.z_dot);
  const double stiffness = only_relief ? load.stiffness : load.stiffness * (1.0 + effects_.stiffness_error);
  const double damping = only_relief ? load.damping : load.damping * (1.0 + effects_.damping_error);
  const double force = only_relief ? chamber.force.value : corrected_force(chamber.force, effects_).value;
  const double inverse_mass = only_relief ? nominal_.inverse_mass() : inverse_mass_;
  const double acceleration =
      only_relief || sliding != 0.0 || !has_friction()
          ? (force - stiffness * x.z - damping * x.z_dot + friction) * inverse_mass + standard_gravity
          : 0.0;

  const double inflow = valve_mass_flow(x, opening);
  const double loss = loss_mass_flow(x);
  const double p = x.p_rel + gas.ambient_pressure;
  const MapSample v = only_relief ? chamber.volume : volume(chamber.volume);
  const double wall = only_relief ? gas.temperature : wall_temperature_;
  double p_dot = 0.0;
  if (!only_relief && effects_.heat_time_constant > 0.0) {
    const HeatExchangingGas heat{wall, p * v.value / (state.gas_mass * gas.gas_constant), effects_.heat_time_constant,
                                 gas.gas_constant};
    p_dot = heat_exchanging_pressure_rate(heat, v, p, x.z_dot, std::max(inflow, 0.0), std::min(inflow, 0.0) + loss);
  } else {
    const double chi =
        !only_relief && effects_.polytropic_exponent > 0.0 ? effects_.polytropic_exponent : gas.polytropic_exponent;
    p_dot = chi * ((inflow + loss) * gas.gas_constant * wall - x.z_dot * p * v.d_dz) / (v.value + chi * p * v.d_dp);
  }
  return {{x.z_dot, acceleration, p_dot}, inflow + loss};
}

RigPhysicsState RigPhysics::advance(const RigPhysicsState& x, double valve, double dt, int substeps) const {
  const Opening held = opening(valve); // the spool is held over the period: its table is looked up once
  const double h = dt / substeps;
  if (!has_friction()) {
    const auto steps = [&]<bool only_relief>(std::bool_constant<only_relief>) {
      return nominal_.visit_maps([&](const auto& sample) {
        return rk4_steps(x, h, substeps, [&](const RigPhysicsState& s) {
          return derivative<only_relief>(s, held, sample(s.plant.z, s.plant.p_rel), 0.0);
        });
      });
    };
    return derivative_is_nominal() ? steps(std::true_type{}) : steps(std::false_type{});
  }
  return nominal_.visit_maps([&](const auto& sample) {
    RigPhysicsState s = x;
    for (int k = 0; k < substeps; ++k) {
      double sliding = s.plant.z_dot > 0.0 ? 1.0 : s.plant.z_dot < 0.0 ? -1.0 : 0.0;
      if (sliding == 0.0) {
        // At rest it tries to slide where the other forces pull it, against the breakaway force; where they stay
        // within it the step reverses and it is held (below). The pull is the acceleration sliding forward with the
        // friction that meets it there added back.
        const double pull = derivative(s, held, sample(s.plant.z, s.plant.p_rel), 1.0).plant.z_dot / inverse_mass_ +
                            friction_level(0.0);
        sliding = pull > 0.0 ? 1.0 : pull < 0.0 ? -1.0 : 0.0;
      }
      const auto step = [&](const RigPhysicsState& from, double direction) {
        return rk4_step(from, h, [&](const RigPhysicsState& y) {
          return derivative(y, held, sample(y.plant.z, y.plant.p_rel), direction);
        });
      };
      RigPhysicsState next = step(s, sliding);
      if (next.plant.z_dot * sliding < 0.0) { // it came to rest within the step: taken again at rest from its start
        s.plant.z_dot = 0.0;
        next = step(s, 0.0);
      }
      s = next;
    }
    return s;
  });
}

} // namespace pta::model
