#pragma once
// The paper's Fig. 7 experiment on the reference rig: four moves between 18 and 26 mm, T = 2, 2, 0.5, 0.5 s.

#include "controller/trajectory.hpp"
#include "harness/simulate/open_loop.hpp"
#include "model/plant.hpp"

namespace pta::test {

/// Rest at 18 mm, then 18 -> 26 mm (T = 2 s, from t = 0.5 s), 26 -> 18 (2 s, 3.5 s), 18 -> 26 (0.5 s, 6.5 s),
/// 26 -> 18 (0.5 s, 8.5 s); ends at rest at 10 s.
[[nodiscard]] controller::MotionPlan paper_fig7_plan();
inline constexpr double paper_fig7_duration = 10.0; ///< s

/// The valve profile that feedforward alone (eq 19, inverted by eq 23) commands along the plan, sampled every
/// `period` s on the model's desired states.
[[nodiscard]] harness::ValveProfile feedforward_valve_profile(const model::Plant& model,
                                                              const controller::MotionPlan& plan, double period,
                                                              double duration);

} // namespace pta::test
