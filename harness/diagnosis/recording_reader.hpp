#pragma once
// Recordings from files (docs/recording-file.md): a CSV with a header naming t_s, v, z_m and p_rel_Pa (signals.csv
// is one; bare t, z, p_rel too), or a candump log of the rig's bus (frames.log), its Sensor and ValveCommand frames
// decoded through pta.dbc.

#include "diagnose/recording.hpp"

#include <optional>
#include <string>

namespace pta::harness {

/// What a frame log held beside the rig's frames on the interface read: skipped and counted, for the diagnosis's
/// output.
struct FrameLogContent {
  std::string format;    ///< as protocol::to_string(FrameLogFormat) names it
  std::string interface; ///< the one whose Sensor and ValveCommand frames were read
  size_t error_frames = 0, remote_frames = 0, fd_frames = 0;
  size_t other_interface_frames = 0; ///< frames of the other interfaces (--interface)
};

struct RecordingFile {
  diagnose::Recording recording;
  std::optional<FrameLogContent> frame_log; ///< a frame log's; none for a CSV
};

/// Reads the recording at `path`: a frame log (candump, ASC, TRC) told by its first line, else a CSV. Of a frame
/// log, the rig's frames on `interface`; with `interface` empty, on the one interface that carries them (frames of
/// the rig's ids on two interfaces are refused, naming both). Throws diagnose::RecordingError (or std::runtime_error
/// from the CSV reader) naming the file, line and rule.
[[nodiscard]] RecordingFile read_recording(const std::string& path, const std::string& interface = "");

} // namespace pta::harness
