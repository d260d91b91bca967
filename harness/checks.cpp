#include "harness/trace.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace pta::harness {
namespace {

struct Window {
  double start, move_end, end;
  double from, target;
};

Window window_of(const Scenario& s, int move) {
  const auto k = static_cast<size_t>(move - 1);
  const ScenarioMove& m = s.moves[k];
  const double end = k + 1 < s.moves.size() ? s.moves[k + 1].at : s.duration;
  const double from = k == 0 ? s.initial_position : s.moves[k - 1].target;
  return {m.at, m.at + m.duration, end, from, m.target};
}

std::string format(const char* pattern, double a, double b) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b);
  return text;
}

CheckResult evaluate(const Scenario& s, const Check& c, const std::vector<TraceRow>& trace, const RunCounts& counts) {
  CheckResult r;
  r.check = c;
  r.name = (c.move > 0 ? "move " + std::to_string(c.move) + ": " : std::string()) + c.kind;
  // The trace is in time order, one row per period. Rows whose reference is this period's pair it with this
  // period's measurement; the others hold the reference of the period before.
  enum class Rows { with_status, with_fresh_reference };
  const auto rows_in = [&](double from, double to, Rows which = Rows::with_status) {
    std::vector<const TraceRow*> rows;
    auto row = std::lower_bound(trace.begin(), trace.end(), from, [](const TraceRow& r, double t) { return r.t < t; });
    for (; row != trace.end() && row->t <= to; ++row)
      if (which == Rows::with_status ? row->has_status : row->reference_fresh) rows.push_back(&*row);
    return rows;
  };
  if (c.kind == "travel_within" || c.kind == "pressure_below") {
    double worst_low = INFINITY, worst_high = -INFINITY;
    for (const TraceRow& row : trace) {
      const double value = c.kind == "travel_within" ? row.z : row.p_rel;
      worst_low = std::min(worst_low, value);
      worst_high = std::max(worst_high, value);
    }
    if (c.kind == "travel_within") {
      r.value = worst_high;
      r.passed = worst_low >= c.lower && worst_high <= c.threshold;
      r.message = format("travel stayed in [%.3f, ", worst_low * 1e3, 0) +
                  format("%.3f] mm; allowed [%.3f, ", worst_high * 1e3, c.lower * 1e3) +
                  format("%.3f] mm", c.threshold * 1e3, 0);
    } else {
      r.value = worst_high;
      r.passed = worst_high < c.threshold;
      r.message = format("max pressure %.0f Pa; limit %.0f Pa", worst_high, c.threshold);
    }
    return r;
  }
  if (c.kind == "deadline_misses") {
    r.value = counts.overruns;
    r.passed = counts.overruns <= c.threshold;
    r.message = format("%.0f missed deadlines; at most %.0f allowed", counts.overruns, c.threshold);
    return r;
  }
  if (c.kind == "rig_responsive") {
    r.value = counts.longest_sensor_gap;
    r.passed = r.value < c.threshold;
    r.message = r.passed ? fmt::format("longest wait for a sensor frame {:.1f} ms; limit {:.0f} ms", r.value * 1e3,
                                       c.threshold * 1e3)
                         : fmt::format("the rig stalled: no sensor frame for {:.3f} s of wall time before t = {:.3f} s "
                                       "(limit {:.3f} s)", r.value, counts.longest_sensor_gap_at, c.threshold);
    return r;
  }
  if (c.kind == "sensor_frames_lost") {
    r.value = counts.sensor_frames_lost;
    r.passed = r.value >= c.lower && r.value <= c.threshold;
    r.message = format("%.0f sensor frames lost; expected [%.0f, ", r.value, c.lower) + format("%.0f]", c.threshold, 0);
    return r;
  }
  if (c.kind == "safe_state_within") {
    double closed = -1.0;
    if (counts.controller_stopped_at >= 0.0)
      for (const TraceRow& row : trace)
        if (row.t >= counts.controller_stopped_at && row.watchdog) {
          closed = row.t;
          break;
        }
    r.value = closed < 0.0 ? INFINITY : closed - counts.controller_stopped_at;
    r.passed = r.value < c.threshold;
    r.message = counts.controller_stopped_at < 0.0
                    ? std::string("the controller did not stop during the run")
                : closed < 0.0 ? format("no sensor frame shows the valve closed (watchdog) after the controller stopped "
                                        "at %.3f s", counts.controller_stopped_at, 0)
                               : format("valve closed (watchdog) %.1f ms after the controller stopped; limit %.1f ms",
                                        r.value * 1e3, c.threshold * 1e3);
    return r;
  }
  const Window w = window_of(s, c.move);
  const auto rows = rows_in(w.start, w.end, Rows::with_fresh_reference);
  if (rows.empty()) {
    r.value = NAN;
    r.message = "no controller status recorded during the move";
    return r;
  }
  if (c.kind == "max_tracking_error" || c.kind == "rms_tracking_error") {
    double worst = 0.0, sum = 0.0;
    for (const TraceRow* row : rows) {
      const double e = row->y_d - row->z;
      worst = std::max(worst, std::abs(e));
      sum += e * e;
    }
    r.value = c.kind == "max_tracking_error" ? worst : std::sqrt(sum / static_cast<double>(rows.size()));
    r.passed = r.value < c.threshold;
    r.message = format(c.kind == "max_tracking_error" ? "max |e| %.3f mm; limit %.3f mm" : "RMS e %.3f mm; limit %.3f mm",
                       r.value * 1e3, c.threshold * 1e3);
  } else if (c.kind == "max_pressure_error") {
    double worst = 0.0;
    for (const TraceRow* row : rows) worst = std::max(worst, std::abs(row->x3_d + row->integrator - row->p_rel));
    r.value = worst;
    r.passed = worst < c.threshold;
    r.message = format("max |p_ref - p| %.0f Pa; limit %.0f Pa", worst, c.threshold);
  } else if (c.kind == "saturated") {
    const auto during = rows_in(w.start, w.move_end, Rows::with_fresh_reference);
    double saturated = 0.0;
    for (const TraceRow* row : during) saturated += row->saturated ? 1.0 : 0.0;
    r.value = during.empty() ? 0.0 : saturated / static_cast<double>(during.size());
    r.passed = c.expected ? r.value > 0.0 : r.value == 0.0;
    r.message = format("saturated %.1f %% of the move", 100 * r.value, 0) +
                (c.expected ? "; saturation expected" : "; no saturation expected");
  } else if (c.kind == "overshoot") {
    const double direction = w.target >= w.from ? 1.0 : -1.0;
    double worst = 0.0;
    for (const TraceRow* row : rows_in(w.move_end, w.end)) worst = std::max(worst, direction * (row->z - w.target));
    r.value = worst;
    if (c.threshold >= 0.0) {
      r.passed = worst <= c.threshold;
      r.message = format("overshoot %.3f mm; at most %.3f mm", worst * 1e3, c.threshold * 1e3);
    } else {
      r.passed = worst >= -c.threshold;
      r.message = format("overshoot %.3f mm; at least %.3f mm expected (wind-up)", worst * 1e3, -c.threshold * 1e3);
    }
  } else if (c.kind == "integrator_mean") {
    // After the transition the reference rests: what the integrator holds then is what the model lacks.
    double sum = 0.0;
    const auto after = rows_in(w.move_end, w.end);
    for (const TraceRow* row : after) sum += row->integrator;
    r.value = after.empty() ? NAN : sum / static_cast<double>(after.size());
    r.passed = r.value >= c.lower && r.value <= c.threshold;
    r.message = format("mean integrator %.1f Pa after the move; expected [%.1f, ", r.value, c.lower) +
                format("%.1f] Pa", c.threshold, 0);
  } else if (c.kind == "settle_time") {
    double settled = w.move_end;
    for (const TraceRow* row : rows_in(w.move_end, w.end))
      if (std::abs(row->z - w.target) > c.band) settled = row->t;
    r.value = settled - w.move_end;
    r.passed = r.value < c.threshold;
    r.message = format("settled within %.0f um ", c.band * 1e6, 0) +
                format("%.3f s after the move; limit %.3f s", r.value, c.threshold);
  }
  return r;
}

} // namespace

CheckSpan check_span(const Scenario& scenario, const Check& check) {
  if (check.move <= 0) return {0.0, scenario.duration};
  const Window w = window_of(scenario, check.move);
  return {w.start, w.end};
}

void skip_checks_after(const Scenario& scenario, double cut_at, const std::string& cause,
                       std::vector<CheckResult>& checks) {
  for (CheckResult& c : checks) {
    const double end = check_span(scenario, c.check).to;
    if (c.check.kind == "safe_state_within" || end <= cut_at) continue;
    c.skipped = format("not judged: the run stopped at t = %.3f s, before the span this check looks at ended (t = "
                       "%.3f s): ", cut_at, end) + cause;
  }
}

void skip_checks_during_stall(const Scenario& scenario, double stall_at, std::vector<CheckResult>& checks) {
  const auto stall = std::find_if(checks.begin(), checks.end(), [](const CheckResult& c) {
    return c.check.kind == "rig_responsive" && !c.passed;
  });
  if (stall == checks.end()) return;
  for (CheckResult& c : checks) {
    const CheckSpan span = check_span(scenario, c.check);
    if (c.check.move == 0 || !c.skipped.empty() || stall_at < span.from || stall_at > span.to) continue;
    c.skipped = "not judged: the rig stalled during the span this check looks at (testcase 'rig_responsive'): " +
                stall->message;
  }
}

std::vector<CheckResult> evaluate_finished_checks(const Scenario& scenario, const std::vector<TraceRow>& trace,
                                                 double now) {
  std::vector<CheckResult> results;
  for (const Check& c : scenario.checks)
    if (c.move > 0 && window_of(scenario, c.move).end <= now) results.push_back(evaluate(scenario, c, trace, {}));
  return results;
}

std::string checks_so_far(const Scenario& scenario, const std::vector<TraceRow>& trace, double now) {
  const std::vector<CheckResult> finished = evaluate_finished_checks(scenario, trace, now);
  if (scenario.sweep) {
    // The steps whose judged move has ended, in the order they ran (longest T first); the first failure ends the
    // search.
    std::vector<SweepStep> steps = sweep_steps(scenario, finished, trace);
    const auto ended = std::count_if(scenario.sweep->judged_moves.begin(), scenario.sweep->judged_moves.end(),
                                     [&](int move) { return window_of(scenario, move).end <= now; });
    steps.resize(static_cast<size_t>(ended));
    std::string text = format("sweep: %.0f of %.0f T run", static_cast<double>(ended),
                              static_cast<double>(scenario.sweep->durations.size()));
    const auto failure = std::find_if(steps.begin(), steps.end(), [](const SweepStep& s) { return !s.passed; });
    if (failure != steps.begin()) text += format(", T = %.3f s passes", std::prev(failure)->duration, 0);
    if (failure != steps.end()) text += format(", T = %.3f s fails (", failure->duration, 0) + failure->why + ")";
    return text;
  }
  if (finished.empty()) return "no per-move check has ended yet";
  const auto failed = std::find_if(finished.begin(), finished.end(), [](const CheckResult& c) { return !c.passed; });
  const auto passing = std::count_if(finished.begin(), finished.end(), [](const CheckResult& c) { return c.passed; });
  return format("checks so far: %.0f of %.0f pass", static_cast<double>(passing),
                static_cast<double>(finished.size())) +
         (failed == finished.end() ? "" : " (" + failed->name + ": " + failed->message + ")");
}

std::vector<SweepStep> sweep_steps(const Scenario& scenario, const std::vector<CheckResult>& checks,
                                   const std::vector<TraceRow>& trace) {
  std::vector<SweepStep> steps;
  if (!scenario.sweep) return steps;
  for (size_t k = 0; k < scenario.sweep->durations.size(); ++k) {
    SweepStep step;
    step.duration = scenario.sweep->durations[k];
    step.move = scenario.sweep->judged_moves[k];
    step.passed = true;
    for (const CheckResult& c : checks)
      if (c.check.probe && c.check.move == step.move && !c.passed) {
        step.passed = false;
        step.why += (step.why.empty() ? "" : "; ") + c.check.kind + ": " + c.message;
      }
    Check saturation;
    saturation.kind = "saturated";
    saturation.move = step.move;
    step.saturated_fraction = evaluate(scenario, saturation, trace, {}).value;
    steps.push_back(step);
  }
  return steps;
}

std::vector<CheckResult> evaluate_checks(const Scenario& scenario, const std::vector<TraceRow>& trace,
                                         const RunCounts& counts) {
  std::vector<CheckResult> results;
  for (const Check& c : scenario.checks) results.push_back(evaluate(scenario, c, trace, counts));
  if (!scenario.sweep) return results;
  // The shortest T before the first failure: a sweep finds where the build stops coping, not lucky passes below it.
  const Sweep& sweep = *scenario.sweep;
  const std::vector<SweepStep> steps = sweep_steps(scenario, results, trace);
  const auto first_failure = std::find_if(steps.begin(), steps.end(), [](const SweepStep& s) { return !s.passed; });
  CheckResult verdict;
  verdict.check.kind = "sweep_shortest_duration";
  verdict.check.lower = sweep.shortest_at_least;
  verdict.check.threshold = sweep.shortest_at_most;
  verdict.name = format(sweep.inflation ? "shortest T, inflation %.1f -> %.1f mm" : "shortest T, deflation %.1f -> %.1f mm",
                        (sweep.inflation ? sweep.low : sweep.high) * 1e3, (sweep.inflation ? sweep.high : sweep.low) * 1e3);
  verdict.value = first_failure == steps.begin() ? INFINITY : std::prev(first_failure)->duration;
  verdict.passed = verdict.value <= sweep.shortest_at_most && verdict.value >= sweep.shortest_at_least;
  verdict.message = first_failure == steps.begin() ? std::string("no T passed")
                                                   : format("T = %.3f s passes", verdict.value, 0);
  if (first_failure != steps.end())
    verdict.message += format("; T = %.3f s fails (saturated %.0f %% of the move): ", first_failure->duration,
                              100 * first_failure->saturated_fraction) + first_failure->why;
  else
    verdict.message += ", the shortest tried";
  verdict.message += format("; at most %.3f s required", sweep.shortest_at_most, 0);
  if (sweep.shortest_at_least > 0.0)
    verdict.message += format(", at least %.3f s expected (the rig's limit)", sweep.shortest_at_least, 0);
  results.push_back(verdict);
  return results;
}

} // namespace pta::harness
