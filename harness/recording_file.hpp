#pragma once
// Recordings from files (docs/recording-file.md): a CSV with a header naming t_s, v, z_m and p_rel_Pa (signals.csv
// is one; bare t, z, p_rel too), or a candump log of the rig's bus (frames.log), its Sensor and ValveCommand frames
// decoded through pta.dbc.

#include "diagnose/recording.hpp"

#include <string>

namespace pta::harness {

/// Reads the recording at `path`, a candump log when its first line starts with '(' and a CSV otherwise. Throws
/// diagnose::RecordingError (or std::runtime_error from the CSV reader) naming the file, line and rule.
[[nodiscard]] diagnose::Recording read_recording(const std::string& path);

} // namespace pta::harness
