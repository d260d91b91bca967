// The emulator's rig nodes and the hidden effects of model/effects, without processes.

#include "emulator/latency.hpp"
#include "emulator/rig.hpp"
#include "model/effects.hpp"
#include "model/integrate.hpp"
#include "model/quantities.hpp"
#include "protocol/transport.hpp"
#include "tests/support/reference_moves.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

namespace pta {
namespace {

using emulator::BadFrame;
using emulator::Rig;
using emulator::RigSettings;
using emulator::RigState;

TEST(RigPhysics, WithoutEffectsIsTheNominalPlant) {
  const model::Plant plant = test::pta200();
  const model::RigPhysics physics(plant, model::Effects{}, model::Relief{});
  const harness::ValveProfile valve =
      test::feedforward_valve_profile(plant, test::paper_fig7_plan(), 1e-3, test::paper_fig7_duration);
  model::PlantState nominal = plant.rest_state(1.8e4);
  model::RigPhysicsState rig = physics.at(nominal);
  const model::Rk4 rk4{1};
  for (int k = 0; k < 10000; ++k) {
    const double v = valve.at(k * 1e-3);
    nominal = rk4.advance(plant, nominal, v, 1e-3);
    rig = physics.advance(rig, v, 1e-3, 1);
    ASSERT_NEAR(rig.plant.z, nominal.z, 1e-12) << "step " << k;
    ASSERT_NEAR(rig.plant.p_rel, nominal.p_rel, 1e-6) << "step " << k;
  }
}

// Every effect of model::Effects that a row of emulator/conditions.hpp declares moves the rig when set alone: it is
// bound to a field the physics reads, and no effect is lost to the nominal fast path (derivative_is_nominal), which
// takes its list from what it leaves out.
TEST(RigPhysics, EveryDeclaredEffectSetAloneChangesTheRigsMotion) {
  const model::Plant plant = test::pta200();
  const model::Relief relief{1.2e5, 2e-8};
  const auto motion = [&](const model::Effects& effects) {
    const model::RigPhysics physics(plant, effects, relief);
    model::RigPhysicsState x = physics.at(plant.rest_state(*plant.rest_pressure(0.022)));
    std::vector<double> path;
    for (int k = 0; k < 400; ++k) { // a fill and a vent
      x = physics.advance(x, k < 200 ? 0.6 : -0.6, 1e-3, 1);
      path.push_back(x.plant.z);
      path.push_back(x.plant.p_rel);
    }
    return path;
  };
  const std::vector<double> nominal = motion(model::Effects{});
  int effects = 0;
  for (const emulator::Condition& c : emulator::conditions()) {
    if (c.field == nullptr || c.name == "stribeck_velocity") continue; // the shape of a law, no law alone
    emulator::RigConditions conditions;
    const model::Quantity& q = *c.declaration;
    c.field(conditions) = q.is_candidate() ? q.search.upper : q.highest;
    if (conditions.effects == model::Effects{}) continue; // the sensors', the valve's chain or a frame fault
    ++effects;
    EXPECT_NE(motion(conditions.effects), nominal) << c.name << " set alone leaves the rig's motion nominal";
  }
  EXPECT_GE(effects, 15);
}

// Effects that leave every number as it is (a stiffness error below rounding, a force gain of one and a friction of
// zero set apart) take the general derivative; with none the terms are skipped: both give the same numbers to
// rounding (fused multiply-adds may round the two differently).
TEST(RigPhysics, TheNominalDerivativeIsTheGeneralOneToRounding) {
  const model::Plant plant = test::pta200();
  const model::Relief relief{1.2e5, 2e-8};
  const model::RigPhysics nominal(plant, model::Effects{}, relief);
  model::Effects unnoticeable;
  unnoticeable.stiffness_error = 1e-300;
  const model::RigPhysics general(plant, unnoticeable, relief);
  ASSERT_TRUE(nominal.derivative_is_nominal());
  ASSERT_FALSE(general.derivative_is_nominal());
  model::RigPhysicsState a = nominal.at(plant.rest_state(1.8e4)), b = a;
  double highest = 0.0; // Pa relative
  for (int k = 0; k < 3000; ++k) {
    const double v = k < 1500 ? 1.0 : -1.0; // through the relief pressure and back
    a = nominal.advance(a, v, 1e-3, 1);
    b = general.advance(b, v, 1e-3, 1);
    ASSERT_NEAR(a.plant.z, b.plant.z, 1e-15) << "step " << k;         // m
    ASSERT_NEAR(a.plant.z_dot, b.plant.z_dot, 1e-12) << "step " << k; // m/s
    ASSERT_NEAR(a.plant.p_rel, b.plant.p_rel, 1e-8) << "step " << k;  // Pa
    ASSERT_NEAR(a.gas_mass, b.gas_mass, 1e-15) << "step " << k;       // kg
    highest = std::max(highest, a.plant.p_rel);
  }
  EXPECT_GT(highest, relief.pressure);
}

// The plant with an effect folded into its parameters moves as the rig with that effect does: one effect at a time,
// through a fill, a vent and the dead band's edges. Seen failing with each of the terms of model::with_effects
// dropped in turn.
// The gas temperature's rate the controller's estimate integrates is the rig's: T = p V / (m R) differentiated along
// RigPhysics' derivative, filling and venting, moving and at rest. Seen failing with the volume's pressure term
// dropped from V' (117 K/s against 32).
TEST(RigPhysics, TheHeatExchangingGasTemperatureRateIsTheRigsEnergyBalance) {
  const model::Plant plant = test::pta200();
  model::Effects effects;
  effects.heat_time_constant = 1.5; // s
  const model::RigPhysics rig(plant, effects, model::Relief{});
  const model::Gas& gas = plant.gas();
  for (const double valve : {0.6, -0.4, 0.0})
    for (const double z_dot : {0.0, 0.01}) { // m/s
      model::RigPhysicsState x = rig.at({0.02, z_dot, 3e4});
      x.gas_mass *= 1.05; // the gas 5 % cooler than the wall
      const model::RigPhysicsState rate = rig.derivative(x, valve);
      const double p = x.plant.p_rel + gas.ambient_pressure;
      const model::MapSample v = plant.maps().evaluate(x.plant.z, x.plant.p_rel).volume;
      const double volume_rate = v.d_dz * x.plant.z_dot + v.d_dp * rate.plant.p_rel;
      const double temperature = rig.gas_temperature(x);
      const double expected = temperature * (rate.plant.p_rel / p + volume_rate / v.value - rate.gas_mass / x.gas_mass);
      const double flow = rig.valve_mass_flow(x.plant, valve);
      const model::HeatExchangingGas heat{rig.wall_temperature(), temperature, 1.5, gas.gas_constant};
      const double got = model::heat_exchanging_temperature_rate(heat, v.value, p, volume_rate, std::max(flow, 0.0),
                                                                 std::min(flow, 0.0));
      EXPECT_NEAR(got, expected, 1e-9 * std::max(1.0, std::abs(expected))) << "valve " << valve << ", z' " << z_dot;
    }
}

TEST(RigPhysics, WithEffectsFoldsEachIntoThePlant) {
  const model::Plant plant = test::pta200();
  struct Case {
    const char* name;
    double model::Effects::*field;
    double value;
  };
  const Case cases[] = {
      {"mass_error", &model::Effects::mass_error, 0.3},
      {"stiffness_error", &model::Effects::stiffness_error, -0.2},
      {"damping_error", &model::Effects::damping_error, 0.5},
      {"force_gain", &model::Effects::force_gain, 0.9},
      {"volume_error", &model::Effects::volume_error, 0.15},
      {"dead_volume", &model::Effects::dead_volume, 2e-5},
      {"polytropic_exponent", &model::Effects::polytropic_exponent, 1.35},
      {"temperature_offset", &model::Effects::temperature_offset, 25.0},
      {"valve_dead_band", &model::Effects::valve_dead_band, 0.12},
      {"inflow_conductance_error", &model::Effects::inflow_conductance_error, -0.25},
      {"exhaust_conductance_error", &model::Effects::exhaust_conductance_error, 0.3},
      {"supply_pressure_offset", &model::Effects::supply_pressure_offset, -2e4},
  };
  for (const auto& [name, field, value] : cases) {
    model::Effects effects;
    effects.*field = value;
    const model::RigPhysics rig(plant, effects, model::Relief{});
    const model::Plant folded = model::with_effects(plant, effects);
    const model::PlantState start = plant.rest_state(2e4);
    for (const double v : {1.0, 0.4, 0.13, 0.1, -0.1, -0.13, -0.5, -1.0}) {
      const model::PlantState expected = rig.derivative(rig.at(start), v).plant;
      const model::PlantState got = folded.derivative_at_valve(start, v);
      EXPECT_NEAR(got.z_dot, expected.z_dot, 1e-12) << name << " at v " << v;                                  // m/s
      EXPECT_NEAR(got.p_rel, expected.p_rel, 1e-6 * std::abs(expected.p_rel) + 1e-9) << name << " at v " << v; // Pa/s
      const double z_ddot = folded.derivative(start, 0.0).z_dot; // m/s^2: the load and the force
      EXPECT_NEAR(z_ddot, rig.derivative(rig.at(start), 0.0).plant.z_dot, 1e-9) << name;
    }
  }
  // With every effect off it is the nominal plant, to the bit.
  const model::Plant unchanged = model::with_effects(plant, {});
  EXPECT_EQ(&unchanged.maps(), &plant.maps());
  const model::PlantState x{0.02, 0.01, 3e4};
  EXPECT_EQ(unchanged.derivative_at_valve(x, 0.3).p_rel, plant.derivative_at_valve(x, 0.3).p_rel);
}

/// Fills at v = 1 for `fill` s, then holds the valve closed; returns the pressure at the end of the fill and 2 s later.
std::pair<double, double> fill_and_hold(const model::Plant& plant, const model::Effects& effects, double fill) {
  const model::RigPhysics physics(plant, effects, model::Relief{});
  model::RigPhysicsState x = physics.at(plant.rest_state(2e4));
  for (int k = 0; k < static_cast<int>(fill / 1e-3); ++k) x = physics.advance(x, 1.0, 1e-3, 2);
  const double after_fill = x.plant.p_rel;
  for (int k = 0; k < 2000; ++k) x = physics.advance(x, 0.0, 1e-3, 2);
  return {after_fill, x.plant.p_rel};
}

TEST(RigPhysics, HeatTransferRelaxesThePressureAfterAFastFill) {
  const model::Plant plant = test::pta200();
  const auto [polytropic_end, polytropic_later] = fill_and_hold(plant, {}, 0.15);
  model::Effects heat;
  heat.heat_time_constant = 0.5;
  const auto [heat_end, heat_later] = fill_and_hold(plant, heat, 0.15);
  // Without heat transfer the pressure only follows the settling mass; with it the gas cools to the wall.
  const double settling = std::abs(polytropic_later - polytropic_end);
  EXPECT_LT(settling, 500.0);
  EXPECT_LT(heat_later, heat_end - 1000.0 - 3.0 * settling) << heat_end << " -> " << heat_later;
}

TEST(RigPhysics, LeakDrainsAClosedChamber) {
  const model::Plant plant = test::pta200();
  model::Effects leak;
  leak.leak_conductance = 5e-10;
  const auto [end, later] = fill_and_hold(plant, leak, 0.1);
  EXPECT_LT(later, end - 2000.0);
}

TEST(RigPhysics, DeadBandPassesNoAirForSmallSpoolPositions) {
  const model::Plant plant = test::pta200();
  model::Effects band;
  band.valve_dead_band = 0.1;
  const model::RigPhysics physics(plant, band, model::Relief{});
  const model::PlantState x{0.02, 0.0, 3e4};
  EXPECT_EQ(physics.valve_mass_flow(x, 0.09), 0.0);
  EXPECT_EQ(physics.valve_mass_flow(x, -0.09), 0.0);
  EXPECT_GT(physics.valve_mass_flow(x, 0.2), 0.0);
  EXPECT_NEAR(physics.valve_mass_flow(x, 1.0), plant.valve_mass_flow(x, 1.0), 1e-15);
}

/// The plant with 40 N of Coulomb friction, at rest at 2e4 Pa.
struct Sticky {
  model::Plant plant = test::pta200();
  model::Effects effects = [] {
    model::Effects e;
    e.friction.coulomb = 40.0; // N
    return e;
  }();
  model::RigPhysics physics{plant, effects, model::Relief{}};
  model::RigPhysicsState x = physics.at(plant.rest_state(2e4));
  void hold(double valve, int periods) {
    for (int k = 0; k < periods; ++k) x = physics.advance(x, valve, 1e-3, 1);
  }
};

TEST(RigPhysics, FrictionHoldsAMassAtRestUntilThePullExceedsTheBreakaway) {
  Sticky rig;
  const double rest = rig.x.plant.z;
  rig.hold(0.02, 10); // about 90 Pa more: 5 N of the PTA's force, within the 40 N
  rig.hold(0.0, 100);
  EXPECT_EQ(rig.x.plant.z, rest);
  EXPECT_EQ(rig.x.plant.z_dot, 0.0);
  rig.hold(0.2, 100); // thousands of Pa more: it breaks away
  EXPECT_GT(std::abs(rig.x.plant.z - rest), 1e-4);
}

TEST(RigPhysics, ASlidingMassComesToRestAndSticksThere) {
  Sticky rig;
  rig.x.plant.z_dot = 2e-3; // m/s; 40 N on 10 kg stop it within 5 ms
  rig.hold(0.0, 20);
  EXPECT_EQ(rig.x.plant.z_dot, 0.0);
  const double stopped = rig.x.plant.z;
  rig.hold(0.0, 500);
  EXPECT_EQ(rig.x.plant.z, stopped);
  EXPECT_EQ(rig.x.plant.z_dot, 0.0);
}

TEST(PlayStep, TheReadingStaysWhileTheTargetIsWithinHalfThePlayElseIsDraggedAlong) {
  double reading = 0.0;
  std::vector<double> readings;
  for (double target : {0.0, 1.0, 2.0, 3.0, 2.5, 2.0, 1.5, 1.0})
    readings.push_back(reading = model::play_step(reading, target, 1.0));
  EXPECT_EQ(readings, (std::vector<double>{0.0, 0.5, 1.5, 2.5, 2.5, 2.5, 2.0, 1.5}));
  EXPECT_EQ(model::play_step(0.25, 1.0 / 3.0, 0.0), 1.0 / 3.0); // no play: the target
}

TEST(RigPhysics, ReliefValveVentsAboveItsPressure) {
  const model::Plant plant = test::pta200();
  const model::RigPhysics physics(plant, {}, model::Relief{5e4, 2e-8});
  EXPECT_EQ(physics.loss_mass_flow({0.03, 0.0, 4.9e4}), 0.0);
  EXPECT_LT(physics.loss_mass_flow({0.03, 0.0, 5.1e4}), 0.0);
}

protocol::CanFrame valve_frame(double v, int counter) {
  protocol::ValveCommand command;
  command.spool_position = v;
  command.valve_counter = counter;
  protocol::CanFrame frame;
  EXPECT_TRUE(protocol::encode(command, frame));
  return frame;
}

TEST(Rig, WatchdogClosesTheValveWhenCommandsStop) {
  const model::Plant plant = test::pta200();
  const Rig rig(plant, RigSettings{});
  RigState state = rig.start(2e4);
  ASSERT_TRUE(rig.receive(state, valve_frame(0.5, 0)));
  int steps_open = 0;
  for (int k = 0; k < 100; ++k) {
    (void)rig.step(state);
    if (state.applied_valve > 0.4) ++steps_open;
  }
  EXPECT_TRUE(state.watchdog_tripped);
  EXPECT_EQ(state.applied_valve, 0.0);
  EXPECT_LE(steps_open, 51) << "closed within 50 ms (+1 period)";
  EXPECT_GE(steps_open, 49);
  protocol::Sensor reading;
  ASSERT_EQ(protocol::decode(rig.step(state).frames[0], reading), protocol::DecodeStatus::ok);
  EXPECT_EQ(reading.valve_watchdog, 1.0);
}

TEST(Rig, BadFramesAreCountedByReason) {
  const model::Plant plant = test::pta200();
  const Rig rig(plant, RigSettings{});
  RigState state = rig.start(2e4);
  // Through an in-process transport, as the lockstep runs deliver them.
  auto sender = protocol::open_transport("inproc:rig-test");
  auto receiver = protocol::open_transport("inproc:rig-test");
  protocol::CanFrame unknown{0x555, 8, false, {}};
  protocol::CanFrame short_valve = valve_frame(0.1, 0);
  short_valve.dlc = 3;
  protocol::CanFrame out_of_range = valve_frame(0.1, 0);
  out_of_range.data[0] = 0x00;
  out_of_range.data[1] = 0x80;
  protocol::CanFrame test_frame{0x7E1, 8, false, {7, 1}};
  protocol::CanFrame fake_sensor; // the rig's own id from someone else
  ASSERT_TRUE(protocol::encode(protocol::Sensor{}, fake_sensor));
  for (const auto& frame :
       {unknown, short_valve, out_of_range, test_frame, fake_sensor, valve_frame(0.1, 1), valve_frame(0.1, 5)})
    ASSERT_TRUE(sender->send(frame));
  while (const auto frame = receiver->receive(std::chrono::milliseconds(10))) (void)rig.receive(state, *frame);
  const auto count = [&](BadFrame why) { return state.bad_frames[static_cast<size_t>(why)]; };
  EXPECT_EQ(count(BadFrame::unknown_id), 1u);
  EXPECT_EQ(count(BadFrame::wrong_length), 1u);
  EXPECT_EQ(count(BadFrame::out_of_range), 1u);
  EXPECT_EQ(count(BadFrame::test_frame_refused), 1u);
  EXPECT_EQ(count(BadFrame::counter_jump), 1u);
  EXPECT_EQ(count(BadFrame::own_id_from_another_sender), 1u);
  EXPECT_EQ(state.valve_commands, 2u) << "the good commands still act";
}

TEST(Rig, TestModeAcceptsInjectionsAndResets) {
  const model::Plant plant = test::pta200();
  RigSettings settings;
  settings.test_mode = true;
  const Rig rig(plant, settings);
  RigState state = rig.start(2e4);
  protocol::TestInject inject;
  inject.inject_kind = static_cast<double>(emulator::InjectKind::leak_conductance);
  inject.inject_enable = 1;
  inject.inject_parameter = 1e-9;
  protocol::CanFrame frame;
  ASSERT_TRUE(protocol::encode(inject, frame));
  ASSERT_TRUE(rig.receive(state, frame));
  EXPECT_FLOAT_EQ(static_cast<float>(state.conditions.effects.leak_conductance), 1e-9F);
  for (int k = 0; k < 200; ++k) (void)rig.step(state);
  EXPECT_LT(state.physics.plant.p_rel, 2e4 - 100.0) << "the leak drains the chamber";
  protocol::TestControl reset;
  reset.test_command = static_cast<double>(protocol::TestCommand::reset);
  reset.test_argument = 30000;
  ASSERT_TRUE(protocol::encode(reset, frame));
  ASSERT_TRUE(rig.receive(state, frame));
  EXPECT_EQ(state.time, 0.0);
  EXPECT_EQ(state.physics.plant.p_rel, 30000.0);
  EXPECT_EQ(state.conditions.effects.leak_conductance, 0.0) << "a reset restores the start conditions";
}

TEST(Rig, SensorDelayOffsetAndNoiseShapeTheReading) {
  const model::Plant plant = test::pta200();
  RigSettings settings;
  settings.conditions.sensor.delay_periods = 5;
  settings.conditions.sensor.pressure_offset = 250.0;
  const Rig rig(plant, settings);
  RigState state = rig.start(2e4);
  std::vector<model::PlantState> truth;
  std::vector<protocol::Sensor> readings;
  for (int k = 0; k < 100; ++k) {
    if (k % 40 == 0) (void)rig.receive(state, valve_frame(k < 40 ? 0.8 : -0.8, k / 40));
    const auto out = rig.step(state);
    truth.push_back(state.physics.plant);
    protocol::Sensor reading;
    ASSERT_EQ(protocol::decode(out.frames[0], reading), protocol::DecodeStatus::ok);
    readings.push_back(reading);
  }
  for (size_t k = 5; k < truth.size(); ++k) {
    EXPECT_NEAR(readings[k].position, truth[k - 5].z, 0.5e-6);
    EXPECT_NEAR(readings[k].pressure, truth[k - 5].p_rel + 250.0, 0.5);
  }
}

TEST(Rig, PositionBacklashHoldsTheReadingHalfItsPlayBehindAMovingTravel) {
  const model::Plant plant = test::pta200();
  RigSettings settings;
  settings.conditions.sensor.position_backlash = 30e-6; // m
  const Rig rig(plant, settings);
  RigState state = rig.start(2e4);
  std::vector<double> truth, readings; // m
  for (int k = 0; k < 200; ++k) {
    if (k % 100 == 0) (void)rig.receive(state, valve_frame(k < 100 ? 0.8 : -0.8, k / 100));
    const auto out = rig.step(state);
    protocol::Sensor reading;
    ASSERT_EQ(protocol::decode(out.frames[0], reading), protocol::DecodeStatus::ok);
    truth.push_back(state.physics.plant.z);
    readings.push_back(reading.position);
  }
  // The travel turns once: the reading's turn is half the play short of it, and never farther from it than that.
  const auto turn = [](const std::vector<double>& z) {
    return *std::max_element(z.begin(), z.end(),
                             [&](double a, double b) { return std::abs(a - z[0]) < std::abs(b - z[0]); });
  };
  EXPECT_NEAR(std::abs(turn(truth) - turn(readings)), 15e-6, 0.5e-6);
  for (size_t k = 0; k < truth.size(); ++k) EXPECT_LE(std::abs(readings[k] - truth[k]), 15.5e-6) << k;
}

// One vocabulary: an injection's name in a scenario is its declaration's name, and the name a CAN tool shows for its
// TestInject kind (pta.dbc); every kind pta.dbc names sets a declared condition.
TEST(Conditions, EveryInjectKindOfTheDbcSetsTheConditionOfItsName) {
  for (const protocol::ValueName& v : protocol::inject_kind_values) {
    if (v.raw == 0) continue;
    const emulator::Condition* c = emulator::injection_named(v.name);
    ASSERT_NE(c, nullptr) << v.name << " of pta.dbc is no declared condition";
    EXPECT_EQ(static_cast<std::int64_t>(c->kind), v.raw) << v.name;
  }
  for (const emulator::Condition& c : emulator::conditions())
    if (c.kind != emulator::InjectKind::none) {
      EXPECT_EQ(emulator::injection_named(c.inject_name), &c) << c.inject_name;
    }
}

// bench/run-rt sets the loop beside cyclictest by these: the quantiles to the microsecond and the wake-ups later
// than a period.
TEST(LatencyHistogram, QuantilesAndLateTicksCountWhatWasRecorded) {
  emulator::LatencyHistogram latency;
  for (int k = 0; k < 998; ++k) latency.record(20e-6);
  latency.record(1.5e-3);
  latency.record(0.5); // beyond the last bin: counted there, and as the max
  EXPECT_DOUBLE_EQ(latency.quantile(0.5), 21e-6);
  EXPECT_DOUBLE_EQ(latency.quantile(0.999), 1.501e-3);
  EXPECT_EQ(latency.later_than(1e-3), 2u);
  EXPECT_EQ(latency.later_than(2e-3), 1u);
  EXPECT_EQ(latency.later_than(25e-6), 2u);
  EXPECT_DOUBLE_EQ(latency.max(), 0.5);
}

} // namespace
} // namespace pta
