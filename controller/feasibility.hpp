#pragma once
// Feasibility of a planned move before it starts (paper section 5.3): the peak feedforward flow along the move as a
// fraction of what the valve can deliver, and the shortest transition time that keeps it under the threshold.

#include "controller/feedforward.hpp"
#include "controller/valve_inversion.hpp"
#include "model/plant.hpp"

#include <algorithm>

namespace pta::controller {

struct Feasibility {
  double peak_inflow_fraction = 0.0;  ///< max u_ff / u_max(x_d) where u_ff > 0
  double peak_outflow_fraction = 0.0; ///< max u_ff / u_min(x_d) where u_ff < 0
  bool reference_in_range = true;     ///< the pressure reference stayed inside the maps' range
  bool warning = false;               ///< a fraction exceeds the threshold, or the reference left the range
  /// Shortest T in s (to 1 ms) with both fractions under the threshold; NaN when none up to max_duration.
  double shortest_duration = 0.0;
  /// The larger of the two fractions.
  [[nodiscard]] double peak_fraction() const { return std::max(peak_inflow_fraction, peak_outflow_fraction); }
};

/// Assesses the move from `from` to `to` (m) over `duration` (s) on the controller's model, with the feedforward's
/// compensating terms and the supply's droop counted.
[[nodiscard]] Feasibility assess_move(const model::Plant& model, double from, double to, double duration,
                                      double threshold, const FeedforwardTerms& terms = {},
                                      const SupplyDroop& droop = {});

/// Longest transition time assess_move searches for a feasible one, in s.
inline constexpr double max_feasible_duration = 60.0;

} // namespace pta::controller
