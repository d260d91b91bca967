#include "controller/feasibility.hpp"

#include "controller/feedforward.hpp"
#include "controller/trajectory.hpp"

#include <boost/math/tools/minima.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pta::controller {
namespace {

/// The move is sampled at coarse_intervals + 1 points, and the flow fraction's peak is then refined between the
/// neighbours of each coarse local maximum near the highest (Brent's method): 60-odd feedforward evaluations for the
/// peak to 1e-6 instead of the 401 of a grid of T/400, which missed its top by up to 2e-5 of its height.
constexpr int coarse_intervals = 40;
/// Coarse samples are visited in steps of this stride modulo coarse_intervals + 1 (a prime): spread over the move
/// from the start, so that a peak that breaks the threshold is met early; the peaks do not depend on the order.
constexpr int sample_stride = 17;
/// A coarse local maximum lower than the highest by more than this fraction cannot hide a higher peak between its
/// samples: the top of a peak lies at most a few percent above the coarse samples around it.
constexpr double refined_within = 0.1;
/// Bits of the refined peak's time: Brent's method stops within about 2^-bits of it relative.
constexpr int refined_bits = 20;

bool fits(const Feasibility& f, double threshold) {
  return f.reference_in_range && f.peak_inflow_fraction <= threshold && f.peak_outflow_fraction <= threshold;
}

/// The move's peak flow fractions; with `stop_unless_fits`, stops at the first sample that shows the move does not fit
/// that threshold (the search for the shortest T needs the verdict only).
Feasibility peak_fractions(const model::Plant& model, const FeedforwardTerms& terms, const SupplyDroop& droop,
                           double from, double to, double duration,
                           double stop_unless_fits = std::numeric_limits<double>::infinity()) {
  return model.visit_maps([&](const auto& sample) {
    Feasibility out;
    // The inflow fraction (positive) or the outflow fraction (negative) at time t into the move, 0 at rest.
    const auto signed_fraction = [&](double t) {
      const FeedforwardPoint ff = detail::feedforward(model, sample, move_reference(from, to, duration, t), terms);
      if (ff.status != InverseStatus::ok) { // the controller commands no feedforward there (Controller::step)
        out.reference_in_range = false;
        return 0.0;
      }
      if (ff.u_ff > 0.0) return ff.u_ff / inflow_limit(model, ff.x_d, droop);
      if (ff.u_ff < 0.0) return -(ff.u_ff / model.valve_mass_flow(ff.x_d, -1.0));
      return 0.0;
    };
    const auto take = [&out](double fraction) {
      double& peak = fraction > 0.0 ? out.peak_inflow_fraction : out.peak_outflow_fraction;
      peak = std::max(peak, std::abs(fraction));
    };
    const double step = duration / coarse_intervals;
    std::array<double, coarse_intervals + 1> coarse{};
    for (int visited = 0, k = 0; visited <= coarse_intervals;
         ++visited, k = (k + sample_stride) % (coarse_intervals + 1)) {
      coarse[static_cast<size_t>(k)] = signed_fraction(step * k);
      take(coarse[static_cast<size_t>(k)]);
      if (!fits(out, stop_unless_fits)) return out;
    }
    const std::array<double, 2> coarse_peaks{out.peak_inflow_fraction, out.peak_outflow_fraction};
    for (int k = 0; k <= coarse_intervals; ++k) {
      const double here = coarse[static_cast<size_t>(k)];
      const double sign = here > 0.0 ? 1.0 : -1.0; // the side whose peak this sample may be
      const double before = k > 0 ? sign * coarse[static_cast<size_t>(k - 1)] : 0.0;
      const double after = k < coarse_intervals ? sign * coarse[static_cast<size_t>(k + 1)] : 0.0;
      const double height = sign * here;
      if (height == 0.0 || height < before || height < after ||
          height < (1.0 - refined_within) * coarse_peaks[here > 0.0 ? 0 : 1])
        continue;
      const double lowest = boost::math::tools::brent_find_minima(
                                [&](double t) { return -sign * signed_fraction(t); }, step * std::max(k - 1, 0),
                                step * std::min(k + 1, coarse_intervals), refined_bits)
                                .second;
      take(-sign * lowest);
      if (!fits(out, stop_unless_fits)) return out;
    }
    return out;
  });
}

} // namespace

Feasibility assess_move(const model::Plant& model, double from, double to, double duration, double threshold,
                        const FeedforwardTerms& terms, const SupplyDroop& droop) {
  Feasibility out = peak_fractions(model, terms, droop, from, to, duration);
  out.warning = !fits(out, threshold);
  const auto fits_at = [&](double t) {
    return fits(peak_fractions(model, terms, droop, from, to, t, threshold), threshold);
  };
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
      const Feasibility at_first = peak_fractions(model, terms, droop, from, to, first);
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
