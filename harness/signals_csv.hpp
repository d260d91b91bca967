#pragma once
// signals.csv: one row per control period of a run's trace, each decoded column with the decimals that write its DBC
// step exactly and no more (docs/scenario-file.md).

#include "harness/trace.hpp"

#include <string>
#include <vector>

namespace pta::harness {

/// Writes the trace to `path` as a new file; throws std::runtime_error naming the file when it cannot be written.
void write_signals(const std::string& path, const std::vector<TraceRow>& trace);

} // namespace pta::harness
