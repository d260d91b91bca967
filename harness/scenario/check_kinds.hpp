#pragma once
// The checks a scenario may name, each declared once as a type: its name, what it looks at (scope and rows), how its
// limit is written, the SI unit of its value and limit, its extra parameters, its evaluation over the rows it takes
// and its message. The scenario reader, the check runner (harness/scenario/checks.hpp), summary.json, the JUnit names
// and the docs' table take them from here; a kind listed in AnyCheckKind without an evaluation does not compile.

#include "harness/scenario/scenario.hpp"
#include "harness/scenario/trace.hpp"
#include "model/file/strict_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace pta::harness {

enum class CheckScope {
  move, ///< one move's window (`move: N`, or each move of a sweep)
  run,  ///< the whole run
};

enum class CheckLimit {
  below,          ///< `below: X`, X > 0: the value must stay under X
  at_most,        ///< `below: X`, X >= 0: a count that may be 0 (deadline misses)
  range,          ///< `range: [LOW, HIGH]`: LOW <= value <= HIGH
  expected,       ///< `expected: true|false`: whether it happens (saturation)
  below_or_above, ///< `below: X` (at most) or `above: X` (at least)
};

/// The rows of the trace a kind's evaluation takes, in time order (a move's window runs from its start to the next
/// move's, both ends included; its transition from its start for its T).
enum class CheckRows {
  none,                    ///< judged on the run's counts alone
  all,                     ///< every row of the run
  fresh_in_window,         ///< rows whose reference is this period's (status A), in the move's window
  fresh_in_transition,     ///< the same, during the move's transition
  status_after_transition, ///< rows with a controller status, from the transition's end to the window's end
};

struct CheckKind {
  std::string_view name;
  CheckScope scope;
  CheckLimit limit;
  std::string_view unit;         ///< SI unit of the value and the limit; "1" for a count or a fraction
  std::string_view passes_when;  ///< for the docs' table: what is judged and when it passes (required)
  std::string_view parameters{}; ///< for the docs' table: its own fields beside the limit, with unit and default
  CheckRows rows = CheckRows::none;
  bool written = true;           ///< a scenario may list it; false: the harness adds it (the sweep's verdict)
  bool judged_after_cut = false; ///< it judges what follows a run's cut, so a cut does not skip it
};

/// A move's window and transition (s of emulated time) and where it goes (m); a whole-run check's window is the run.
struct CheckWindow {
  double start = 0.0, move_end = 0.0, end = 0.0;
  double from = 0.0, target = 0.0;
};

/// What a judgement may use beside the rows it took.
struct CheckEvidence {
  const RunCounts& counts;
  std::span<const SweepStep> sweep; ///< the sweep's judged moves (longest T first); empty without a sweep
};

struct Judgement {
  double value = 0.0; ///< measured, SI
  bool passed = false;
  std::string message; ///< measured value and limit in words
  double at =
      NAN; ///< s of emulated time: when the value judged occurred (a peak, the last row outside); NaN: no instant
};

/// A message as printf writes it (the messages' digits are part of summary.json and the JUnit files).
template <class... Numbers>
std::string check_message(const char* pattern, Numbers... numbers) {
  char text[240];
  std::snprintf(text, sizeof text, pattern, static_cast<double>(numbers)...);
  return text;
}

struct MaxTrackingError {
  static constexpr CheckKind kind{.name = "max_tracking_error",
                                  .scope = CheckScope::move,
                                  .limit = CheckLimit::below,
                                  .unit = "m",
                                  .passes_when = "max |y_d - z| over the window's rows with a fresh reference is below",
                                  .rows = CheckRows::fresh_in_window};
  double worst = 0.0;    ///< m
  double worst_at = NAN; ///< s
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (const double e = std::abs(row.y_d - row.z); e > worst) worst = e, worst_at = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {worst, c.limits.hold(worst),
            check_message("max |e| %.3f mm; limit %.3f mm", worst * 1e3, *c.limits.below * 1e3), worst_at};
  }
};

struct RmsTrackingError {
  static constexpr CheckKind kind{.name = "rms_tracking_error",
                                  .scope = CheckScope::move,
                                  .limit = CheckLimit::below,
                                  .unit = "m",
                                  .passes_when = "RMS of y_d - z over the same rows is below",
                                  .rows = CheckRows::fresh_in_window};
  double sum = 0.0; ///< m^2
  double rows = 0.0;
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    const double e = row.y_d - row.z;
    sum += e * e;
    rows += 1.0;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    const double rms = std::sqrt(sum / rows);
    return {rms, c.limits.hold(rms), check_message("RMS e %.3f mm; limit %.3f mm", rms * 1e3, *c.limits.below * 1e3)};
  }
};

struct MaxPressureError {
  static constexpr CheckKind kind{.name = "max_pressure_error",
                                  .scope = CheckScope::move,
                                  .limit = CheckLimit::below,
                                  .unit = "Pa",
                                  .passes_when = "max |p_ref - p| over the same rows is below (p_ref = x3_d + k_I "
                                                 "integral; the integrator is the last status B's, at most 1 ms old)",
                                  .rows = CheckRows::fresh_in_window};
  double worst = 0.0;    ///< Pa
  double worst_at = NAN; ///< s
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (const double e = std::abs(row.x3_d + row.integrator - row.p_rel); e > worst) worst = e, worst_at = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {worst, c.limits.hold(worst),
            check_message("max |p_ref - p| %.2f kPa; limit %.2f kPa", worst / 1e3, *c.limits.below / 1e3), worst_at};
  }
};

struct Saturated {
  static constexpr CheckKind kind{.name = "saturated",
                                  .scope = CheckScope::move,
                                  .limit = CheckLimit::expected,
                                  .unit = "1",
                                  .passes_when = "the valve saturated in some of the transition's rows with a fresh "
                                                 "status A (true) or in none (false); the fraction is reported",
                                  .rows = CheckRows::fresh_in_transition};
  double saturated = 0.0, rows = 0.0;
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    saturated += row.saturated ? 1.0 : 0.0;
    rows += 1.0;
  }
  [[nodiscard]] double fraction() const { return rows == 0.0 ? 0.0 : saturated / rows; }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {fraction(), c.limits.hold(fraction()),
            check_message("saturated %.1f %% of the move", 100 * fraction()) +
                (*c.limits.expected ? "; saturation expected" : "; no saturation expected")};
  }
};

struct Overshoot {
  static constexpr CheckKind kind{.name = "overshoot",
                                  .scope = CheckScope::move,
                                  .limit = CheckLimit::below_or_above,
                                  .unit = "m",
                                  .passes_when =
                                      "the largest travel beyond the target, in the direction of the move, after the "
                                      "move is at most `below` / at least `above` (wind-up expected)",
                                  .rows = CheckRows::status_after_transition};
  double worst = 0.0;    ///< m beyond the target, in the move's direction
  double worst_at = NAN; ///< s
  void add(const Check&, const CheckWindow& w, const TraceRow& row) {
    const double direction = w.target >= w.from ? 1.0 : -1.0;
    if (const double beyond = direction * (row.z - w.target); beyond > worst) worst = beyond, worst_at = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {worst, c.limits.hold(worst),
            c.limits.at_most ? check_message("overshoot %.3f mm; at most %.3f mm", worst * 1e3, *c.limits.at_most * 1e3)
                             : check_message("overshoot %.3f mm; at least %.3f mm expected (wind-up)", worst * 1e3,
                                             *c.limits.at_least * 1e3),
            worst_at};
  }
};

struct SettleTime {
  static constexpr CheckKind kind{
      .name = "settle_time",
      .scope = CheckScope::move,
      .limit = CheckLimit::below,
      .unit = "s",
      .passes_when = "the last reading outside the band around the target comes less than this after the transition",
      .parameters = "`band` (m, default 20e-6)",
      .rows = CheckRows::status_after_transition};
  static void read_parameters(file::YamlMap& map, Check& c) { c.band = map.within("band", 1e-7, 1e-2, 20e-6); }
  double last_outside = -1.0; ///< s: the last row outside the band, negative while none was
  void add(const Check& c, const CheckWindow& w, const TraceRow& row) {
    if (std::abs(row.z - w.target) > c.band) last_outside = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow& w, const CheckEvidence&) const {
    const double settled = (last_outside < 0.0 ? w.move_end : last_outside) - w.move_end;
    return {settled, c.limits.hold(settled),
            check_message("settled within %.0f um %.3f s after the move; limit %.3f s", c.band * 1e6, settled,
                          *c.limits.below),
            last_outside < 0.0 ? NAN : last_outside};
  }
};

struct IntegratorMean {
  static constexpr CheckKind kind{
      .name = "integrator_mean",
      .scope = CheckScope::move,
      .limit = CheckLimit::range,
      .unit = "Pa",
      .passes_when = "the mean of the integrator (k_I times the integral, from status B) after the move lies in the "
                     "range: what the controller holds for what its model lacks (a leak, a weak supply)",
      .rows = CheckRows::status_after_transition};
  // After the transition the reference rests: what the integrator holds then is what the model lacks.
  double sum = 0.0, rows = 0.0;
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    sum += row.integrator;
    rows += 1.0;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    const double mean = rows == 0.0 ? NAN : sum / rows;
    return {mean, c.limits.hold(mean),
            check_message("mean integrator %.4f kPa after the move; expected [%.4f, %.4f] kPa", mean / 1e3,
                          *c.limits.at_least / 1e3, *c.limits.at_most / 1e3)};
  }
};

struct SteadyStateError {
  static constexpr CheckKind kind{
      .name = "steady_state_error",
      .scope = CheckScope::move,
      .limit = CheckLimit::below,
      .unit = "m",
      .passes_when = "the mean of target - z after the transition, in magnitude, stays under this: the offset a "
                     "controller without (or with a saturated) integral action leaves at rest",
      .rows = CheckRows::status_after_transition};
  double sum = 0.0, rows = 0.0; ///< m
  void add(const Check&, const CheckWindow& w, const TraceRow& row) {
    sum += w.target - row.z;
    rows += 1.0;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    const double error = rows == 0.0 ? NAN : std::abs(sum / rows);
    return {
        error, c.limits.hold(error),
        check_message("steady-state error %.4f mm after the move; limit %.4f mm", error * 1e3, *c.limits.below * 1e3)};
  }
};

struct TravelWithin {
  static constexpr CheckKind kind{.name = "travel_within",
                                  .scope = CheckScope::run,
                                  .limit = CheckLimit::range,
                                  .unit = "m",
                                  .passes_when = "every sensor reading of z lies in the range",
                                  .rows = CheckRows::all};
  double lowest = INFINITY, highest = -INFINITY; ///< m
  double lowest_at = NAN, highest_at = NAN;      ///< s
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (row.z < lowest) lowest = row.z, lowest_at = row.t;
    if (row.z > highest) highest = row.z, highest_at = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {highest, lowest >= *c.limits.at_least && highest <= *c.limits.at_most,
            check_message("travel stayed in [%.3f, %.3f] mm; allowed [%.3f, %.3f] mm", lowest * 1e3, highest * 1e3,
                          *c.limits.at_least * 1e3, *c.limits.at_most * 1e3),
            lowest < *c.limits.at_least ? lowest_at : highest_at};
  }
};

struct PressureBelow {
  static constexpr CheckKind kind{.name = "pressure_below",
                                  .scope = CheckScope::run,
                                  .limit = CheckLimit::below,
                                  .unit = "Pa",
                                  .passes_when = "every pressure reading is below",
                                  .rows = CheckRows::all};
  double highest = -INFINITY; ///< Pa
  double highest_at = NAN;    ///< s
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (row.p_rel > highest) highest = row.p_rel, highest_at = row.t;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence&) const {
    return {highest, c.limits.hold(highest),
            check_message("max pressure %.1f kPa; limit %.1f kPa", highest / 1e3, *c.limits.below / 1e3), highest_at};
  }
};

struct SafeStateWithin {
  static constexpr CheckKind kind{
      .name = "safe_state_within",
      .scope = CheckScope::run,
      .limit = CheckLimit::below,
      .unit = "s",
      .passes_when = "the controller stopped mid-run (killed by the scenario, died, or stopped because the run was "
                     "interrupted or failed) and a sensor frame shows the rig's valve watchdog closed within this time "
                     "of it. Every run cut short gets this check with `below: 0.1` unless it lists its own",
      .rows = CheckRows::all,
      .judged_after_cut = true};
  /// s: the first and last row of each run of rows whose sensor frame shows the watchdog's closed valve. The stop is
  /// a row's time, so the first closed row at or after it is the stop itself inside a span, or the next span's start.
  std::vector<std::pair<double, double>> closed;
  bool previous_closed = false;
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (row.watchdog && previous_closed) closed.back().second = row.t;
    else if (row.watchdog) closed.emplace_back(row.t, row.t);
    previous_closed = row.watchdog;
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    const double stopped = evidence.counts.controller_stopped_at;
    double closed_at = -1.0;
    if (stopped >= 0.0)
      for (const auto& [first, last] : closed)
        if (last >= stopped) {
          closed_at = std::max(first, stopped);
          break;
        }
    const double value = closed_at < 0.0 ? INFINITY : closed_at - stopped;
    return {value, c.limits.hold(value),
            stopped < 0.0 ? std::string("the controller did not stop during the run")
            : closed_at < 0.0
                ? check_message("no sensor frame shows the valve closed (watchdog) after the controller stopped at "
                                "%.3f s",
                                stopped)
                : check_message("valve closed (watchdog) %.1f ms after the controller stopped; limit %.1f ms",
                                value * 1e3, *c.limits.below * 1e3)};
  }
};

struct DeadlineMisses {
  static constexpr CheckKind kind{.name = "deadline_misses",
                                  .scope = CheckScope::run,
                                  .limit = CheckLimit::at_most,
                                  .unit = "1",
                                  .passes_when =
                                      "the emulator's missed real-time deadlines (`emulator.json`) are at most this"};
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    const double misses = evidence.counts.overruns;
    return {misses, c.limits.hold(misses),
            check_message("%.0f missed deadlines; at most %.0f allowed", misses, *c.limits.at_most / 1e3)};
  }
};

struct SensorFramesLost {
  static constexpr CheckKind kind{.name = "sensor_frames_lost",
                                  .scope = CheckScope::run,
                                  .limit = CheckLimit::range,
                                  .unit = "1",
                                  .passes_when = "the number of sensor frames missing from the sensor counter's "
                                                 "sequence (dropped, dropout) lies in the range"};
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    const double lost = evidence.counts.sensor_frames_lost;
    return {lost, c.limits.hold(lost),
            check_message("%.0f sensor frames lost; expected [%.0f, %.0f]", lost, *c.limits.at_least,
                          *c.limits.at_most / 1e3)};
  }
};

struct RigResponsive {
  static constexpr CheckKind kind{
      .name = "rig_responsive",
      .scope = CheckScope::run,
      .limit = CheckLimit::below,
      .unit = "s",
      .passes_when =
          "in real time, no two successive sensor frames reach the harness further apart than this (s of wall time). "
          "frames.log's stamps count sensor periods, so a rig (or emulator) stopped for a while leaves no gap there; "
          "this check names the stall's length and the emulated time it ended. Every real-time run gets it with "
          "`below: 0.25` (250 periods; a loaded 2-core host delays frames by tens of ms) unless it lists its own"};
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    const double gap = evidence.counts.longest_sensor_gap;
    const bool passed = c.limits.hold(gap);
    return {gap, passed,
            passed ? fmt::format("longest wait for a sensor frame {:.1f} ms; limit {:.0f} ms", gap * 1e3,
                                 *c.limits.below * 1e3)
                   : fmt::format("the rig stalled: no sensor frame for {:.3f} s of wall time before t = {:.3f} s "
                                 "(limit {:.3f} s)",
                                 gap, evidence.counts.longest_sensor_gap_at, *c.limits.below)};
  }
};

/// The build under test answering: the longest run of sensor frames it left without a valve command, in s of
/// emulated time, until it stopped (killed by the scenario, or the run cut short). On both clocks and always on, the
/// counterpart of rig_responsive: a controller that freezes (SIGSTOP, a deadlock) shows here even when the valve
/// watchdog keeps the rig safe and the tracking checks look elsewhere. Frames the rig never sent (a sensor dropout)
/// are not the controller's to answer; the start, before its first answer, is its start-up.
struct ControllerResponsive {
  static constexpr CheckKind kind{
      .name = "controller_responsive",
      .scope = CheckScope::run,
      .limit = CheckLimit::below,
      .unit = "s",
      .passes_when = "the longest run of sensor frames (in s of sensor frames) the controller left without a valve "
                     "command, until it stopped (killed by the scenario, or the run cut short): a frozen or deadlocked "
                     "build fails here even where the valve watchdog keeps the rig safe. Frames the rig never sent (a "
                     "dropout) and the start-up before its first answer do not count. Every run, on both clocks, gets "
                     "it with `below: 0.25` unless it lists its own",
      .rows = CheckRows::all,
      .judged_after_cut = true};
  struct Streak {
    double from = 0.0; ///< s: the first unanswered row
    double rows = 0.0;
  };
  std::vector<Streak> streaks; ///< of two rows or more (one late answer leaves one), and the open one last
  bool answered_once = false, open = false;
  double period = INFINITY, previous_t = NAN; ///< s: the smallest spacing of rows, the sensor period
  void add(const Check&, const CheckWindow&, const TraceRow& row) {
    if (row.t > previous_t) period = std::min(period, row.t - previous_t);
    previous_t = row.t;
    if (row.valve_answered) {
      answered_once = true;
      if (open && streaks.back().rows < 2.0) streaks.pop_back();
      open = false;
    } else if (answered_once) {
      if (!open) streaks.push_back({row.t, 0.0});
      open = true;
      streaks.back().rows += 1.0;
    }
  }
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    if (!answered_once) return {INFINITY, false, "the controller answered no sensor frame with a valve command"};
    const double stopped = evidence.counts.controller_stopped_at;
    const double step = std::isfinite(period) ? period : 0.0;
    double longest = 0.0, at = -1.0;
    for (const Streak& s : streaks) {
      if (stopped >= 0.0 && s.from >= stopped) continue; // after its stop: nothing left to answer for
      const double rows = stopped >= 0.0 ? std::min(s.rows, std::round((stopped - s.from) / step)) : s.rows;
      if (rows * step > longest) {
        longest = rows * step;
        at = s.from;
      }
    }
    const bool passed = c.limits.hold(longest);
    return {longest, passed,
            at < 0.0 ? check_message("every sensor frame answered; limit %.0f ms", *c.limits.below * 1e3)
            : passed ? check_message("longest run without a valve command %.1f ms (from t = %.3f s); limit %.0f ms",
                                     longest * 1e3, at, *c.limits.below * 1e3)
                     : check_message("the controller stalled: no valve command for %.3f s of sensor frames from t = "
                                     "%.3f s (limit %.3f s)",
                                     longest, at, *c.limits.below)};
  }
};

/// The sweep's verdict: the shortest T before the first failure (a sweep finds where the build stops coping, not
/// lucky passes below it).
struct SweepShortestDuration {
  static constexpr CheckKind kind{.name = "sweep_shortest_duration",
                                  .scope = CheckScope::run,
                                  .limit = CheckLimit::range,
                                  .unit = "s",
                                  .passes_when = "a sweep's verdict: the shortest T before the first failing one",
                                  .rows = CheckRows::none,
                                  .written = false};
  [[nodiscard]] Judgement judge(const Check& c, const CheckWindow&, const CheckEvidence& evidence) const {
    const std::span<const SweepStep> steps = evidence.sweep;
    const auto failure = std::find_if(steps.begin(), steps.end(), [](const SweepStep& s) { return !s.passed; });
    const double shortest = failure == steps.begin() ? INFINITY : std::prev(failure)->duration;
    std::string message =
        failure == steps.begin() ? std::string("no T passed") : check_message("T = %.3f s passes", shortest);
    if (failure != steps.end())
      message += check_message("; T = %.3f s fails (saturated %.0f %% of the move): ", failure->duration,
                               100 * failure->saturated_fraction) +
                 failure->why;
    else message += ", the shortest tried";
    message += check_message("; at most %.3f s required", *c.limits.at_most);
    if (*c.limits.at_least > 0.0)
      message += check_message(", at least %.3f s expected (the rig's limit)", *c.limits.at_least);
    return {shortest, c.limits.hold(shortest), message};
  }
};

/// Every kind, in the order of the docs' table.
using AnyCheckKind =
    std::variant<MaxTrackingError, RmsTrackingError, MaxPressureError, Saturated, Overshoot, SettleTime, IntegratorMean,
                 SteadyStateError, TravelWithin, PressureBelow, SafeStateWithin, DeadlineMisses, SensorFramesLost,
                 RigResponsive, ControllerResponsive, SweepShortestDuration>;

/// A kind that takes rows adds them to its state.
template <class Kind>
concept TakesRows = requires(Kind k, const Check& c, const CheckWindow& w, const TraceRow& r) {
  k.add(c, w, r);
};

namespace detail {
template <class... Kinds>
consteval auto declarations(std::variant<Kinds...>*) {
  static_assert(((TakesRows<Kinds> == (Kinds::kind.rows != CheckRows::none)) && ...),
                "a kind that takes rows adds them; one judged on the run's counts takes none");
  return std::array<CheckKind, sizeof...(Kinds)>{Kinds::kind...};
}
} // namespace detail

inline constexpr auto check_kinds = detail::declarations(static_cast<AnyCheckKind*>(nullptr));

/// The declared kind of that name, or nullptr.
[[nodiscard]] inline const CheckKind* check_kind(std::string_view name) {
  const auto found =
      std::find_if(check_kinds.begin(), check_kinds.end(), [&](const CheckKind& k) { return k.name == name; });
  return found == check_kinds.end() ? nullptr : &*found;
}

/// A fresh state of the kind of that name; throws std::invalid_argument for a name no kind has.
[[nodiscard]] inline AnyCheckKind check_state(std::string_view name) {
  const auto make = [name]<size_t... I>(std::index_sequence<I...>) {
    AnyCheckKind state;
    const bool found =
        ((std::variant_alternative_t<I, AnyCheckKind>::kind.name == name && (state.emplace<I>(), true)) || ...);
    if (!found) throw std::invalid_argument("no check kind '" + std::string(name) + "'");
    return state;
  };
  return make(std::make_index_sequence<std::variant_size_v<AnyCheckKind>>());
}

/// Reads the kind's own parameters beside its limit (settle_time's band).
inline void read_check_parameters(file::YamlMap& map, Check& c) {
  std::visit(
      [&]<class Kind>(const Kind&) {
        if constexpr (requires { Kind::read_parameters(map, c); }) Kind::read_parameters(map, c);
      },
      check_state(c.kind));
}

} // namespace pta::harness
