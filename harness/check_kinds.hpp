#pragma once
// The checks a scenario may name, declared once: what each looks at, how its limit is written, and the SI unit of its
// value and limit. The scenario reader, summary.json and the docs' table take them from here.

#include <algorithm>
#include <array>
#include <string_view>

namespace pta::harness {

enum class CheckScope {
  move, ///< one move's window (`move: N`, or each move of a sweep)
  run,  ///< the whole run
};

enum class CheckLimit {
  below,        ///< `below: X`, X > 0: the value must stay under X
  at_most,      ///< `below: X`, X >= 0: a count that may be 0 (deadline misses)
  range,        ///< `range: [LOW, HIGH]`: LOW <= value <= HIGH
  expected,     ///< `expected: true|false`: whether it happens (saturation)
  below_or_above, ///< `below: X` (at most) or `above: X` (at least)
};

struct CheckKind {
  std::string_view name;
  CheckScope scope;
  CheckLimit limit;
  std::string_view unit; ///< SI unit of the value and the limit; "1" for a count or a fraction
  std::string_view what; ///< one line for the docs
  bool written = true;   ///< a scenario may list it; false: the harness adds it (the sweep's verdict)
};

inline constexpr std::array check_kinds = {
    CheckKind{"max_tracking_error", CheckScope::move, CheckLimit::below, "m", "max |y_d - z| over the move's window"},
    CheckKind{"rms_tracking_error", CheckScope::move, CheckLimit::below, "m", "RMS of y_d - z over the move's window"},
    CheckKind{"max_pressure_error", CheckScope::move, CheckLimit::below, "Pa",
              "max |x3_d + integral - p_rel| over the move's window"},
    CheckKind{"saturated", CheckScope::move, CheckLimit::expected, "1",
              "fraction of the transition with the valve saturated"},
    CheckKind{"overshoot", CheckScope::move, CheckLimit::below_or_above, "m", "beyond the target after the transition"},
    CheckKind{"settle_time", CheckScope::move, CheckLimit::below, "s",
              "from the transition's end until z stays within `band` of the target"},
    CheckKind{"integrator_mean", CheckScope::move, CheckLimit::range, "Pa", "mean of the integral term once the reference rests"},
    CheckKind{"travel_within", CheckScope::run, CheckLimit::range, "m", "lowest and highest z of the run"},
    CheckKind{"pressure_below", CheckScope::run, CheckLimit::below, "Pa", "highest p_rel of the run"},
    CheckKind{"safe_state_within", CheckScope::run, CheckLimit::below, "s",
              "from the controller's stop until a sensor frame shows the valve closed"},
    CheckKind{"deadline_misses", CheckScope::run, CheckLimit::at_most, "1", "the emulator's missed real-time deadlines"},
    CheckKind{"sensor_frames_lost", CheckScope::run, CheckLimit::range, "1",
              "sensor frames the counter shows missing"},
    CheckKind{"rig_responsive", CheckScope::run, CheckLimit::below, "s",
              "longest wall time between two sensor frames (real time)"},
    CheckKind{"sweep_shortest_duration", CheckScope::run, CheckLimit::range, "s",
              "a sweep's verdict: the shortest T before the first failing one", false},
};

/// The declared kind of that name, or nullptr.
[[nodiscard]] inline const CheckKind* check_kind(std::string_view name) {
  const auto found = std::find_if(check_kinds.begin(), check_kinds.end(),
                                  [&](const CheckKind& k) { return k.name == name; });
  return found == check_kinds.end() ? nullptr : &*found;
}

} // namespace pta::harness
