// The paper's controller (section 5) with anti-windup and safety, in closed loop with the plant model in-process.

#include "controller/feasibility.hpp"
#include "controller/node.hpp"
#include "model/file/plant_file.hpp"
#include "model/maps/polynomial_map.hpp"
#include "protocol/transport.hpp"
#include "tests/unit/controller_support.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace pta {
namespace {

using controller::AntiWindupMode;
using controller::Controller;
using controller::ControllerSettings;
using controller::ControllerState;
using test::ClosedLoopSample;

/// pta200 with its spring k1 scaled by `factor`.
model::Plant pta200_with_spring(double factor) {
  const std::string yaml = test::replaced(test::source_text("scenarios/plants/pta200.yaml"), "stiffness: 40000",
                                          "stiffness: " + std::to_string(40000 * factor));
  return file::parse_plant(yaml, "pta200-spring");
}

std::vector<ClosedLoopSample> fig7_run(const model::Plant& truth, const model::Plant& model,
                                       const ControllerSettings& settings) {
  const Controller controller(model, settings);
  const model::PlantState start = truth.rest_state(test::rest_at(model, 0.018).p_rel);
  return test::simulate_closed_loop(truth, controller, test::paper_fig7_plan(), start, test::paper_fig7_duration);
}

TEST(Controller, FlatInverseUndoesFlatCoordinatesOverTheOperatingRange) {
  const model::Plant plant = test::pta200();
  for (double z = 0.014; z <= 0.048; z += 0.002)
    for (double p = 2e4; p <= 7.5e4; p += 5e3)
      for (double z_dot : {-0.02, 0.0, 0.03}) {
        const model::PlantState x{z, z_dot, p};
        const std::array<double, 3> phi = plant.flat_coordinates(x);
        const controller::FeedforwardPoint inverse =
            controller::feedforward(plant, controller::Reference{phi[0], phi[1], phi[2], 0.0});
        ASSERT_EQ(inverse.status, controller::InverseStatus::ok);
        EXPECT_EQ(inverse.x_d.z, z);
        EXPECT_EQ(inverse.x_d.z_dot, z_dot);
        EXPECT_NEAR(inverse.x_d.p_rel, p, 1e-6 * p) << "z " << z << " z_dot " << z_dot;
      }
}

TEST(Controller, FeedforwardAloneTracksTheSlowMovesOfTheExactPlantWithinTwentyMicrons) {
  const model::Plant plant = test::pta200();
  ControllerSettings feedforward_only;
  feedforward_only.gains = {0.0, 0.0};
  const auto trace = fig7_run(plant, plant, feedforward_only);
  EXPECT_LT(test::max_tracking_error(trace, 0.5, 3.5), 20e-6);
  EXPECT_LT(test::max_tracking_error(trace, 3.5, 6.5), 20e-6);
  for (const auto& s : trace) EXPECT_EQ(s.control.u_fb, 0.0);
}

TEST(Controller, ValveInversionRoundTripsWhereTheConductanceIsInvertible) {
  const model::Plant plant = test::pta200();
  for (double p = 1e4; p <= 8e4; p += 7e3)
    for (double v = -1.0; v <= 1.0; v += 0.01) {
      const model::PlantState x{0.02, 0.0, p};
      const double mass_flow = plant.valve_mass_flow(x, v);
      const controller::ValveCommand command = controller::invert_valve(plant, x, mass_flow);
      EXPECT_NEAR(command.v, v, 1e-9) << "p " << p;
      EXPECT_FALSE(command.saturated);
    }
}

TEST(Controller, ValveInversionAnswersTheDeadBandEdge) {
  const model::Plant nominal = test::pta200();
  const model::Valve banded{model::ConductanceTable({-1.0, -0.1, 0.1, 1.0}, {-1.5e-8, 0.0, 0.0, 1.5e-8}),
                            nominal.valve().flow_function, nominal.valve().supply_pressure};
  const model::Plant plant(
      std::make_shared<model::PolynomialMaps>(dynamic_cast<const model::PolynomialMaps&>(nominal.maps())),
      nominal.load(), nominal.gas(), banded);
  const model::PlantState x{0.02, 0.0, 3e4};
  EXPECT_EQ(controller::invert_valve(plant, x, 0.0).v, 0.0);
  EXPECT_NEAR(controller::invert_valve(plant, x, 1e-12).v, 0.1, 1e-6);
  EXPECT_NEAR(controller::invert_valve(plant, x, -1e-12).v, -0.1, 1e-6);
  for (double v : {-0.9, -0.5, -0.2, 0.2, 0.5, 0.9})
    EXPECT_NEAR(controller::invert_valve(plant, x, plant.valve_mass_flow(x, v)).v, v, 1e-9);
}

TEST(Controller, SaturationIsFlaggedExactlyWhenTheFlowLeavesTheValveLimits) {
  const model::Plant plant = test::pta200();
  for (double p = 1e4; p <= 8e4; p += 1e4) {
    const model::PlantState x{0.02, 0.0, p};
    const double u_max = plant.valve_mass_flow(x, 1.0), u_min = plant.valve_mass_flow(x, -1.0);
    for (double u = 2.0 * u_min; u <= 2.0 * u_max; u += (u_max - u_min) / 97.0) {
      const controller::ValveCommand command = controller::invert_valve(plant, x, u);
      EXPECT_EQ(command.saturated, u > u_max || u < u_min) << "u " << u;
      EXPECT_DOUBLE_EQ(command.cut, u - std::clamp(u, u_min, u_max));
      EXPECT_DOUBLE_EQ(command.u_max, u_max);
      EXPECT_DOUBLE_EQ(command.u_min, u_min);
    }
    for (double edge : {u_min, u_max}) EXPECT_FALSE(controller::invert_valve(plant, x, edge).saturated);
  }
}

TEST(Controller, FeasibilityWarningFiresForTheFastMovesAndNotTheSlowOnes) {
  const model::Plant plant = test::pta200();
  const controller::MotionPlan plan = test::paper_fig7_plan();
  for (size_t k = 0; k < plan.moves().size(); ++k) {
    const controller::Move& move = plan.moves()[k];
    const controller::Feasibility f =
        controller::assess_move(plant, plan.start_position(k), move.target, move.duration, 0.8);
    EXPECT_EQ(f.warning, move.duration < 1.0) << "move " << k + 1;
    // The shortest T fits the rule and a slightly shorter one does not.
    EXPECT_FALSE(controller::assess_move(plant, plan.start_position(k), move.target, f.shortest_duration, 0.8).warning);
    EXPECT_TRUE(
        controller::assess_move(plant, plan.start_position(k), move.target, f.shortest_duration - 0.002, 0.8).warning);
    EXPECT_GT(f.shortest_duration, 0.5);
    EXPECT_LT(f.shortest_duration, 2.0);
  }
}

// The peak is refined from a coarse sampling of the move: it must be the top of a dense grid's (10,001 samples, whose
// own shortfall at a peak is about 1e-7 relative), never below it, for inflation and deflation moves of every size.
TEST(Controller, FeasibilityFindsThePeakFlowFractionOfADenseSampling) {
  const model::Plant plant = test::pta200();
  int moves = 0;
  for (const double from : {0.014, 0.018, 0.022, 0.026})
    for (const double to : {0.012, 0.016, 0.020, 0.024, 0.030})
      for (const double duration : {0.1, 0.5, 2.0}) {
        const controller::Feasibility f = controller::assess_move(plant, from, to, duration, 0.8);
        if (!f.reference_in_range) continue;
        ++moves;
        std::array<double, 2> dense{}; // inflow, outflow
        for (int k = 0; k <= 10000; ++k) {
          const controller::FeedforwardPoint ff =
              controller::feedforward(plant, controller::move_reference(from, to, duration, duration * k / 10000));
          if (ff.u_ff > 0.0) dense[0] = std::max(dense[0], ff.u_ff / plant.valve_mass_flow(ff.x_d, 1.0));
          if (ff.u_ff < 0.0) dense[1] = std::max(dense[1], ff.u_ff / plant.valve_mass_flow(ff.x_d, -1.0));
        }
        const std::string move =
            std::to_string(from) + " -> " + std::to_string(to) + " m in " + std::to_string(duration) + " s";
        // A move's peak in the other direction is zero but for rounding (up to 4e-15 with fused multiply-add).
        constexpr double rounding = 1e-12;
        EXPECT_GE(f.peak_inflow_fraction, dense[0] * (1.0 - 1e-9) - rounding) << move;
        EXPECT_LE(f.peak_inflow_fraction, dense[0] * (1.0 + 1e-6) + rounding) << move;
        EXPECT_GE(f.peak_outflow_fraction, dense[1] * (1.0 - 1e-9) - rounding) << move;
        EXPECT_LE(f.peak_outflow_fraction, dense[1] * (1.0 + 1e-6) + rounding) << move;
      }
  EXPECT_GT(moves, 15);
}

TEST(Controller, TheShortestFeasibleDurationIsFoundToAMillisecondForMovesOfEverySize) {
  const model::Plant plant = test::pta200();
  int cases = 0;
  for (const double from : {0.014, 0.018, 0.030})
    for (const double to : {0.016, 0.026, 0.040})
      for (const double duration : {0.2, 1.0, 4.0})
        for (const double threshold : {0.5, 0.8}) {
          if (from == to) continue;
          const controller::Feasibility f = controller::assess_move(plant, from, to, duration, threshold);
          if (!f.reference_in_range) continue;
          ++cases;
          const auto warns = [&](double t) { return controller::assess_move(plant, from, to, t, threshold).warning; };
          EXPECT_FALSE(warns(f.shortest_duration)) << from << " -> " << to << " in " << duration << " s";
          EXPECT_TRUE(warns(f.shortest_duration - 1e-3)) << from << " -> " << to << " in " << duration << " s";
        }
  EXPECT_GT(cases, 10);
}

TEST(Controller, FeasibilityReportsNoDurationForATargetOutsideTheMaps) {
  const controller::Feasibility f = controller::assess_move(test::pta200(), 0.018, 0.060, 2.0, 0.8);
  EXPECT_TRUE(f.warning);
  EXPECT_FALSE(f.reference_in_range);
  EXPECT_TRUE(std::isnan(f.shortest_duration));
}

TEST(Controller, FeasibilityReportsTheFlowTheControllerWillCommand) {
  // 18 -> 14 mm in 2 s leaves the maps' pressure range below: the controller commands no feedforward there, so its
  // flow counts as none, not as u_ff at the clamped pressure (117 % of the valve's flow); the warning stands for the
  // range.
  const controller::Feasibility f = controller::assess_move(test::pta200(), 0.018, 0.014, 2.0, 0.8);
  EXPECT_FALSE(f.reference_in_range);
  EXPECT_TRUE(f.warning);
  EXPECT_LT(f.peak_fraction(), 0.1);
}

TEST(Controller, FeedbackRemovesTheSteadyErrorOfASofterSpringAndTheIntegratorHoldsThePressureOffset) {
  const model::Plant model = test::pta200();
  const model::Plant soft = pta200_with_spring(0.9);
  const auto trace = fig7_run(soft, model, ControllerSettings{});
  for (const double move_end : {2.5, 5.5}) {
    EXPECT_LT(test::max_tracking_error(trace, move_end + 0.9, move_end + 1.0), 20e-6) << "after " << move_end;
    // The softer spring needs less pressure than the model predicts (the paper's observation); the integrator
    // carries exactly that offset.
    const ClosedLoopSample& rest = trace[static_cast<size_t>(std::lround((move_end + 1.0) / 1e-3))];
    const double target = rest.control.reference.y;
    const double needed = controller::solve_pressure(
                              soft, target, soft.load().stiffness * target - soft.load().mass * model::standard_gravity)
                              .p_rel;
    const double offset = rest.control.pressure_reference - rest.control.x3_d;
    EXPECT_LT(offset, 0.0);
    EXPECT_NEAR(offset, needed - rest.control.x3_d, 0.02 * std::abs(needed - rest.control.x3_d));
  }
}

double move4_overshoot(const std::vector<ClosedLoopSample>& trace) {
  return test::overshoot(trace, 0.018, -1.0, 8.5, test::paper_fig7_duration);
}

double max_integral(const std::vector<ClosedLoopSample>& trace) {
  double worst = 0.0;
  for (const auto& s : trace) worst = std::max(worst, std::abs(s.control.integral));
  return worst;
}

TEST(Controller, AntiWindupHalvesTheOvershootOfTheSaturatedDeflation) {
  const model::Plant plant = test::pta200();
  ControllerSettings baseline;
  const auto windup = fig7_run(plant, plant, baseline);
  const double overshoot_without = move4_overshoot(windup);
  EXPECT_GT(overshoot_without, 0.5e-3) << "the paper's baseline overshoots after move 4";
  bool saturated = false;
  for (const auto& s : windup) saturated |= s.t > 8.5 && s.t < 9.0 && s.control.valve.saturated;
  EXPECT_TRUE(saturated);
  const double bound = baseline.limits.integrator_pressure_limit / baseline.gains.integral;
  EXPECT_LE(max_integral(windup), bound);
  for (const AntiWindupMode mode : {AntiWindupMode::conditional, AntiWindupMode::back_calculation}) {
    ControllerSettings settings;
    settings.anti_windup.mode = mode;
    const auto trace = fig7_run(plant, plant, settings);
    EXPECT_LT(move4_overshoot(trace), 0.5 * overshoot_without) << "mode " << static_cast<int>(mode);
    EXPECT_LE(max_integral(trace), bound);
    for (const auto& s : trace) ASSERT_TRUE(std::isfinite(s.control.integral));
  }
}

TEST(Controller, NonFiniteOrImplausibleSamplesNeverGiveANonFiniteOrOutOfRangeCommand) {
  const model::Plant plant = test::pta200();
  const controller::MotionPlan plan = test::paper_fig7_plan();
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> bad = {nan, inf, -inf, 1e300, -1e300, 0.0, 0.02, 3e4, -2e5, 5e6};
  for (const AntiWindupMode mode :
       {AntiWindupMode::none, AntiWindupMode::conditional, AntiWindupMode::back_calculation}) {
    ControllerSettings settings;
    settings.anti_windup.mode = mode;
    const Controller controller(plant, settings);
    ControllerState state;
    std::mt19937 random(7);
    double t = 0.0;
    for (int k = 0; k < 20000; ++k, t += 1e-3) {
      const double z = bad[random() % bad.size()], p = bad[random() % bad.size()];
      const controller::ControllerOutput out =
          controller.step(state, t, plan, {z, p, random() % 4 != 0}, random() % 50 == 0);
      ASSERT_TRUE(std::isfinite(out.valve.v)) << "z " << z << " p " << p;
      ASSERT_GE(out.valve.v, -1.0);
      ASSERT_LE(out.valve.v, 1.0);
      ASSERT_TRUE(std::isfinite(state.integral));
    }
    EXPECT_GT(state.rejected_samples, 0u);
  }
}

TEST(Controller, TheFeedforwardKeptForARepeatedReferenceIsTheOneComputedAfresh) {
  const model::Plant plant = test::pta200();
  const Controller controller(plant, ControllerSettings{});
  ControllerState kept, fresh;
  const controller::MotionPlan plan = test::paper_fig7_plan();
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  int repeated = 0;
  for (int k = 0; k < 10000; ++k) {
    const double t = 1e-3 * k;
    const controller::Reference reference = plan.at(t);
    repeated += kept.feedforward_now.valid && reference == kept.feedforward_now.reference;
    const controller::SensorSample sample{reference.y + 1e-5 * noise(random), 3e4 + 100 * noise(random), true};
    fresh.feedforward_now.valid = false; // computes the feedforward at every step
    const auto a = controller.step(kept, t, plan, sample, false);
    const auto b = controller.step(fresh, t, plan, sample, false);
    ASSERT_EQ(a.u_ff, b.u_ff) << "t " << t;
    ASSERT_EQ(a.x3_d, b.x3_d) << "t " << t;
    ASSERT_EQ(a.valve.v, b.valve.v) << "t " << t;
  }
  EXPECT_GT(repeated, 3000) << "the rests between the moves repeat their reference";
}

TEST(Controller, SilentSensorLeadsToTheTimeoutValveAfterTheTimeout) {
  const model::Plant plant = test::pta200();
  ControllerSettings settings;
  settings.limits.timeout_valve = -0.25;
  const Controller controller(plant, settings);
  ControllerState state;
  const controller::MotionPlan hold(0.026); // m
  (void)controller.step(state, 0.0, hold, {0.018, 2e4, true}, false);
  const auto nan = std::numeric_limits<double>::quiet_NaN();
  const auto early = controller.step(state, 0.019, hold, {nan, nan, false}, false);
  EXPECT_FALSE(has(early.safety, controller::SafetyAction::sensor_timeout));
  EXPECT_GT(early.valve.v, 0.0) << "still driving from the last good sample";
  const auto late = controller.step(state, 0.021, hold, {nan, nan, false}, false);
  EXPECT_TRUE(has(late.safety, controller::SafetyAction::sensor_timeout));
  EXPECT_EQ(late.valve.v, -0.25);
  const auto back = controller.step(state, 0.022, hold, {0.018, 2e4, true}, false);
  EXPECT_FALSE(has(back.safety, controller::SafetyAction::sensor_timeout));
}

TEST(Controller, EmergencyStopForcesTheEmergencyValveAndHoldsTheIntegrator) {
  const model::Plant plant = test::pta200();
  const Controller controller(plant, ControllerSettings{});
  ControllerState state;
  const controller::MotionPlan hold(0.026); // m
  (void)controller.step(state, 0.0, hold, {0.018, 2e4, true}, false);
  const double integral = controller.step(state, 0.001, hold, {0.018, 2e4, true}, false).integral;
  const auto stopped = controller.step(state, 0.002, hold, {0.018, 2e4, true}, true);
  EXPECT_TRUE(has(stopped.safety, controller::SafetyAction::emergency_stop));
  EXPECT_EQ(stopped.valve.v, -1.0);
  EXPECT_EQ(state.integral, integral);
}

TEST(Controller, PressureAndTravelLimitsForbidFillingBeyondThem) {
  const model::Plant plant = test::pta200();
  ControllerSettings settings;
  settings.limits.p_rel_max = 5e4;
  settings.limits.z_max = 0.03;
  const Controller controller(plant, settings);
  const controller::MotionPlan far_up(0.029); // m
  ControllerState over_pressure;
  const auto pressure = controller.step(over_pressure, 0.0, far_up, {0.025, 5.1e4, true}, false);
  ASSERT_GT(pressure.x3_d, 5.1e4) << "the reference asks for more pressure than the sample shows";
  EXPECT_TRUE(has(pressure.safety, controller::SafetyAction::pressure_limit));
  EXPECT_LE(pressure.valve.v, 0.0);
  ControllerState over_travel;
  const auto travel = controller.step(over_travel, 0.0, far_up, {0.031, 3e4, true}, false);
  EXPECT_TRUE(has(travel.safety, controller::SafetyAction::travel_limit));
  EXPECT_LE(travel.valve.v, 0.0);
  ControllerState inside;
  EXPECT_GT(controller.step(inside, 0.0, far_up, {0.025, 3e4, true}, false).valve.v, 0.0);
}

TEST(ControllerNode, ALockstepRunIsAnnouncedOnceAndThenWaitsSilently) {
  const Controller controller(test::pta200(), ControllerSettings{});
  const auto bus = protocol::open_transport("inproc:announce-test");
  const auto other = protocol::open_transport("inproc:announce-test");
  protocol::CanFrame start;
  protocol::TestControl control;
  control.test_command = static_cast<double>(protocol::TestCommand::lockstep_start);
  ASSERT_TRUE(protocol::encode(control, start));
  // Started before it announced itself: it must still announce once, or the emulator's lockstep never begins.
  controller::ControllerNode late(controller, *bus, true);
  late.handle(start);
  EXPECT_TRUE(late.should_announce());
  late.announce();
  EXPECT_FALSE(late.should_announce());
  // Announced, then started: its silences until the first sensor frame send nothing more.
  controller::ControllerNode early(controller, *bus, true);
  early.announce();
  EXPECT_TRUE(early.should_announce()); // not in lockstep: it keeps saying it is there
  early.handle(start);
  EXPECT_FALSE(early.should_announce());
  EXPECT_TRUE(other->receive(std::chrono::nanoseconds(0)).has_value()); // the announcements went out
  while (other->receive(std::chrono::nanoseconds(0))) {}
  // An emulator that joins now calls the roll with its heartbeat: the quiet node answers it, once per call.
  protocol::CanFrame roll_call;
  ASSERT_TRUE(protocol::encode(protocol::HeartbeatRig{}, roll_call));
  early.handle(roll_call);
  const auto answer = other->receive(std::chrono::nanoseconds(0));
  ASSERT_TRUE(answer.has_value());
  EXPECT_EQ(answer->id, protocol::Message<protocol::HeartbeatController>::spec.id);
  EXPECT_FALSE(other->receive(std::chrono::nanoseconds(0)).has_value());
  // Outside lockstep a rig's heartbeat (the real-time emulator sends one every 100 ms) asks for nothing.
  controller::ControllerNode free_running(controller, *bus, true);
  free_running.handle(roll_call);
  EXPECT_FALSE(other->receive(std::chrono::nanoseconds(0)).has_value());
}

TEST(ControllerNode, IgnoresAndCountsItsOwnIdsFromOthersAndTestFramesOutsideTestMode) {
  const model::Plant plant = test::pta200();
  const Controller controller(plant, ControllerSettings{});
  const auto bus = protocol::open_transport("inproc:sender-test");
  const auto other = protocol::open_transport("inproc:sender-test");
  controller::ControllerNode node(controller, *bus, false);
  // A fake valve command and a fake status frame: the controller's own ids from someone else.
  protocol::CanFrame fake_valve, fake_status, start;
  ASSERT_TRUE(protocol::encode(protocol::ValveCommand{}, fake_valve));
  ASSERT_TRUE(protocol::encode(protocol::ControllerStatusA{}, fake_status));
  node.handle(fake_valve);
  node.handle(fake_status);
  EXPECT_EQ(node.foreign_own_id_frames(), 2u);
  EXPECT_EQ(node.bad_frames(), 0u);
  // TestControl lockstep_start outside test mode: no lockstep (the sensor timeout stays on).
  protocol::TestControl control;
  control.test_command = static_cast<double>(protocol::TestCommand::lockstep_start);
  ASSERT_TRUE(protocol::encode(control, start));
  node.handle(start);
  EXPECT_FALSE(node.in_lockstep());
  EXPECT_EQ(node.test_frames_refused(), 1u);
  controller::ControllerNode in_test_mode(controller, *bus, true);
  in_test_mode.handle(start);
  EXPECT_TRUE(in_test_mode.in_lockstep());
  EXPECT_EQ(in_test_mode.test_frames_refused(), 0u);
}

TEST(ControllerNode, RefusesMovesOnTheWire) {
  const model::Plant plant = test::pta200();
  const Controller controller(plant, ControllerSettings{});
  const auto bus = protocol::open_transport("inproc:refusal-test");
  const auto harness = protocol::open_transport("inproc:refusal-test");
  controller::ControllerNode node(controller, *bus, true);
  protocol::Sensor sensor;
  sensor.position = 0.02;
  sensor.pressure = 30000;
  protocol::CanFrame frame;
  const auto step = [&] {
    sensor.sensor_counter = static_cast<double>((static_cast<int>(sensor.sensor_counter) + 1) % 256);
    ASSERT_TRUE(protocol::encode(sensor, frame));
    node.handle(frame);
  };
  const auto feedback = [&]() -> std::optional<protocol::MoveFeedback> {
    while (const auto got = harness->receive(std::chrono::nanoseconds(0))) {
      protocol::MoveFeedback f;
      if (protocol::decode(*got, f) == protocol::DecodeStatus::ok) return f;
    }
    return std::nullopt;
  };
  step();
  (void)feedback();
  // Inside limits.travel but where the model rests at no pressure of its maps: the feedforward would extrapolate.
  ASSERT_FALSE(controller.model().rest_pressure(0.005).has_value());
  protocol::MotionCommand outside_maps;
  outside_maps.target_position = 0.005;
  outside_maps.transition_time = 1.0;
  outside_maps.move_id = 7;
  ASSERT_TRUE(protocol::encode(outside_maps, frame));
  node.handle(frame);
  step();
  auto answer = feedback();
  ASSERT_TRUE(answer.has_value());
  EXPECT_EQ(answer->move_id_echo, 7.0);
  EXPECT_EQ(answer->move_accepted, 0.0);
  // A transition time of 0, below the DBC's range: refused on the wire too, not only counted.
  protocol::MotionCommand too_short = outside_maps;
  too_short.target_position = 0.025;
  too_short.transition_time = 0.001;
  too_short.move_id = 8;
  ASSERT_TRUE(protocol::encode(too_short, frame));
  frame.data[3] = frame.data[4] = frame.data[5] = 0; // TransitionTime raw 0
  node.handle(frame);
  step();
  answer = feedback();
  ASSERT_TRUE(answer.has_value());
  EXPECT_EQ(answer->move_id_echo, 8.0);
  EXPECT_EQ(answer->move_accepted, 0.0);
  EXPECT_EQ(node.bad_frames(), 1u);
}

} // namespace
} // namespace pta
