#include "controller/feasibility.hpp"

#include "controller/feedforward.hpp"
#include "controller/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pta::controller {
namespace {

constexpr int samples_per_move = 400;
/// Samples are visited in steps of this stride modulo samples_per_move + 1 (a prime): spread over the move from the
/// start, so that a peak that breaks the threshold is met early; the peaks over all samples do not depend on the order.
constexpr int sample_stride = 97;

bool fits(const Feasibility& f, double threshold) {
  return f.reference_in_range && f.peak_inflow_fraction <= threshold && f.peak_outflow_fraction <= threshold;
}

/// The move's peak flow fractions over its samples; with `stop_unless_fits`, stops at the first sample that shows the
/// move does not fit that threshold (the bisection needs the verdict only).
Feasibility peak_fractions(const model::Plant& model, double from, double to, double duration,
                           double stop_unless_fits = std::numeric_limits<double>::infinity()) {
  return model.visit_maps([&](const auto& sample) {
    Feasibility out;
    for (int visited = 0, k = 0; visited <= samples_per_move;
         ++visited, k = (k + sample_stride) % (samples_per_move + 1)) {
      const FeedforwardPoint ff =
          detail::feedforward(model, sample, move_reference(from, to, duration, duration * k / samples_per_move));
      if (ff.status != InverseStatus::ok) out.reference_in_range = false;
      if (ff.u_ff > 0.0)
        out.peak_inflow_fraction = std::max(out.peak_inflow_fraction, ff.u_ff / model.valve_mass_flow(ff.x_d, 1.0));
      if (ff.u_ff < 0.0)
        out.peak_outflow_fraction = std::max(out.peak_outflow_fraction, ff.u_ff / model.valve_mass_flow(ff.x_d, -1.0));
      if (!fits(out, stop_unless_fits)) break;
    }
    return out;
  });
}

} // namespace

Feasibility assess_move(const model::Plant& model, double from, double to, double duration, double threshold) {
  Feasibility out = peak_fractions(model, from, to, duration);
  out.warning = !fits(out, threshold);
  const auto fits_at = [&](double t) { return fits(peak_fractions(model, from, to, t, threshold), threshold); };
  // Shorter moves need more flow: find a feasible T above an infeasible one, then bisect between them.
  double lo = 0.0, hi = duration;
  if (out.warning) {
    lo = duration;
    while (!fits_at(hi)) {
      if (hi >= max_feasible_duration) {
        out.shortest_duration = NAN;
        return out;
      }
      lo = hi;
      hi = std::min(2.0 * hi, max_feasible_duration);
    }
  }
  // The peak fraction falls about as a power of T. Fitted through the assessment at T and one at the T that a 1/T law
  // predicts, it names the shortest T closely enough that a bracket of 1 ms around it mostly holds: two or three
  // assessments instead of a dozen bisection steps. Every step keeps lo infeasible (or 0) and hi feasible.
  if (out.reference_in_range && out.peak_fraction() > 0.0) {
    const double first = duration * out.peak_fraction() / threshold;
    if (first > lo && first < hi) {
      const Feasibility at_first = peak_fractions(model, from, to, first);
      (fits(at_first, threshold) ? hi : lo) = first;
      const double exponent = std::log(at_first.peak_fraction() / out.peak_fraction()) / std::log(duration / first);
      if (at_first.reference_in_range && exponent > 0.0 && std::isfinite(exponent)) {
        const double guess = first * std::pow(at_first.peak_fraction() / threshold, 1.0 / exponent);
        constexpr double half_bracket = 0.49e-3; // s: the two sides end the bisection at once
        if (guess - half_bracket > lo && guess + half_bracket < hi && fits_at(guess + half_bracket)) {
          hi = guess + half_bracket;
          if (!fits_at(guess - half_bracket)) lo = guess - half_bracket;
        }
      }
    }
  }
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (fits_at(mid) ? hi : lo) = mid;
  }
  out.shortest_duration = hi;
  return out;
}

} // namespace pta::controller
