#pragma once
// Valve flow of the paper's eqs (8)-(9) (ratio erratum of docs/background.md section 1) with ISO 6358 options (section
// 2).

#include <cmath>
#include <vector>

namespace pta::model {

/// psi of eq (8) as a function of the pressure ratio r = p2/p1 in [0, 1]:
/// 1 when choked (r <= b), [1 - ((r - b)/(1 - b))^2]^m when subsonic, and a laminar line
/// psi = k (1 - r) for r > laminar_ratio, with k chosen so the branches meet (ISO 6358, Simscape).
struct FlowFunction {
  double critical_ratio = 0.528; ///< b, in (0, 1)
  double subsonic_index = 0.5;   ///< m; 0.5 is the classical ellipse
  double laminar_ratio = 0.999;  ///< beta_lam in (b, 1); 1 switches the laminar branch off

  [[nodiscard]] double operator()(double pressure_ratio) const;
  /// p1 psi(p2/p1) in Pa for upstream p1 >= downstream p2, both absolute in Pa: what eq (9) multiplies by C rho_a.
  /// For the classical ellipse (m = 0.5) it needs no division, p1 sqrt(1 - x^2) = sqrt((p1 - p2)((1 - 2b) p1 + p2))
  /// / (1 - b), and the laminar line none either: it is on the critical path of every derivative of the plant.
  [[nodiscard]] double upstream_weighted(double upstream, double downstream) const {
    if (downstream <= critical_ratio * upstream) return upstream;
    if (downstream >= upstream) return 0.0;
    if (downstream > laminar_ratio * upstream)
      return subsonic(laminar_ratio) / (1.0 - laminar_ratio) * (upstream - downstream);
    if (subsonic_index != 0.5) return upstream * subsonic(downstream / upstream);
    // The reciprocal does not depend on the state: a loop hoists it, and the square root is not followed by a division.
    return std::sqrt((upstream - downstream) * ((1.0 - 2.0 * critical_ratio) * upstream + downstream)) *
           (1.0 / (1.0 - critical_ratio));
  }

private:
  [[nodiscard]] double subsonic(double pressure_ratio) const;
};

/// Flow conductance C(v) in m^3/(s Pa) over the normalised spool position v in [-1, 1], piecewise linear
/// between table points; non-decreasing, negative for deflation. Flat stretches (a dead band) are allowed.
class ConductanceTable {
public:
  /// position: strictly increasing from -1 to 1; conductance: non-decreasing, C(v) v >= 0.
  /// Throws std::invalid_argument naming the broken rule.
  ConductanceTable(std::vector<double> position, std::vector<double> conductance);

  [[nodiscard]] double operator()(double position) const; ///< C(v); v clamped to [-1, 1]
  /// C^-1(c): the spool position giving conductance c, at the edge of a dead band for c -> 0, 0 for c = 0;
  /// clamped to [-1, 1] beyond C(-1) and C(1).
  [[nodiscard]] double inverse(double conductance) const;
  [[nodiscard]] double max() const { return conductance_.back(); }  ///< C(1)
  [[nodiscard]] double min() const { return conductance_.front(); } ///< C(-1)
  [[nodiscard]] const std::vector<double>& positions() const { return position_; }
  [[nodiscard]] const std::vector<double>& conductances() const { return conductance_; }

private:
  std::vector<double> position_;
  std::vector<double> conductance_;
};

/// Mass flow in kg/s through an orifice of conductance c >= 0 (m^3/(s Pa)) from pressure p_from to p_to
/// (absolute, Pa); negative when p_to is the higher. Inline with the valve's flow below: the plant's hot path.
[[nodiscard]] inline double orifice_mass_flow(const FlowFunction& psi, double conductance, double p_from, double p_to,
                                              double ambient_density) {
  if (p_from >= p_to) return conductance * ambient_density * psi.upstream_weighted(p_from, p_to);
  return -conductance * ambient_density * psi.upstream_weighted(p_to, p_from);
}

/// Mass flow into the chamber in kg/s through a valve of conductance c (m^3/(s Pa)): from the supply p_s for c > 0,
/// to ambient p_a for c < 0; pressures absolute in Pa, rho_a in kg/m^3.
[[nodiscard]] inline double valve_mass_flow(const FlowFunction& psi, double conductance, double supply_pressure,
                                            double chamber_pressure, double ambient_pressure, double ambient_density) {
  if (conductance > 0.0) return orifice_mass_flow(psi, conductance, supply_pressure, chamber_pressure, ambient_density);
  return -orifice_mass_flow(psi, -conductance, chamber_pressure, ambient_pressure, ambient_density);
}

/// The proportional valve: supply port for v > 0, exhaust to ambient for v <= 0 (eq 9).
struct Valve {
  ConductanceTable conductance;
  FlowFunction flow_function;
  double supply_pressure; ///< p_s in Pa absolute

  /// Mass flow into the chamber in kg/s at spool v and absolute chamber pressure p (Pa); ambient p_a in Pa,
  /// air density at ambient conditions rho_a in kg/m^3. Flow goes from the higher to the lower pressure.
  [[nodiscard]] double mass_flow(double v, double chamber_pressure, double ambient_pressure,
                                 double ambient_density) const;
  /// The same for a conductance c = C(v) already looked up: c > 0 opens the supply path, c < 0 the exhaust.
  [[nodiscard]] double mass_flow_at_conductance(double conductance, double chamber_pressure, double ambient_pressure,
                                                double ambient_density) const {
    return valve_mass_flow(flow_function, conductance, supply_pressure, chamber_pressure, ambient_pressure,
                           ambient_density);
  }
};

} // namespace pta::model
