// The plant file: the reference rig loads; every broken rule stops with the file, the field and the rule.

#include "emulator/plant_effects.hpp"
#include "model/file/plant_file.hpp"
#include "model/maps/geometry_map.hpp"
#include "tests/unit/test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace pta::file {
namespace {

std::string reference_text() { return test::source_text("scenarios/plants/pta200.yaml"); }

std::string edited(const std::string& from, const std::string& to) {
  return test::replaced(reference_text(), from, to);
}

void expect_refused(const std::string& text, const std::string& field, const std::string& rule) {
  try {
    (void)parse_plant(text, "edited.yaml");
    ADD_FAILURE() << "accepted a file that breaks: " << field << ": " << rule;
  } catch (const FileError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("edited.yaml: ", 0), 0u) << message;
    EXPECT_NE(message.find(field + ": "), std::string::npos) << message;
    EXPECT_NE(message.find(rule), std::string::npos) << message;
  }
}

TEST(PlantFile, ReferenceRigLoadsWithItsFigures) {
  const model::Plant plant = test::pta200();
  EXPECT_EQ(plant.load().mass, 10.0);
  EXPECT_EQ(plant.load().stiffness, 40000.0);
  EXPECT_EQ(plant.valve().supply_pressure, 250000.0);
  EXPECT_EQ(plant.valve().conductance.max(), 1.5e-8);
  EXPECT_EQ(plant.maps().range().z_min, 0.012);
  const model::Plant geometry = test::pta200_geometry();
  EXPECT_NE(dynamic_cast<const model::GeometryMap*>(&geometry.maps()), nullptr);
}

// fit-maps writes the maps block the reader takes back to the same surfaces, bit for bit.
TEST(PlantFile, PolynomialMapsWrittenReadBackToTheSameSurfaces) {
  const model::Plant reference = test::pta200();
  const auto& maps = dynamic_cast<const model::PolynomialMaps&>(reference.maps());
  const std::string text = reference_text();
  const size_t from = text.find("maps:\n"), to = text.find("\nload:", from);
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos);
  const std::string written = polynomial_maps_text(maps.force(), maps.volume());
  const model::Plant read = parse_plant(text.substr(0, from) + written + text.substr(to + 1), "written.yaml");
  const auto& back = dynamic_cast<const model::PolynomialMaps&>(read.maps());
  for (const auto& [a, b] : {std::pair{&maps.force(), &back.force()}, std::pair{&maps.volume(), &back.volume()}}) {
    EXPECT_EQ(a->degree_z, b->degree_z);
    EXPECT_EQ(a->degree_p, b->degree_p);
    EXPECT_EQ(a->coefficients, b->coefficients);
    EXPECT_EQ(a->range.z_min, b->range.z_min);
    EXPECT_EQ(a->range.z_max, b->range.z_max);
    EXPECT_EQ(a->range.p_min, b->range.p_min);
    EXPECT_EQ(a->range.p_max, b->range.p_max);
  }
}

TEST(PlantFile, MissingFieldIsRefused) {
  expect_refused(edited("  damping: 400", "  # no damping"), "load.damping", "missing");
}

TEST(PlantFile, UnknownFieldIsRefused) {
  expect_refused(edited("  mass: 10", "  mass: 10\n  masss: 11"), "load.masss", "unknown field");
  expect_refused(reference_text() + "extra: 1\n", "extra", "unknown field");
}

TEST(PlantFile, WrongTypeIsRefused) {
  expect_refused(edited("stiffness: 40000", "stiffness: stiff"), "load.stiffness", "must be a number");
  expect_refused(edited("load:\n", "load: 3\nunused:\n"), "load", "must be a mapping");
}

TEST(PlantFile, NegativeMassIsRefused) {
  expect_refused(edited("mass: 10", "mass: -10"), "load.mass", "must lie in [0.001, 100000] (got -10)");
}

TEST(PlantFile, ValuesBeyondPhysicalSenseAreRefused) {
  expect_refused(edited("mass: 10", "mass: 1e308"), "load.mass", "(got 1e+308)");
  expect_refused(edited("stiffness: 40000", "stiffness: 1e20"), "load.stiffness", "must lie in [0, 1e+09]");
}

TEST(PlantFile, NonMonotoneConductanceTableIsRefused) {
  expect_refused(edited("value: [-1.5e-8, 0, 1.5e-8]", "value: [-1.5e-8, 2e-8, 1.5e-8]"), "valve.conductance",
                 "non-decreasing");
}

TEST(PlantFile, CriticalRatioOutsideZeroToOneIsRefused) {
  expect_refused(edited("critical_ratio: 0.528", "critical_ratio: 1.2"), "valve.critical_ratio", "[0.001, 0.999]");
  expect_refused(edited("critical_ratio: 0.528", "critical_ratio: 0"), "valve.critical_ratio", "[0.001, 0.999]");
}

TEST(PlantFile, SupplyNotAboveAmbientIsRefused) {
  expect_refused(edited("supply_pressure: 250000", "supply_pressure: 90000"), "valve.supply_pressure",
                 "must be above gas.ambient_pressure");
}

TEST(PlantFile, ForceNegativeInsideItsRangeIsRefused) {
  // Lower the constant coefficient c_00 (436 N) by 2872 N: the force dips below zero inside the fitted range.
  expect_refused(edited("- [436.", "- [-2436."), "maps.force", "force must not be negative inside its range");
}

TEST(PlantFile, PolytropicExponentOutsideIsothermalToAdiabaticIsRefused) {
  expect_refused(edited("polytropic_exponent: 1.2", "polytropic_exponent: 1.6"), "gas.polytropic_exponent", "[1, 1.4]");
}

TEST(PlantFile, UnknownMapKindIsRefused) {
  expect_refused(edited("kind: polynomial", "kind: spline"), "maps.kind", "must be polynomial or geometry");
}

TEST(PlantFile, UnreadableOrMalformedFileIsRefused) {
  EXPECT_THROW((void)load_plant("/nonexistent/plant.yaml"), FileError);
  expect_refused("load: [1, 2\n", "", "not valid YAML");
}

} // namespace
} // namespace pta::file

namespace pta::file {
namespace {

TEST(PlantFile, TheEffectsSectionIsTheEmulatorsAndTheNominalModelIgnoresIt) {
  const std::string path = ::testing::TempDir() + "plant-with-effects.yaml";
  {
    std::ofstream file(path);
    file << reference_text() << "effects:\n  coulomb_friction: 40.5\n  valve_delay: 0.009\n";
  }
  const model::Plant nominal = load_plant(path);
  EXPECT_EQ(nominal.load().stiffness, 4e4); // the nominal model loads as without the section
  const std::map<std::string, double> effects = emulator::plant_effects(path);
  EXPECT_EQ(effects, (std::map<std::string, double>{{"coulomb_friction", 40.5}, {"valve_delay", 0.009}}));
  emulator::RigConditions conditions;
  emulator::apply_effects(effects, conditions);
  EXPECT_EQ(conditions.effects.friction.coulomb, 40.5);
  EXPECT_EQ(conditions.valve_delay, 0.009);
  {
    std::ofstream file(path);
    file << reference_text() << "effects:\n  supply_loss: 0.5\n";
  }
  EXPECT_THROW((void)emulator::plant_effects(path), FileError); // a fault is no property of a rig
}

} // namespace
} // namespace pta::file
