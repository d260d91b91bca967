#pragma once
// Open-loop simulation of a plant driven by a valve profile: the `simulate` job.

#include "model/integrate.hpp"
#include "model/plant.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pta::harness {

/// Spool position over time, held from each point to the next (zero-order hold, as the valve driver does).
class ValveProfile {
public:
  /// time in s, strictly increasing; position in [-1, 1]. Throws std::invalid_argument naming the point.
  ValveProfile(std::vector<double> time, std::vector<double> position);
  [[nodiscard]] double at(double t) const;
  [[nodiscard]] double end_time() const { return time_.back(); }

private:
  std::vector<double> time_;
  std::vector<double> position_;
};

struct OpenLoopSample {
  double t = 0.0; ///< s
  double valve = 0.0;
  model::PlantState state;
  model::PlantOutputs outputs;
};

/// A column of a simulation: its name with its unit (simulate.csv's header, pta.simulate's keys) and its value.
struct OpenLoopColumn {
  const char* name;
  double (*value)(const OpenLoopSample&);
};
inline constexpr OpenLoopColumn open_loop_columns[] = {
    {"t_s", [](const OpenLoopSample& s) { return s.t; }},
    {"v", [](const OpenLoopSample& s) { return s.valve; }},
    {"z_m", [](const OpenLoopSample& s) { return s.state.z; }},
    {"z_dot_m_per_s", [](const OpenLoopSample& s) { return s.state.z_dot; }},
    {"p_rel_Pa", [](const OpenLoopSample& s) { return s.state.p_rel; }},
    {"mdot_kg_per_s", [](const OpenLoopSample& s) { return s.outputs.mass_flow; }},
    {"F_N", [](const OpenLoopSample& s) { return s.outputs.force; }},
    {"V_m3", [](const OpenLoopSample& s) { return s.outputs.volume; }},
};

struct OpenLoopSettings {
  double period = 1e-3;  ///< s between samples (and valve updates)
  double duration = 0.0; ///< s
  int substeps = 1;      ///< RK4 sub-steps per period; 0 selects Dormand-Prince
};

/// Samples at t = 0, period, ..., duration; the valve is read at the start of each period.
[[nodiscard]] std::vector<OpenLoopSample> simulate_open_loop(const model::Plant& plant, const ValveProfile& valve,
                                                             const model::PlantState& initial,
                                                             const OpenLoopSettings& settings);

/// What `pta-harness simulate` (and pta.simulate, with the same names) asks for.
struct SimulateRequest {
  std::string plant;                      ///< plant file
  std::string valve;                      ///< valve profile CSV: t_s (or t) and v
  double period = 1e-3;                   ///< s
  double duration = 0.0;                  ///< s; 0: the profile's last time
  std::optional<double> initial_pressure; ///< Pa relative; none: the lowest pressure of the plant's maps
  int substeps = 1;                       ///< RK4 sub-steps per period; 0: adaptive Dormand-Prince
};

/// The plant file driven by the valve profile file from rest; throws naming the file or the option and the rule.
[[nodiscard]] std::vector<OpenLoopSample> simulate_valve_file(const SimulateRequest& request);

} // namespace pta::harness
