#pragma once
// pta-harness nightly --history DIR: each night's summaries kept in DIR, every check's value over the nights, and a
// drift warning for a value that moved beyond its own spread while still inside its limit (docs/nightly.md).

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pta::harness {

/// One check of one scenario over the nights kept, oldest first.
struct CheckHistory {
  std::string scenario, check, unit;
  std::vector<std::string> nights;                ///< the nights' folder names (UTC start times)
  std::vector<double> started_at;                 ///< s since the epoch: each night's run of the scenario
  std::vector<double> values;                     ///< the check's value each night, in `unit`
  std::optional<double> below, at_least, at_most; ///< its limit the last night it ran, in `unit`
  bool run_tonight = false;
  std::string drift; ///< why tonight's value is beyond its spread; empty when it is not
};

/// Nights before tonight a check needs for its spread to judge tonight's value.
inline constexpr size_t nights_for_drift = 2;

/// Tonight's value against the nights before (oldest first): beyond their mean by more than 3 standard deviations
/// (and a relative 1e-9, the text's rounding), in words with the values as people read them
/// (harness/report/readable.hpp, at the scale `scale`); "" within it or with fewer than nights_for_drift before.
[[nodiscard]] std::string drift_of(const std::vector<double>& before, double tonight, const std::string& unit,
                                   double scale);

/// Copies tonight's summary.json of each scenario (name and path; a path that does not exist is left out) into
/// DIR/NIGHT/NAME.json, NIGHT the UTC start time; then reads every night kept in DIR and returns each check's values
/// over them, with its drift. Throws std::runtime_error naming the file when DIR or a kept summary cannot be read or
/// written.
[[nodiscard]] std::vector<CheckHistory> keep_night(const std::string& dir, double started_at,
                                                   const std::vector<std::pair<std::string, std::string>>& summaries);

/// The index's history section: each check's value over the nights (dates on the axis, its limit drawn, values in the
/// unit that suits its limit), the drifting ones first and flagged, the ones not run tonight marked.
[[nodiscard]] std::string history_html(const std::vector<CheckHistory>& history);

} // namespace pta::harness
