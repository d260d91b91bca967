#pragma once
// The one page every HTML report of the harness is written in (run, nightly index, qualify, diagnose, replay): its
// head, style sheet and plotting script (uPlot and harness/report/plot.js, inlined: a report is one file that works
// offline) once, so that the reports look alike and a change of style is one edit.

#include <string>
#include <string_view>

namespace pta::harness {

/// From <!DOCTYPE html> to the opened <body>, titled `title` (escaped). Classes: pass, fail, skip and yes (a verdict's
/// colour); a table of class "numbers" right-aligns every column but the first.
[[nodiscard]] std::string html_page_start(std::string_view title);

/// Closes what html_page_start opened.
inline constexpr std::string_view html_page_end = "</body></html>\n";

} // namespace pta::harness
