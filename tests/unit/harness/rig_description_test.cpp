// The rig a scenario asks for reaches both targets without loss: the in-process target runs describe_rig()'s
// description as it is, and pta-emulator reads rig_arguments() of it back bit for bit.

#include "emulator/command_line.hpp"
#include "harness/run/run.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <filesystem>
#include <fstream>

namespace pta::harness {
namespace {

/// What pta-emulator's own parser makes of `args` (after the program's name).
emulator::EmulatorCommandLine parsed(std::vector<std::string> args) {
  CLI::App app;
  const emulator::EmulatorOptions options(app);
  std::reverse(args.begin(), args.end()); // CLI11 takes a vector last argument first
  app.parse(args);
  return options.command_line();
}

void expect_bitwise_equal(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << emulator::exact_text(a) << " arrived as " << emulator::exact_text(b);
}

/// Every field that can differ, compared bit for bit (operator== would take -0 for 0).
void expect_same_rig(const emulator::RigDescription& sent, const emulator::RigDescription& arrived) {
  EXPECT_EQ(sent.plant_path, arrived.plant_path);
  expect_bitwise_equal(sent.initial_pressure, arrived.initial_pressure, "initial pressure");
  const emulator::RigSettings &a = sent.settings, &b = arrived.settings;
  expect_bitwise_equal(a.period, b.period, "period");
  expect_bitwise_equal(a.watchdog_timeout, b.watchdog_timeout, "watchdog");
  expect_bitwise_equal(a.relief.pressure, b.relief.pressure, "relief pressure");
  expect_bitwise_equal(a.relief.conductance, b.relief.conductance, "relief conductance");
  expect_bitwise_equal(a.conditions.sensor.position_noise, b.conditions.sensor.position_noise, "position noise");
  expect_bitwise_equal(a.conditions.sensor.pressure_noise, b.conditions.sensor.pressure_noise, "pressure noise");
  emulator::RigConditions ca = a.conditions, cb = b.conditions;
  for (const emulator::Condition& c : emulator::conditions())
    if (!c.name.empty()) expect_bitwise_equal(c.field(ca), c.field(cb), std::string(c.name));
  EXPECT_EQ(sent, arrived); // and everything else
}

/// A scenario file of the library, or one written here with values that short decimal text cannot carry.
Scenario scenario_with_awkward_values() {
  // A file of each test's own: ctest runs the tests of this file side by side.
  const std::string path = ::testing::TempDir() + "/awkward-rig-" +
                           ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(path)
      << "name: awkward\nplant: " << test::source_path("scenarios/plants/pta200.yaml")
      << "\ncontroller: " << test::source_path("scenarios/controllers/paper.yaml")
      << "\nno_checks: what the rig is given is all this test looks at\nduration: 1.0\ninitial_position: "
         "0.0213456789012345\n"
         "emulator:\n  position_noise: 1.5e-6\n  pressure_noise: 0.30000000000000004\n  seed: 123456789\n"
         "  effects: {leak_conductance: 2.0e-10, coulomb_friction: 3.3333333333333335, "
         "stiffness_error: -0.0, force_gain: 0.9999999999999999, valve_delay: 0.0035, "
         "stribeck_velocity: 1.2345678901234567e-3, drop_probability: 0.05}\n";
  return load_scenario(path);
}

TEST(RigDescription, EveryScenarioFieldThatReachesTheRigArrivesBitForBitAtBothTargets) {
  std::vector<Scenario> scenarios = {scenario_with_awkward_values()};
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("scenarios")))
    if (entry.path().extension() == ".yaml") scenarios.push_back(load_scenario(entry.path().string()));
  const model::Plant plant = test::pta200();
  for (const Scenario& s : scenarios) {
    SCOPED_TRACE(s.name);
    const emulator::RigDescription rig = describe_rig(s, plant);
    // The in-process target: the description itself, which holds every field of the scenario's.
    EXPECT_EQ(rig.plant_path, s.plant_path);
    EXPECT_EQ(rig.settings.seed, s.seed);
    expect_bitwise_equal(rig.settings.conditions.sensor.position_noise, s.position_noise, "position noise");
    expect_bitwise_equal(rig.settings.conditions.sensor.pressure_noise, s.pressure_noise, "pressure noise");
    emulator::RigConditions conditions = rig.settings.conditions;
    for (const auto& [name, value] : s.effects)
      expect_bitwise_equal(emulator::condition_named(name)->field(conditions), value, name);
    EXPECT_TRUE(rig.settings.test_mode);
    // The processes target: pta-emulator's parser of the arguments the harness starts it with.
    expect_same_rig(rig, parsed(emulator::rig_arguments(rig)).rig);
  }
}

TEST(RigDescription, AwkwardValuesAreNotLostOnTheWay) {
  // The values the runner used to lose (std::to_string wrote 2e-10 as 0.000000): here as the scenario gave them.
  const Scenario s = scenario_with_awkward_values();
  emulator::RigConditions arrived =
      parsed(emulator::rig_arguments(describe_rig(s, test::pta200()))).rig.settings.conditions;
  EXPECT_EQ(arrived.effects.leak_conductance, 2.0e-10);
  EXPECT_EQ(arrived.sensor.position_noise, 1.5e-6);
  EXPECT_TRUE(std::signbit(arrived.effects.stiffness_error));
}

TEST(RigDescription, EmulatorRefusesANumberItCannotReadExactly) {
  EXPECT_THROW(parsed({test::source_path("scenarios/plants/pta200.yaml"), "--position-noise", "1e-6x"}),
               CLI::ValidationError);
  EXPECT_THROW(parsed({test::source_path("scenarios/plants/pta200.yaml"), "--test-mode", "--effect", "leak=1"}),
               std::invalid_argument);
  EXPECT_THROW(parsed({test::source_path("scenarios/plants/pta200.yaml"), "--effect", "leak_conductance=1e-10"}),
               std::invalid_argument); // effects need --test-mode
}

} // namespace
} // namespace pta::harness
