// The controller file: the reference files load, and every rule refuses a bad value naming the field.

#include "controller/file/controller_file.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace pta {
namespace {

using file::FileError;

file::ControllerFile parse(const std::string& text) {
  return file::parse_controller(text, "edited.yaml", test::source_path("scenarios/controllers"));
}

std::string edited(const std::string& from, const std::string& to) {
  return test::replaced(test::source_text("scenarios/controllers/paper.yaml"), from, to);
}

void expect_refused(const std::string& text, const std::string& field, const std::string& rule) {
  try {
    (void)parse(text);
    ADD_FAILURE() << "accepted a file that breaks " << field << ": " << rule;
  } catch (const FileError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("edited.yaml: " + field + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(rule), std::string::npos) << message;
  }
}

TEST(ControllerFile, ReferenceFilesLoadWithTheirValues) {
  const file::ControllerFile paper = file::load_controller(test::source_path("scenarios/controllers/paper.yaml"));
  EXPECT_EQ(paper.settings.gains.pressure, 1e-6);
  EXPECT_EQ(paper.settings.gains.integral, 1e7);
  EXPECT_EQ(paper.settings.anti_windup.mode, controller::AntiWindupMode::none);
  EXPECT_EQ(paper.settings.limits.z_max, 0.065);
  EXPECT_EQ(paper.settings.limits.emergency_valve, -1.0);
  EXPECT_EQ(paper.model_path, test::source_path("scenarios/plants/pta200.yaml"));
  const file::ControllerFile fixed =
      file::load_controller(test::source_path("scenarios/controllers/paper-antiwindup.yaml"));
  EXPECT_EQ(fixed.settings.anti_windup.mode, controller::AntiWindupMode::back_calculation);
  EXPECT_EQ(fixed.settings.anti_windup.tracking_time, 0.05);
}

TEST(ControllerFile, MissingAndUnknownFieldsAreRefused) {
  expect_refused(edited("  integral: 1.0e7", "  # none"), "gains.integral", "missing");
  expect_refused(edited("  integral: 1.0e7", "  integral: 1.0e7\n  derivative: 1"), "gains.derivative",
                 "unknown field");
}

TEST(ControllerFile, NegativeGainIsRefused) {
  expect_refused(edited("pressure: 1.0e-6", "pressure: -1.0e-6"), "gains.pressure", "must not be negative");
}

TEST(ControllerFile, UnknownAntiWindupModeIsRefused) {
  expect_refused(edited("mode: none", "mode: clamp"), "anti_windup.mode", "none, conditional or back_calculation");
}

TEST(ControllerFile, BackCalculationNeedsATrackingTimeAndGains) {
  expect_refused(edited("mode: none", "mode: back_calculation"), "anti_windup.tracking_time", "missing");
  expect_refused(edited("mode: none", "mode: back_calculation\n  tracking_time: 0"), "anti_windup.tracking_time",
                 "must be positive");
  std::string no_integral = edited("mode: none", "mode: back_calculation\n  tracking_time: 0.05");
  no_integral.replace(no_integral.find("integral: 1.0e7"), 15, "integral: 0");
  expect_refused(no_integral, "anti_windup.mode", "needs positive gains");
}

TEST(ControllerFile, ControlPeriodOutsideItsRangeIsRefused) {
  expect_refused(edited("control_period: 0.001", "control_period: 0"), "control_period", "must lie in");
  expect_refused(edited("control_period: 0.001", "control_period: 1"), "control_period", "must lie in");
}

TEST(ControllerFile, TravelLimitsMustBeOrdered) {
  expect_refused(edited("travel: [0.005, 0.065]", "travel: [0.065, 0.005]"), "limits.travel", "min < max");
}

TEST(ControllerFile, SafeValvePositionsMustBeSpoolPositions) {
  expect_refused(edited("emergency_valve: -1", "emergency_valve: -2"), "limits.emergency_valve", "[-1, 1]");
  expect_refused(edited("timeout_valve: 0", "timeout_valve: 1.5"), "limits.timeout_valve", "[-1, 1]");
}

TEST(ControllerFile, SensorTimeoutShorterThanThePeriodIsRefused) {
  expect_refused(edited("sensor_timeout: 0.02", "sensor_timeout: 0.0005"), "limits.sensor_timeout",
                 "at least control_period");
}

TEST(ControllerFile, FeasibilityThresholdOutsideItsRangeIsRefused) {
  expect_refused(edited("feasibility_threshold: 0.8", "feasibility_threshold: 1.5"), "feasibility_threshold",
                 "must lie in");
}

TEST(ControllerFile, MissingModelFileIsRefused) {
  expect_refused(edited("model: ../plants/pta200.yaml", "model: ../plants/nope.yaml"), "model", "no plant file");
}

/// The paper's controller file with `compensate` set, its model pta200 with these effects, in the test's own folder.
file::ControllerFile compensating(const std::string& compensate, const std::string& effects) {
  // A folder per test: ctest runs the tests of this file at once.
  const std::filesystem::path folder =
      std::filesystem::path(::testing::TempDir()) / ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "plant.yaml") << test::source_text("scenarios/plants/pta200.yaml") << "effects:\n" << effects;
  const std::string text = test::replaced(edited("model: ../plants/pta200.yaml", "model: plant.yaml"),
                                          "limits:", "compensate: " + compensate + "\nlimits:");
  return file::parse_controller(text, "edited.yaml", folder.string());
}

TEST(ControllerFile, CompensateTakesTheNamedEffectsOfTheModelsPlantFile) {
  const std::string effects = "  mass_error: 0.25\n  leak_conductance: 3e-9\n  stribeck_friction: 12\n"
                              "  stribeck_velocity: 0.002\n  position_offset: 1e-4\n  spool_lag: 0.004\n"
                              "  position_sensor_backlash: 1e-5\n";
  const controller::Compensation none = compensating("[]", effects).settings.compensation;
  EXPECT_EQ(none.effects, model::Effects{});
  const file::ControllerFile named = compensating("[mass_error, stribeck_friction]", effects);
  EXPECT_EQ(named.settings.compensation.effects.mass_error, 0.25);
  EXPECT_EQ(named.settings.compensation.effects.friction, (model::Friction{0.0, 12.0, 0.002}));
  EXPECT_EQ(named.settings.compensation.effects.leak_conductance, 0.0);
  const file::ControllerFile all = compensating("all", effects);
  EXPECT_EQ(all.settings.compensation.effects.leak_conductance, 3e-9);
  EXPECT_EQ(all.settings.compensation.position_offset, 1e-4);
  EXPECT_EQ(all.settings.compensation.spool_lag, 0.004);
  ASSERT_EQ(all.warnings.size(), 1u);
  EXPECT_NE(all.warnings[0].find("compensate: all leaves position_sensor_backlash of "), std::string::npos)
      << all.warnings[0];
  // Without the field the controller is the paper's.
  EXPECT_EQ(parse(edited("", "")).settings.compensation.effects, model::Effects{});
}

// What controller_text writes reads back as the same settings, to the bit.
TEST(ControllerFile, ItsTextReadsBackAsTheSameSettings) {
  const std::string effects = "  mass_error: 0.1234567890123\n  leak_conductance: 3.3e-9\n";
  for (const std::string& anti_windup : {std::string("mode: none"), std::string("mode: conditional"),
                                         std::string("mode: back_calculation\n  tracking_time: 0.0321")}) {
    const file::ControllerFile from = compensating("all", effects);
    controller::ControllerSettings settings = from.settings;
    settings.anti_windup = parse(edited("mode: none", anti_windup)).settings.anti_windup;
    settings.gains.pressure = 1.0 / 3.0;
    const std::string text = file::controller_text(settings, "plant.yaml", {"mass_error", "leak_conductance"}, "x");
    const std::string folder = std::filesystem::path(from.model_path).parent_path().string();
    const file::ControllerFile back = file::parse_controller(text, "written.yaml", folder);
    EXPECT_EQ(back.settings, settings) << text;
    EXPECT_EQ(back.model_path, from.model_path);
  }
}

TEST(ControllerFile, CompensateRefusesWhatItCannotDo) {
  const auto refused = [](const std::string& compensate, const std::string& rule) {
    try {
      (void)compensating(compensate, "  mass_error: 0.25\n  position_sensor_backlash: 1e-5\n");
      ADD_FAILURE() << "accepted compensate: " << compensate;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("compensate: " + rule), std::string::npos) << e.what();
    }
  };
  refused("[position_sensor_backlash]", "position_sensor_backlash is an effect the controller cannot compensate");
  refused("[leak_conductance]", "leak_conductance: the model's plant file");
  refused("[frobnicate]", "frobnicate is no effect");
  refused("{mass_error: 1}", "must be a string or a list of strings");
}

} // namespace
} // namespace pta
