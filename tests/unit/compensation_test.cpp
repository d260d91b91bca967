// The controller's compensation of the rig's effects (docs/compensation.md): each effect, hidden in the rig's physics,
// is tracked closer with it compensated than without. Each case was seen failing with its term removed from
// model::with_effects, the feedforward or the sensor offsets.

#include "controller/controller.hpp"
#include "controller/trajectory.hpp"
#include "model/effects.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace pta {
namespace {

using controller::Compensation;
using controller::ControllerSettings;

/// Up from 18 to 26 mm in 2 s, a hold, and back down in 2 s: both the supply and the exhaust path, at half the
/// valve's reach at most.
controller::MotionPlan up_and_back() {
  controller::MotionPlan plan(0.018);           // m
  plan.add({.target = 0.026, .duration = 2.0}); // m, s
  plan.add({.start_time = 2.5, .target = 0.018, .duration = 2.0});
  return plan;
}
constexpr double run_duration = 5.0; // s
constexpr double period = 1e-3;      // s

/// The rig's valve and sensor chain as the emulator has it (emulator::Rig::step): a delay line of whole periods, the
/// spool's lag, and each sensor's lag.
struct Chain {
  double valve_delay = 0.0, spool_lag = 0.0, position_lag = 0.0, pressure_lag = 0.0; ///< s
};

struct Tracking {
  double max = 0.0, rms = 0.0; ///< m: of y_d - z
};

/// How a rig with `effects` (and sensor offsets) driven by the controller tracks up_and_back, at 1 kHz.
Tracking tracking(const model::Effects& effects, double position_offset, double pressure_offset,
                  const ControllerSettings& settings, const Chain& chain = {}) {
  const model::Plant plant = test::pta200();
  const model::RigPhysics rig(plant, effects, model::Relief{});
  const model::Plant folded = model::with_effects(plant, effects);
  model::RigPhysicsState x = rig.at(folded.rest_state(*folded.rest_pressure(0.018)));
  const controller::Controller controller(plant, settings);
  controller::ControllerState state;
  const controller::MotionPlan plan = up_and_back();
  const auto delay = static_cast<size_t>(std::lround(chain.valve_delay / period));
  std::vector<double> commands(delay + 1, 0.0); // the delay line, oldest first
  double spool = 0.0;
  model::PlantState read = x.plant;
  Tracking out;
  int samples = 0;
  for (; samples * period < run_duration; ++samples) {
    const double t = samples * period;
    const double error = plan.at(t).y - x.plant.z;
    out.max = std::max(out.max, std::abs(error));
    out.rms += error * error;
    const controller::SensorSample sample{read.z + position_offset, read.p_rel + pressure_offset, true};
    commands.push_back(controller.step(state, t, plan, sample, false).valve.v);
    commands.erase(commands.begin());
    spool = model::lag_step(spool, commands.front(), period, chain.spool_lag);
    x = rig.advance(x, spool, period, 1);
    read = {model::lag_step(read.z, x.plant.z, period, chain.position_lag), 0.0,
            model::lag_step(read.p_rel, x.plant.p_rel, period, chain.pressure_lag)};
  }
  out.rms = std::sqrt(out.rms / samples);
  return out;
}

struct Case {
  std::string name;
  model::Effects effects;
  double position_offset = 0.0, pressure_offset = 0.0; ///< m, Pa
};

std::vector<Case> cases() {
  std::vector<Case> out;
  const auto with = [&](std::string name, auto field, double value) {
    Case c{std::move(name), {}};
    c.effects.*field = value;
    out.push_back(c);
  };
  using E = model::Effects;
  with("mass_error", &E::mass_error, 0.5);
  with("stiffness_error", &E::stiffness_error, 0.15);
  with("damping_error", &E::damping_error, 1.0);
  with("force_gain", &E::force_gain, 0.92);
  with("volume_error", &E::volume_error, 0.2);
  with("dead_volume", &E::dead_volume, 3e-5);
  with("polytropic_exponent", &E::polytropic_exponent, 1.4);
  with("temperature_offset", &E::temperature_offset, 30.0);
  with("leak_conductance", &E::leak_conductance, 4e-9);
  with("inflow_conductance_error", &E::inflow_conductance_error, -0.3);
  with("exhaust_conductance_error", &E::exhaust_conductance_error, -0.3);
  with("valve_dead_band", &E::valve_dead_band, 0.1);
  with("supply_pressure_offset", &E::supply_pressure_offset, -3e4);
  with("supply_droop", &E::supply_droop, 0.3);
  with("heat_time_constant", &E::heat_time_constant, 1.5);
  Case coulomb{"coulomb_friction", {}};
  coulomb.effects.friction.coulomb = 40.0;
  out.push_back(coulomb);
  Case stribeck{"stribeck_friction", {}};
  stribeck.effects.friction = {30.0, 15.0, 2e-3};
  out.push_back(stribeck);
  return out;
}

// Each effect compensated at least halves the RMS tracking error and raises no max error, with the feedforward alone
// (what compensation changes) and in the paper's loop. The effects of the model's equations come back to the clean
// rig's tracking; friction's, sticking where the motion starts and ends, by a factor of 3 to 10.
TEST(Compensation, EachEffectCompensatedTracksCloser) {
  ControllerSettings feedforward_only;
  feedforward_only.gains = {0.0, 0.0};
  for (const ControllerSettings& loop : {feedforward_only, ControllerSettings{}}) {
    const bool closed = loop.gains.pressure > 0.0;
    const Tracking clean = tracking({}, 0.0, 0.0, loop);
    for (const Case& c : cases()) {
      ControllerSettings compensating = loop;
      compensating.compensation.effects = c.effects;
      const Tracking without = tracking(c.effects, 0.0, 0.0, loop);
      const Tracking with = tracking(c.effects, 0.0, 0.0, compensating);
      const std::string what = c.name + (closed ? " in the loop" : " fed forward");
      EXPECT_LT(with.rms, 0.5 * without.rms) << what;
      EXPECT_LT(with.max, without.max) << what;
      if (c.effects.friction == model::Friction{}) {
        EXPECT_LT(with.max, 1.3 * clean.max) << what;
      }
    }
  }
}

// A sensor's offset only feedback sees: the loop drives the reading, not the travel, to the reference.
TEST(Compensation, TheLoopTracksTheTravelNotTheOffsetReading) {
  const ControllerSettings paper;
  const Tracking clean = tracking({}, 0.0, 0.0, paper);
  for (const auto& [position, pressure] : {std::pair{2e-4, 0.0}, std::pair{0.0, 3e3}}) {
    ControllerSettings compensating = paper;
    compensating.compensation.position_offset = position; // m
    compensating.compensation.pressure_offset = pressure; // Pa
    const Tracking without = tracking({}, position, pressure, paper);
    const Tracking with = tracking({}, position, pressure, compensating);
    EXPECT_NEAR(with.max, clean.max, 1e-9) << position << " m, " << pressure << " Pa";
    EXPECT_GT(without.rms, 2.0 * clean.rms) << position << " m, " << pressure << " Pa";
  }
}

// The friction fed forward keeps eq (19) exact: at x_d, the plant with that friction (its smoothed law) accelerates at
// y_d'' and the acceleration changes at y_d''' under u_ff. Seen failing without the slope of friction in alpha and
// without its force.
TEST(Compensation, FrictionFedForwardKeepsTheFlatOutputsDerivatives) {
  const model::Plant plant = test::pta200();
  const controller::FeedforwardTerms terms{{30.0, 15.0, 2e-3}, 0.0};
  const double mass = plant.load().mass; // kg
  // m/s^2: the plant's acceleration at x with the friction the feedforward assumes.
  const auto acceleration = [&](const model::PlantState& x) {
    return plant.derivative(x, 0.0).z_dot - controller::friction_force(terms.friction, x.z_dot).value / mass;
  };
  for (const double v : {-0.01, -1e-3, -2e-4, 1e-4, 5e-4, 3e-3, 0.02}) {
    const controller::Reference reference{0.022, v, 0.05, 0.4};
    const controller::FeedforwardPoint ff = controller::feedforward(plant, reference, terms);
    ASSERT_EQ(ff.status, controller::InverseStatus::ok);
    EXPECT_NEAR(acceleration(ff.x_d), reference.y_ddot, 1e-9) << "v " << v;
    model::PlantState rate = plant.derivative(ff.x_d, ff.u_ff);
    rate.z_dot = acceleration(ff.x_d);
    constexpr double h = 1e-7; // s
    const double jerk = (acceleration(ff.x_d + h * rate) - acceleration(ff.x_d + -h * rate)) / (2 * h);
    EXPECT_NEAR(jerk, reference.y_dddot, 1e-3) << "v " << v;
  }
}

// A mass stuck short of its target at a hold, where the desired velocity is zero, is pushed on toward it: the
// pressure reference rises by the friction it meets moving there, through the force map's slope, and falls past the
// target; at the target nothing is added. Seen failing with friction_toward_target returning 0.
TEST(Compensation, FrictionAtAHoldPushesTheMassTowardItsTarget) {
  const model::Plant plant = test::pta200();
  ControllerSettings settings;
  settings.compensation.effects.friction = {30.0, 15.0, 2e-3}; // N, N, m/s
  const controller::Controller controller(plant, settings);
  const controller::MotionPlan hold(0.022);                    // m
  const double p_rel = *plant.rest_pressure(0.022);            // Pa
  for (const double error : {-2e-4, -2e-5, 0.0, 2e-5, 2e-4}) { // m: target less travel
    controller::ControllerState state;
    const double z = 0.022 - error; // m
    const controller::ControllerOutput out = controller.step(state, 0.0, hold, {z, p_rel, true}, false);
    const double push = (out.pressure_reference - out.x3_d) * plant.maps().evaluate(z, p_rel).force.d_dp; // N
    if (error == 0.0) {
      EXPECT_EQ(push, 0.0);
      continue;
    }
    EXPECT_GT(push * std::copysign(1.0, error), 29.9) << "error " << error << " m"; // at least the Coulomb level
    EXPECT_LT(std::abs(push), 45.0) << "error " << error << " m";                   // at most the breakaway force
  }
}

// With nothing to compensate the controller is the paper's, to the bit.
TEST(Compensation, NothingCompensatedIsThePapersController) {
  const ControllerSettings paper;
  ControllerSettings empty = paper;
  empty.compensation = Compensation{};
  const model::Effects friction{.friction = {40.0, 0.0, 1e-3}};
  EXPECT_EQ(tracking(friction, 0.0, 0.0, paper).rms, tracking(friction, 0.0, 0.0, empty).rms);
}

} // namespace
} // namespace pta

namespace pta {
namespace {

// The valve's delay and its spool's lag, fed forward ahead of time, and each sensor's lag, predicted away along the
// reference: each at least halves the RMS error and raises no max, at the diagnosis tests' magnitudes (4-20 ms).
// Seen failing with the lead taken as 0 and with the lagged reference not advanced.
TEST(Compensation, TheValvesDelayAndLagAndTheSensorsLagsArePredictedAway) {
  const ControllerSettings paper;
  struct LagCase {
    std::string name;
    Chain chain;
    double controller::Compensation::*field;
    double value; ///< s
  };
  using C = controller::Compensation;
  const std::vector<LagCase> lags = {
      {"valve_delay", {.valve_delay = 0.012}, &C::valve_delay, 0.012},
      {"spool_lag", {.spool_lag = 0.012}, &C::spool_lag, 0.012},
      {"position_sensor_lag", {.position_lag = 0.012}, &C::position_sensor_lag, 0.012},
      {"pressure_sensor_lag", {.pressure_lag = 0.012}, &C::pressure_sensor_lag, 0.012},
  };
  for (const LagCase& c : lags) {
    ControllerSettings compensating = paper;
    compensating.compensation.*c.field = c.value;
    const Tracking without = tracking({}, 0.0, 0.0, paper, c.chain);
    const Tracking with = tracking({}, 0.0, 0.0, compensating, c.chain);
    std::cout << c.name << ": max " << without.max << " -> " << with.max << " m, RMS " << without.rms << " -> "
              << with.rms << " m\n";
    EXPECT_LT(with.rms, 0.5 * without.rms) << c.name;
    EXPECT_LT(with.max, without.max) << c.name;
  }
}

} // namespace
} // namespace pta

namespace pta {
namespace {

// With the supply's droop, the inversion finds the spool that gives the flow asked for on the rig, dead band and all,
// and the inflow limit is the rig's peak inflow, which lies below full opening where the supply falls faster than the
// spool opens. Seen failing with the droop left out of the inversion (v off by up to 0.77) and with the limit taken at
// v = 1 (at 80 kPa the drooped supply is below the chamber's pressure there).
TEST(Compensation, TheDroopingSupplysValveInversionGivesTheRigsSpool) {
  const model::Plant plant = test::pta200();
  for (const double band : {0.0, 0.05}) {
    model::Effects effects;
    effects.supply_droop = 0.3;
    effects.valve_dead_band = band;
    const model::RigPhysics rig(plant, effects, model::Relief{});
    const model::Plant folded = model::with_effects(plant, effects);
    const controller::SupplyDroop droop{effects.supply_droop, band};
    for (const double p_rel : {0.0, 3e4, 8e4}) { // Pa
      const model::PlantState x{0.02, 0.0, p_rel};
      double peak_v = 0.0, peak = 0.0; // the rig's peak inflow, scanned
      for (int k = 0; k <= 10000; ++k)
        if (const double flow = rig.valve_mass_flow(x, k * 1e-4); flow > peak) {
          peak = flow;
          peak_v = k * 1e-4;
        }
      EXPECT_NEAR(controller::inflow_limit(folded, x, droop), peak, 1e-6 * peak) << p_rel << " Pa";
      for (const double v : {0.1, 0.3, 0.6, 0.9}) {
        const double spool = band + v * (peak_v - band); // past the band, below the peak
        const controller::ValveCommand command =
            controller::invert_valve(folded, x, rig.valve_mass_flow(x, spool), droop);
        EXPECT_FALSE(command.saturated);
        EXPECT_NEAR(command.v, spool, 1e-6) << "band " << band << ", p_rel " << p_rel << " Pa";
      }
    }
  }
}

} // namespace
} // namespace pta
