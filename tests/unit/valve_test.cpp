// Valve flow: eqs (8)-(9) with the ISO 6358 options of docs/background.md section 2.

#include "model/valve.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pta::model {
namespace {

constexpr double rho_anr = 1.185; // kg/m^3; any value: flow is reported at the same reference density

Valve linear_valve(double c_max, double supply, FlowFunction psi = {}) {
  return {ConductanceTable({-1.0, 0.0, 1.0}, {-c_max, 0.0, c_max}), psi, supply};
}

TEST(Valve, IsoTestVectorWithinHalfPercent) {
  // SMC catalogue: C = 2 dm3/(s bar), b = 0.3, P1 = 0.4 MPa gauge, P2 = 0.3 MPa gauge: 420 dm3/min ANR,
  // 600 dm3/min when choked.
  const FlowFunction psi{0.3, 0.5, 0.999};
  const double c = 2e-8;
  const double to_litres_per_minute = 1e3 * 60.0 / rho_anr;
  const double subsonic = orifice_mass_flow(psi, c, 0.5e6, 0.4e6, rho_anr) * to_litres_per_minute;
  const double choked = orifice_mass_flow(psi, c, 0.5e6, 0.1e6, rho_anr) * to_litres_per_minute;
  EXPECT_NEAR(subsonic, 420.0, 0.005 * 420.0);
  EXPECT_NEAR(choked, 600.0, 0.005 * 600.0);
}

TEST(Valve, FlowFunctionIsContinuousAndMonotoneIncludingLaminarBranch) {
  for (const FlowFunction psi :
       {FlowFunction{0.528, 0.5, 0.999}, FlowFunction{0.3, 0.5, 0.995}, FlowFunction{0.3, 0.65, 0.995}}) {
    constexpr int n = 200000;
    double previous = psi(0.0);
    EXPECT_EQ(previous, 1.0);
    for (int k = 1; k <= n; ++k) {
      const double r = static_cast<double>(k) / n;
      const double value = psi(r);
      EXPECT_LE(value, previous) << "not monotone at r = " << r;
      // The steepest finite slope is the laminar line's: psi(beta) / (1 - beta) per unit ratio.
      EXPECT_LT(previous - value, 1.01 * psi(psi.laminar_ratio) / (1.0 - psi.laminar_ratio) / n) << "jump at r = " << r;
      previous = value;
    }
    EXPECT_EQ(psi(1.0), 0.0);
    for (const double edge : {psi.critical_ratio, psi.laminar_ratio})
      EXPECT_NEAR(psi(edge * (1 - 1e-12)), psi(edge * (1 + 1e-12)), 1e-6);
  }
}

TEST(Valve, DivisionFreeUpstreamWeightedFlowEqualsUpstreamTimesPsi) {
  // The plant uses p1 psi(p1, p2) without forming p2/p1; it must be the same function on every branch.
  for (const FlowFunction psi :
       {FlowFunction{0.528, 0.5, 0.999}, FlowFunction{0.3, 0.5, 0.995}, FlowFunction{0.3, 0.65, 0.995}}) {
    const double upstream = 2.5e5;
    for (int k = 0; k <= 10000; ++k) {
      const double downstream = upstream * k / 10000.0;
      EXPECT_NEAR(psi.upstream_weighted(upstream, downstream), upstream * psi(downstream / upstream), 1e-9 * upstream)
          << "p2/p1 = " << downstream / upstream;
    }
  }
}

TEST(Valve, MassFlowIsZeroAtEqualPressures) {
  const Valve valve = linear_valve(1.5e-8, 2.5e5);
  for (const double v : {0.1, 0.5, 1.0}) EXPECT_EQ(valve.mass_flow(v, 2.5e5, 101325.0, 1.2), 0.0);
  for (const double v : {-0.1, -0.5, -1.0, 0.0}) EXPECT_EQ(valve.mass_flow(v, 101325.0, 101325.0, 1.2), 0.0);
}

TEST(Valve, FlowRunsFromHighToLowPressure) {
  const Valve valve = linear_valve(1.5e-8, 2.5e5);
  EXPECT_GT(valve.mass_flow(0.5, 1.5e5, 101325.0, 1.2), 0.0);
  EXPECT_LT(valve.mass_flow(0.5, 3.0e5, 101325.0, 1.2), 0.0); // chamber above supply: back-flow
  EXPECT_LT(valve.mass_flow(-0.5, 1.5e5, 101325.0, 1.2), 0.0);
  EXPECT_GT(valve.mass_flow(-0.5, 0.9e5, 101325.0, 1.2), 0.0); // chamber below ambient: air comes in
}

TEST(Valve, PaperEquationNineAtFullOpening) {
  // Eq (9): C(1) psi(p_s, p) rho_a p_s for inflation, C(-1) psi(p, p_a) rho_a p for deflation.
  const FlowFunction psi{0.528, 0.5, 0.999};
  const Valve valve = linear_valve(1.5e-8, 2.5e5, psi);
  const double p = 1.6e5, pa = 101325.0, rho = 1.204;
  const double ratio_in = p / 2.5e5, ratio_out = pa / p;
  const auto ellipse = [](double r) { return std::sqrt(1.0 - std::pow((r - 0.528) / (1.0 - 0.528), 2)); };
  EXPECT_NEAR(valve.mass_flow(1.0, p, pa, rho), 1.5e-8 * ellipse(ratio_in) * rho * 2.5e5, 1e-15);
  EXPECT_NEAR(valve.mass_flow(-1.0, p, pa, rho), -1.5e-8 * ellipse(ratio_out) * rho * p, 1e-15);
}

TEST(ConductanceTable, InverseRoundTripsWhereInvertible) {
  const ConductanceTable table({-1.0, -0.5, 0.0, 0.3, 1.0}, {-2e-8, -0.5e-8, 0.0, 0.4e-8, 1.8e-8});
  for (double v = -1.0; v <= 1.0; v += 0.001) {
    if (v == 0.0) continue;
    EXPECT_NEAR(table.inverse(table(v)), v, 1e-9) << "v = " << v;
  }
}

TEST(ConductanceTable, DeadBandInverseGivesBandEdge) {
  const ConductanceTable table({-1.0, -0.1, 0.1, 1.0}, {-2e-8, 0.0, 0.0, 2e-8});
  EXPECT_EQ(table(0.05), 0.0);
  EXPECT_EQ(table(-0.05), 0.0);
  EXPECT_EQ(table.inverse(0.0), 0.0);
  EXPECT_NEAR(table.inverse(1e-20), 0.1, 1e-9);
  EXPECT_NEAR(table.inverse(-1e-20), -0.1, 1e-9);
  EXPECT_EQ(table.inverse(3e-8), 1.0);
  EXPECT_EQ(table.inverse(-3e-8), -1.0);
}

TEST(ConductanceTable, RefusesBrokenTables) {
  const auto refuses = [](std::vector<double> v, std::vector<double> c, const char* words) {
    try {
      ConductanceTable table(std::move(v), std::move(c));
      ADD_FAILURE() << "accepted a table that breaks: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refuses({-1, 0, 1}, {-1e-8, 1e-9, 0.5e-9}, "non-decreasing");
  refuses({-1, 0.5, 0.2, 1}, {-1e-8, 0, 0, 1e-8}, "strictly increasing");
  refuses({-0.9, 1}, {-1e-8, 1e-8}, "from -1 to 1");
  refuses({-1, -0.5, 1}, {-1e-8, 1e-9, 1e-8}, "negative for deflation");
  refuses({-1, 1}, {-1e-8}, "same number");
}

} // namespace
} // namespace pta::model
