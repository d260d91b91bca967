#include "harness/scenario/checks.hpp"

#include <algorithm>
#include <cmath>

namespace pta::harness {
namespace {

CheckWindow window_of(const Scenario& s, int move) {
  if (move <= 0) return {0.0, s.duration, s.duration, s.initial_position, s.initial_position};
  const auto k = static_cast<size_t>(move - 1);
  const ScenarioMove& m = s.moves[k];
  const double end = k + 1 < s.moves.size() ? s.moves[k + 1].at : s.duration;
  const double from = k == 0 ? s.initial_position : s.moves[k - 1].target;
  return {m.at, m.at + m.duration, end, from, m.target};
}

bool takes(CheckRows rows, const CheckWindow& w, const TraceRow& row) {
  switch (rows) {
  case CheckRows::none: return false;
  case CheckRows::all: return true;
  case CheckRows::fresh_in_window: return row.reference_fresh && row.t >= w.start && row.t <= w.end;
  case CheckRows::fresh_in_transition: return row.reference_fresh && row.t >= w.start && row.t <= w.move_end;
  case CheckRows::status_after_transition: return row.has_status && row.t >= w.move_end && row.t <= w.end;
  }
  return false;
}

/// A failure's instant in the scenario's terms: "at t = 4.312 s, 0.312 s into move 2".
std::string when(const Scenario& s, double t) {
  size_t move = 0;
  while (move < s.moves.size() && s.moves[move].at <= t) ++move;
  if (move == 0) return check_message("at t = %.3f s, before the first move", t);
  return check_message("at t = %.3f s, %.3f s into move %.0f", t, t - s.moves[move - 1].at, static_cast<double>(move));
}

} // namespace

CheckRunner::CheckRunner(const Scenario& scenario, const std::vector<DefaultCheck>& defaults) : scenario_(scenario) {
  for (const Check& c : scenario.checks) slots_.push_back(slot(c));
  for (const DefaultCheck& d : defaults)
    if (std::none_of(scenario.checks.begin(), scenario.checks.end(),
                     [&](const Check& c) { return c.kind == d.check.kind; }))
      slots_.push_back(slot(d.check, d.only_if_cut_short));
  if (scenario.sweep)
    for (const int move : scenario.sweep->judged_moves) {
      Check saturation;
      saturation.kind = Saturated::kind.name;
      saturation.move = move;
      saturation.limits.expected = true;
      sweep_saturation_.push_back(slot(saturation));
    }
}

CheckRunner::Slot CheckRunner::slot(const Check& check, bool only_if_cut_short) const {
  AnyCheckKind state = check_state(check.kind);
  return {check, *check_kind(check.kind), window_of(scenario_, check.move), std::move(state), 0.0, only_if_cut_short};
}

void CheckRunner::add(const TraceRow& row) {
  for (std::vector<Slot>* slots : {&slots_, &sweep_saturation_})
    for (Slot& s : *slots) {
      if (s.kind.scope == CheckScope::move) {
        if (row.t < s.window.start || row.t > s.window.end) continue; // outside the move's window: nothing to take
        if (row.reference_fresh) s.fresh_rows += 1.0;
      }
      if (!takes(s.kind.rows, s.window, row)) continue;
      std::visit(
          [&]<class Kind>(Kind& kind) {
            if constexpr (TakesRows<Kind>) kind.add(s.check, s.window, row);
          },
          s.state);
    }
}

CheckResult CheckRunner::judge(const Slot& slot, const CheckEvidence& evidence) const {
  CheckResult r;
  r.check = slot.check;
  r.name = (slot.check.move > 0 ? "move " + std::to_string(slot.check.move) + ": " : std::string()) + slot.check.kind;
  if (slot.kind.scope == CheckScope::move && slot.fresh_rows == 0.0) {
    r.value = NAN;
    r.message = "no controller status recorded during the move";
    return r;
  }
  Judgement j = std::visit([&](const auto& kind) { return kind.judge(slot.check, slot.window, evidence); }, slot.state);
  r.value = j.value;
  r.passed = j.passed;
  r.message = std::move(j.message);
  r.at = j.at;
  if (!r.passed && std::isfinite(r.at)) r.message += "; " + when(scenario_, r.at);
  return r;
}

std::vector<CheckResult> CheckRunner::finished(double now) const {
  std::vector<CheckResult> results;
  const RunCounts none;
  for (const Slot& s : slots_)
    if (s.check.move > 0 && s.window.end <= now) results.push_back(judge(s, {none, {}}));
  return results;
}

std::string CheckRunner::so_far(double now) const {
  const std::vector<CheckResult> done = finished(now);
  if (scenario_.sweep) {
    // The steps whose judged move has ended, in the order they ran (longest T first); the first failure ends the
    // search.
    std::vector<SweepStep> steps = sweep_steps(done);
    const auto ended = std::count_if(sweep_saturation_.begin(), sweep_saturation_.end(),
                                     [&](const Slot& s) { return s.window.end <= now; });
    steps.resize(static_cast<size_t>(ended));
    std::string text = check_message("sweep: %.0f of %.0f T run", static_cast<double>(ended),
                                     static_cast<double>(scenario_.sweep->durations.size()));
    const auto failure = std::find_if(steps.begin(), steps.end(), [](const SweepStep& s) { return !s.passed; });
    if (failure != steps.begin()) text += check_message(", T = %.3f s passes", std::prev(failure)->duration);
    if (failure != steps.end()) text += check_message(", T = %.3f s fails (", failure->duration) + failure->why + ")";
    return text;
  }
  if (done.empty()) return "no per-move check has ended yet";
  const auto failed = std::find_if(done.begin(), done.end(), [](const CheckResult& c) { return !c.passed; });
  const auto passing = std::count_if(done.begin(), done.end(), [](const CheckResult& c) { return c.passed; });
  return check_message("checks so far: %.0f of %.0f pass", static_cast<double>(passing),
                       static_cast<double>(done.size())) +
         (failed == done.end() ? "" : " (" + failed->name + ": " + failed->message + ")");
}

std::vector<SweepStep> CheckRunner::sweep_steps(const std::vector<CheckResult>& checks) const {
  std::vector<SweepStep> steps;
  if (!scenario_.sweep) return steps;
  const RunCounts none;
  for (size_t k = 0; k < scenario_.sweep->durations.size(); ++k) {
    SweepStep step;
    step.duration = scenario_.sweep->durations[k];
    step.move = scenario_.sweep->judged_moves[k];
    step.passed = true;
    for (const CheckResult& c : checks)
      if (c.check.probe && c.check.move == step.move && !c.passed) {
        step.passed = false;
        step.why += (step.why.empty() ? "" : "; ") + c.check.kind + ": " + c.message;
      }
    step.saturated_fraction = judge(sweep_saturation_[k], {none, {}}).value;
    steps.push_back(step);
  }
  return steps;
}

std::vector<CheckResult> CheckRunner::results(const RunCounts& counts, bool cut_short) const {
  std::vector<CheckResult> results;
  for (const Slot& s : slots_)
    if (cut_short || !s.only_if_cut_short) results.push_back(judge(s, {counts, {}}));
  if (!scenario_.sweep) return results;
  const Sweep& sweep = *scenario_.sweep;
  const std::vector<SweepStep> steps = sweep_steps(results);
  Check verdict;
  verdict.kind = SweepShortestDuration::kind.name;
  verdict.limits.at_least = sweep.shortest_at_least;
  verdict.limits.at_most = sweep.shortest_at_most;
  CheckResult& r = results.emplace_back(judge(slot(verdict), {counts, steps}));
  r.name =
      check_message(sweep.inflation ? "shortest T, inflation %.1f -> %.1f mm" : "shortest T, deflation %.1f -> %.1f mm",
                    (sweep.inflation ? sweep.low : sweep.high) * 1e3, (sweep.inflation ? sweep.high : sweep.low) * 1e3);
  return results;
}

CheckSpan check_span(const Scenario& scenario, const Check& check) {
  const CheckWindow w = window_of(scenario, check.move);
  return {w.start, w.end};
}

void skip_checks_after(const Scenario& scenario, double cut_at, const std::string& cause,
                       std::vector<CheckResult>& checks) {
  for (CheckResult& c : checks) {
    const double end = check_span(scenario, c.check).to;
    if (check_kind(c.check.kind)->judged_after_cut || end <= cut_at) continue;
    c.skipped = check_message("not judged: the run stopped at t = %.3f s, before the span this check looks at ended "
                              "(t = %.3f s): ",
                              cut_at, end) +
                cause;
  }
}

void skip_checks_during_stall(const Scenario& scenario, double stall_at, std::vector<CheckResult>& checks) {
  const auto stall = std::find_if(checks.begin(), checks.end(), [](const CheckResult& c) {
    return c.check.kind == RigResponsive::kind.name && !c.passed;
  });
  if (stall == checks.end()) return;
  for (CheckResult& c : checks) {
    const CheckSpan span = check_span(scenario, c.check);
    if (c.check.move == 0 || !c.skipped.empty() || stall_at < span.from || stall_at > span.to) continue;
    c.skipped = "not judged: the rig stalled during the span this check looks at (testcase 'rig_responsive'): " +
                stall->message;
  }
}

namespace {
/// A limit as a scenario writes it, with the unit of its kind ("1": a count or a fraction, none shown).
std::string limit_fields(const CheckKind& kind) {
  const std::string unit = kind.unit == "1" ? "" : " (" + std::string(kind.unit) + ")";
  switch (kind.limit) {
  case CheckLimit::below:
  case CheckLimit::at_most: return "`below`" + unit;
  case CheckLimit::range: return "`range: [min, max]`" + unit;
  case CheckLimit::expected: return "`expected: true/false`";
  case CheckLimit::below_or_above: return "`below` or `above`" + unit;
  }
  return "?";
}
} // namespace

std::string check_kinds_markdown() {
  const auto table = [](CheckScope scope) {
    std::string out = "| check | fields | passes when |\n|---|---|---|\n";
    for (const CheckKind& kind : check_kinds) {
      if (kind.scope != scope || !kind.written) continue;
      std::string passes_when;
      for (const char c : kind.passes_when) passes_when += c == '|' ? "\\|" : std::string(1, c);
      out += "| `" + std::string(kind.name) + "` | " + limit_fields(kind) +
             (kind.parameters.empty() ? "" : ", " + std::string(kind.parameters)) + " | " + passes_when + " |\n";
    }
    return out;
  };
  return "Per move (`move: K`, 1-based; the move's window runs from its start to the next move's start or the end; "
         "\"after the move\" runs from the end of its transition to the end of the window):\n\n" +
         table(CheckScope::move) + "\nWhole run:\n\n" + table(CheckScope::run);
}

} // namespace pta::harness
