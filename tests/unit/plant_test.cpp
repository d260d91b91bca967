// The plant of eqs (2), (7), (12): conservation laws, equilibrium, integrator order, flat coordinates.

#include "model/integrate.hpp"
#include "tests/unit/test_support.hpp"

#include <boost/numeric/odeint.hpp>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <type_traits>
#include <utility>

namespace pta::model {
namespace {

/// RK4 on the chamber pressure alone, with the motion z(t), z_dot(t) prescribed and the mass flow zero.
double closed_chamber_pressure(const Plant& plant, double p0, double duration, double h,
                               const std::function<std::array<double, 2>(double)>& motion,
                               const std::function<void(double t, double p)>& observe) {
  const auto rate = [&](double t, double p) {
    const auto [z, z_dot] = motion(t);
    return plant.derivative({z, z_dot, p}, 0.0).p_rel;
  };
  double p = p0;
  const auto steps = static_cast<long>(std::llround(duration / h));
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const double k1 = rate(t, p), k2 = rate(t + h / 2, p + h / 2 * k1), k3 = rate(t + h / 2, p + h / 2 * k2),
                 k4 = rate(t + h, p + h * k3);
    p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    observe(t + h, p);
  }
  return p;
}

// The inline limits are the valve's flows at v = 1 and v = -1, bit for bit, from vacuum to past the supply pressure
// (choked, subsonic and laminar inflow; outflow in every regime, and flows that turn round).
TEST(Plant, ValveFlowLimitsAreTheFlowsAtFullOpening) {
  const Plant plant = test::pta200();
  for (double p_rel = -0.9e5; p_rel <= 7e5; p_rel += 137.0) {
    const PlantState x{0.02, 0.0, p_rel};
    const Plant::FlowLimits limits = plant.valve_flow_limits(x);
    ASSERT_EQ(limits.inflow, plant.valve_mass_flow(x, 1.0)) << p_rel;
    ASSERT_EQ(limits.outflow, plant.valve_mass_flow(x, -1.0)) << p_rel;
  }
}

TEST(Plant, RigidClosedChamberKeepsPressure) {
  const Plant plant = test::pta200_geometry();
  const double p0 = 4.2e4;
  const double p = closed_chamber_pressure(
      plant, p0, 2.0, 1e-3,
      [](double) {
        return std::array{0.02, 0.0};
      },
      [](double, double) {});
  EXPECT_NEAR(p, p0, 1e-12 * p0);
}

TEST(Plant, CompressedClosedChamberKeepsPressureTimesVolumeToTheChi) {
  // The geometry map's volume depends on pressure (fabric strain), so this also checks the chi p V_p term of eq (7).
  const Plant plant = test::pta200_geometry();
  const double chi = plant.gas().polytropic_exponent, pa = plant.gas().ambient_pressure;
  const auto motion = [](double t) {
    const double w = 2.0 * std::numbers::pi * 1.5;
    return std::array{0.025 + 0.012 * std::sin(w * t), 0.012 * w * std::cos(w * t)};
  };
  const auto invariant = [&](double t, double p_rel) {
    const double volume = plant.maps().evaluate(motion(t)[0], p_rel).volume.value;
    return (p_rel + pa) * std::pow(volume, chi);
  };
  const double p0 = 4e4;
  const double start = invariant(0.0, p0);
  double worst = 0.0, p_min = p0, p_max = p0;
  closed_chamber_pressure(plant, p0, 1.0, 1e-5, motion, [&](double t, double p) {
    worst = std::max(worst, std::abs(invariant(t, p) / start - 1.0));
    p_min = std::min(p_min, p), p_max = std::max(p_max, p);
  });
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(p_max - p_min, 1e3) << "the motion should compress the gas noticeably";
}

TEST(Plant, IsothermalFillingAddsTheIntegratedMassFlow) {
  const Plant reference = test::pta200();
  Gas isothermal = reference.gas();
  isothermal.polytropic_exponent = 1.0;
  const Plant plant(std::shared_ptr<const ChamberMaps>(&reference.maps(), [](const ChamberMaps*) {}), reference.load(),
                    isothermal, reference.valve());
  const auto gas_mass = [&](const std::array<double, 4>& s) {
    const double volume = plant.maps().evaluate(s[0], s[2]).volume.value;
    return (s[2] + isothermal.ambient_pressure) * volume / (isothermal.gas_constant * isothermal.temperature);
  };
  const PlantState rest = plant.rest_state(2e4);
  std::array<double, 4> state{rest.z, rest.z_dot, rest.p_rel, 0.0};
  const double start_mass = gas_mass(state);
  double valve = 0.4;
  const auto system = [&](const std::array<double, 4>& s, std::array<double, 4>& ds, double) {
    const PlantState x{s[0], s[1], s[2]};
    const double mdot = plant.valve_mass_flow(x, valve);
    const PlantState d = plant.derivative(x, mdot);
    ds = {d.z, d.z_dot, d.p_rel, mdot};
  };
  namespace odeint = boost::numeric::odeint;
  auto stepper = odeint::make_controlled<odeint::runge_kutta_dopri5<std::array<double, 4>>>(1e-13, 1e-13);
  odeint::integrate_adaptive(stepper, system, state, 0.0, 0.3, 1e-5);
  valve = -0.2;
  odeint::integrate_adaptive(stepper, system, state, 0.3, 0.5, 1e-5);
  const double added = gas_mass(state) - start_mass;
  EXPECT_GT(std::abs(state[3]), 1e-4) << "some gas should have moved";
  EXPECT_NEAR(added, state[3], 1e-6 * std::abs(state[3]));
}

/// Polynomial maps of the given degrees: pseudo-random coefficients of the reference rig's order of magnitude, the
/// force crossing zero inside the test region so that the tension clamp is exercised.
std::shared_ptr<const ChamberMaps> polynomial_maps(std::array<int, 4> degrees, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto surface = [&](int degree_z, int degree_p, double offset, double size) {
    PolynomialSurface s{degree_z, degree_p, {}, {0.0, 0.07, 0.0, 1e5}};
    for (int i = 0; i <= degree_z; ++i)
      for (int j = 0; j <= degree_p; ++j)
        s.coefficients.push_back(size * unit(random) / (std::pow(0.05, i) * std::pow(5e4, j)));
    s.coefficients[0] += offset;
    return s;
  };
  return std::make_shared<PolynomialMaps>(surface(degrees[0], degrees[1], 0.0, 2e3),
                                          surface(degrees[2], degrees[3], 1e-3, 2e-4));
}

TEST(Plant, CompiledMapSamplersGiveTheMapsEvaluation) {
  const auto check = [](std::array<int, 4> degrees, bool compiled) {
    SCOPED_TRACE(testing::Message() << "degrees " << degrees[0] << degrees[1] << degrees[2] << degrees[3]);
    const Plant plant(polynomial_maps(degrees, 7), Load{}, Gas{}, test::pta200().valve());
    int clamped = 0, outside = 0;
    // Beyond the maps' range (z 0-70 mm, p 0-1 bar) too, where in_range must be false.
    for (double z = -0.005; z < 0.08; z += 0.01)
      for (double p = -5e3; p < 1.2e5; p += 1.7e4) {
        const ChamberSample general = plant.maps().evaluate(z, p);
        const ChamberSample fast = plant.visit_maps([&](const auto& sample) {
          const bool is_compiled = !std::is_same_v<std::decay_t<decltype(sample)>, InterfaceSampler>;
          EXPECT_EQ(is_compiled, compiled);
          return sample(z, p);
        });
        clamped += general.force.value == 0.0;
        outside += !general.volume.in_range;
        const auto expect_near = [](const MapSample& a, const MapSample& b, double value, double length) {
          EXPECT_NEAR(a.value, b.value, 1e-12 * value);
          EXPECT_NEAR(a.d_dz, b.d_dz, 1e-12 * value / length);
          EXPECT_NEAR(a.d_dp, b.d_dp, 1e-12 * value / 5e4);
          EXPECT_EQ(a.in_range, b.in_range);
        };
        expect_near(fast.force, general.force, 1e4, 0.05);
        expect_near(fast.volume, general.volume, 1e-2, 0.05);
      }
    EXPECT_GT(clamped, 0) << "some points should have the force clamped at zero";
    EXPECT_GT(outside, 0) << "some points should lie outside the maps' range";
  };
  [&]<size_t... k>(std::index_sequence<k...>) {
    (check(std::tuple_element_t<k, detail::CompiledSamplers>::degrees, true), ...);
  }
  (std::make_index_sequence<std::tuple_size_v<detail::CompiledSamplers>>{});
  check({2, 2, 1, 1}, false);
  check({6, 1, 2, 1}, false);
}

TEST(Plant, Rk4WithTheCompiledSamplerFollowsTheGeneralDerivative) {
  const Plant plant = test::pta200(); // the paper's degrees: Rk4::advance takes the compiled sampler
  PlantState fast = plant.rest_state(2e4), general = fast;
  for (int k = 0; k < 400; ++k) {
    const double valve = k < 200 ? 0.6 : -0.8; // fill, then vent
    fast = Rk4{2}.advance(plant, fast, valve, 1e-3);
    for (int step = 0; step < 2; ++step)
      general = rk4_step(general, 5e-4, [&](const PlantState& x) { return plant.derivative_at_valve(x, valve); });
  }
  EXPECT_GT(std::abs(fast.z - plant.rest_state(2e4).z), 1e-3) << "the chamber should have moved";
  EXPECT_NEAR(fast.z, general.z, 1e-12);
  EXPECT_NEAR(fast.z_dot, general.z_dot, 1e-10);
  EXPECT_NEAR(fast.p_rel, general.p_rel, 1e-6);
}

TEST(Plant, MassSettlesWhereForceBalancesSpringAndGravity) {
  const Plant plant = test::pta200();
  const double p = 4e4;
  // u = -f3/g3 holds the pressure, so only the mechanics move.
  const auto rate = [&](const PlantState& x) {
    const ControlAffine fg = plant.control_affine(x);
    return plant.derivative(x, -fg.f[2] / fg.g[2]);
  };
  PlantState x{0.02, 0.0, p};
  for (int k = 0; k < 20000; ++k) x = rk4_step(x, 2e-4, rate);
  const Load& load = plant.load();
  const double force = plant.maps().evaluate(x.z, p).force.value;
  EXPECT_NEAR(x.p_rel, p, 1e-6 * p);
  EXPECT_NEAR(force, load.stiffness * x.z - load.mass * standard_gravity, 1e-6 * force);
  EXPECT_NEAR(plant.rest_state(p).z, x.z, 1e-9);
  EXPECT_GT(std::abs(x.z - 0.02), 1e-3) << "the mass should have moved to settle";
}

TEST(Plant, Rk4ConvergesAtFourthOrderAgainstDormandPrince) {
  // Valve open then venting over 8 ms periods; RK4 with 2, 4, 8 sub-steps; error = max |z - z_ref| over all periods.
  const Plant plant = test::pta200();
  const PlantState start = plant.rest_state(2.5e4);
  const double period = 8e-3;
  const int periods = 50;
  const auto run = [&](const auto& integrator) {
    std::vector<PlantState> trajectory{start};
    for (int k = 0; k < periods; ++k)
      trajectory.push_back(integrator.advance(plant, trajectory.back(), k < periods / 2 ? 0.3 : -0.3, period));
    return trajectory;
  };
  const std::vector<PlantState> exact = run(DormandPrince{1e-14, 1e-14});
  double errors[3] = {0, 0, 0};
  for (int level = 0; level < 3; ++level) {
    const std::vector<PlantState> trajectory = run(Rk4{2 << level});
    for (size_t k = 0; k < exact.size(); ++k)
      errors[level] = std::max(errors[level], std::abs(trajectory[k].z - exact[k].z));
  }
  const std::string shown =
      std::to_string(errors[0]) + " " + std::to_string(errors[1]) + " " + std::to_string(errors[2]);
  EXPECT_NEAR(errors[0] / errors[1], 16.0, 3.0) << shown;
  EXPECT_NEAR(errors[1] / errors[2], 16.0, 3.0) << shown;
  EXPECT_GT(errors[2], 1e-12) << "the finest error must stay well above the reference's own";
}

TEST(Plant, RestPressureHoldsThePlantWhereItIsAsked) {
  const Plant plant = test::pta200();
  for (const double z : {0.018, 0.022, 0.026}) {
    const std::optional<double> p = plant.rest_pressure(z);
    ASSERT_TRUE(p) << z;
    EXPECT_NEAR(plant.rest_state(*p).z, z, 1e-9) << z;
    EXPECT_NEAR(plant.flat_coordinates({z, 0.0, *p})[2], 0.0, 1e-6) << z;
  }
  EXPECT_FALSE(plant.rest_pressure(0.3)) << "beyond the maps' pressure range";
}

TEST(Plant, FlatCoordinatesEqualOutputAndItsDerivatives) {
  // phi(x) of eq (15) is [y, y', y'']. y'' is checked against eq (2) written out here, m1 (z'' - g) + d1 z' + k1 z =
  // F(z, p), not against the plant's own f[1]: with eq (12a)'s printed -g, phi[2] is off by 2 g = 19.6 m/s^2.
  const Plant plant = test::pta200();
  const Load& load = plant.load();
  const auto eq2_acceleration = [&](const PlantState& x) {
    const double force = plant.maps().evaluate(x.z, x.p_rel).force.value;
    return (force - load.stiffness * x.z - load.damping * x.z_dot) / load.mass + 9.80665;
  };
  const PlantState rest = plant.rest_state(2e4);
  EXPECT_NEAR(plant.flat_coordinates(rest)[2], 0.0, 1e-9) << "at rest the mass does not accelerate";
  const double h = 1e-4;
  std::vector<PlantState> states{rest};
  const DormandPrince integrator{1e-13, 1e-13};
  for (int k = 0; k < 3000; ++k) states.push_back(integrator.advance(plant, states.back(), k < 1500 ? 0.5 : -0.5, h));
  double worst_velocity = 0.0, worst_acceleration = 0.0, worst_simulated = 0.0, largest_acceleration = 0.0;
  for (size_t k = 1; k + 1 < states.size(); ++k) {
    if (k == 1500) continue; // the valve switches here: y'' jumps
    const std::array<double, 3> phi = plant.flat_coordinates(states[k]);
    const double velocity = (states[k + 1].z - states[k - 1].z) / (2 * h);
    const double simulated = (states[k + 1].z_dot - states[k - 1].z_dot) / (2 * h);
    const double expected = eq2_acceleration(states[k]);
    EXPECT_EQ(phi[0], states[k].z);
    worst_velocity = std::max(worst_velocity, std::abs(phi[1] - velocity));
    worst_acceleration = std::max(worst_acceleration, std::abs(phi[2] - expected));
    worst_simulated = std::max(worst_simulated, std::abs(simulated - expected));
    largest_acceleration = std::max(largest_acceleration, std::abs(expected));
  }
  EXPECT_LT(worst_velocity, 1e-6);
  EXPECT_LT(worst_acceleration, 1e-9 * largest_acceleration + 1e-9) << "phi[2] is not eq (2)'s z''";
  EXPECT_LT(worst_simulated, 1e-3 * largest_acceleration + 1e-6) << "the simulation does not follow eq (2)";
  EXPECT_GT(largest_acceleration, 0.1) << "the run should accelerate the mass";
}

} // namespace
} // namespace pta::model
