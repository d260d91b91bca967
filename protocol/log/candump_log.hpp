#pragma once
// The candump log format (candump -l / -L, canplayer, python-can CanutilsLogReader), one frame per line:
//
//   (1436509053.249713) vcan0 123#DEADBEEF      standard id: 3 hex digits, data: 2 hex digits per byte
//   (0.001000) vcan0 00000123#                  extended id: 8 hex digits; no data
//   (0.002000) vcan0 123#R                      remote request
//   (0.003000) can0 20000080#0000000000000000   error frame: CAN_ERR_FLAG (0x20000000) in an extended id
//   (0.004000) can0 123##1DEADBEEF              CAN FD: '##', a flags digit, up to 64 data bytes
//
// The timestamp has exactly 6 decimals. One writer and one reader, shared by recording and replay.

#include "common/file_output.hpp"
#include "protocol/codec.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pta::protocol {

/// What a logged line carries: a data frame (the only kind the rig's protocol sends), a remote request, an error
/// frame or a CAN FD frame. Readers return every kind, so that what reads a log can count what it skips.
enum class FrameKind { data, remote, error, fd };

struct LogEntry {
  std::int64_t time_us = 0; ///< us (epoch or emulated time), whole as logs stamp them: a difference is exact
  std::string interface;
  CanFrame frame; ///< data frames: the frame; remote: its id; error and CAN FD: nothing read
  FrameKind kind = FrameKind::data;
  [[nodiscard]] double seconds() const { return static_cast<double>(time_us) * 1e-6; }
};

/// s: the latest timestamp the log and socketcand formats carry here (the year 2286 as epoch time). Readers refuse
/// later ones. A double holds its microseconds exactly below 2^31 s (2038); up to here within 2 us.
inline constexpr double max_timestamp = 1e10;

/// SECONDS.MICROSECONDS with exactly 6 decimals, as candump and socketcand write times; a time outside
/// [0, max_timestamp] (or NaN) is written as the nearer end (0 for NaN).
[[nodiscard]] std::string format_timestamp(double time);

/// One log line without the newline.
[[nodiscard]] std::string format_log_line(double time, std::string_view interface, const CanFrame& frame);

/// Parses one line; nullopt with `error` set when it is not a candump log line.
[[nodiscard]] std::optional<LogEntry> parse_log_line(std::string_view line, std::string* error = nullptr);

/// Writes lines to a new file, buffered and flushed often, so that a crash of the writer loses little: PATH.partial
/// until close() puts it in place as PATH (common/file_output).
class LogWriter {
public:
  /// Lines of the bus `interface` (a recording is of one bus), each stamped `time_origin` + the time written: with the
  /// run's start as epoch time (s) the stamps are absolute, as candump -l writes them and log2asc expects. Throws
  /// std::runtime_error naming the path when it cannot be opened. With Encoding::gzip the file is compressed.
  LogWriter(const std::string& path, std::string_view interface, double time_origin = 0.0,
            common::Encoding encoding = common::Encoding::plain);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;
  /// Buffered; the file is flushed at least every `flush_interval` of wall time and when the writer closes, so a
  /// process that dies leaves at most that much unwritten, without one system call per frame.
  void write(double time, const CanFrame& frame);
  static constexpr std::chrono::milliseconds flush_interval{100};
  /// "PATH: writing failed: REASON" once a write to the file failed (a full disk), "" before; the lines written
  /// until then stay in the file, later ones are not written.
  [[nodiscard]] const std::string& error() const { return file_.error(); }
  /// Hands the buffered lines to the file now.
  void flush();
  /// Flushes and puts the file in place under its name; a failure goes to error().
  void close();

private:
  static constexpr size_t buffer_size = 1 << 16; ///< bytes gathered before a write

  common::FileOutput file_;
  std::string path_;
  std::vector<char> buffer_; ///< lines not yet handed to the file, the first used_ bytes
  size_t used_ = 0;
  static constexpr size_t prefix_copy = 48;     ///< bytes of the prefix copied at once when it is no longer
  static constexpr size_t frame_text_room = 26; ///< "ID#DATA" at its longest (8 id digits, 16 data digits), newline
  std::string interface_;
  double time_origin_;        ///< s added to every time
  double prefix_time_ = -1.0; ///< s: the time whose "(TIME) INTERFACE " is in prefix_
  /// The first prefix_size_ bytes are "(TIME) INTERFACE ".
  std::vector<char> prefix_;
  size_t prefix_size_ = 0;
  std::chrono::steady_clock::time_point last_flush_ = std::chrono::steady_clock::now();
  std::uint64_t unflushed_ = 0;
};

} // namespace pta::protocol
