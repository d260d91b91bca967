#pragma once
// The frames of a recorded log, whichever tool wrote it, its format told by its content (never by the file's name):
// candump -l and this project's frames.log (a direction flag at the end of a line allowed, as asc2log and python-can
// write it), Vector ASC (the text format: absolute or relative stamps, hexadecimal or decimal ids, Rx and Tx), and
// PEAK TRC (versions 1.x and 2.x). docs/recording-file.md lists them with their tests.

#include "protocol/log/candump_log.hpp"

#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pta::protocol {

enum class FrameLogFormat { candump, vector_asc, peak_trc, vector_blf };

[[nodiscard]] const char* to_string(FrameLogFormat format);

class FrameLogReader {
public:
  /// The format a log's first non-empty line starts, or nullopt (a CSV file, say). A Vector BLF file ("LOGG")
  /// counts as one, so that the reader refuses it by name.
  [[nodiscard]] static std::optional<FrameLogFormat> tell(std::string_view first_line);
  /// Looks at the first lines of `in` for its format; throws std::runtime_error naming `path` and the format's want
  /// when it is none of them.
  FrameLogReader(std::istream& in, std::string path);
  /// The next frame of any kind (FrameKind; its time as the log stamps it: epoch time or from the start of the
  /// measurement, in whole us); nullopt at the end. Lines that are events other than frames (ASC's "Start of
  /// measurement", status lines; TRC's warnings and events) are skipped. Throws std::runtime_error "PATH:LINE: why"
  /// for a line of the format that it cannot read.
  [[nodiscard]] std::optional<LogEntry> next();
  [[nodiscard]] FrameLogFormat format() const { return format_; }
  /// The line of the last frame returned, 1-based, for messages.
  [[nodiscard]] size_t line() const { return line_; }

private:
  [[nodiscard]] bool read_line();
  [[noreturn]] void fail(const std::string& why) const;
  [[nodiscard]] std::optional<LogEntry> asc_frame();
  [[nodiscard]] std::optional<LogEntry> trc_frame();

  std::istream& in_;
  std::string path_;
  FrameLogFormat format_ = FrameLogFormat::candump;
  std::string text_; ///< the current line
  size_t line_ = 0;
  std::optional<std::string> pending_; ///< a line read while telling the format, not yet returned
  // Vector ASC
  bool asc_decimal_ids_ = false, asc_relative_ = false;
  double asc_last_time_ = 0.0;
  // PEAK TRC
  int trc_major_ = 1;
  std::vector<std::string> trc_columns_; ///< 2.x: $COLUMNS (N O T B I d R L D ...), or 2.0's default
};

} // namespace pta::protocol
