#pragma once
// signals.csv: one row per control period of a run's trace, each decoded column with the decimals that write its DBC
// step exactly and no more (docs/scenario-file.md). Written as the run goes: the trace is never held whole.

#include "common/file_output.hpp"
#include "harness/scenario/trace.hpp"

#include <memory>
#include <string>
#include <vector>

namespace pta::harness {

class SignalsCsv {
public:
  /// Creates `path` and writes the header; throws std::runtime_error naming the file when it cannot be opened. With
  /// Encoding::gzip the file is compressed.
  explicit SignalsCsv(const std::string& path, common::Encoding encoding = common::Encoding::plain);
  ~SignalsCsv();
  SignalsCsv(const SignalsCsv&) = delete;
  SignalsCsv& operator=(const SignalsCsv&) = delete;
  /// Buffered; a buffer's worth of rows at a time goes to the file.
  void add(const TraceRow& row);
  /// Hands the buffered rows to the file now.
  void flush();
  /// Flushes and puts the file in place under its name (until then it is PATH.partial); a failure goes to error().
  void close();
  /// "PATH: writing failed: REASON" once a write failed (a full disk), "" before; the rows written until then stay.
  [[nodiscard]] const std::string& error() const { return file_.error(); }

private:
  struct Columns;
  std::string path_;
  common::FileOutput file_;
  std::unique_ptr<Columns> columns_;
  std::vector<char> buffer_;
  size_t used_ = 0;
};

} // namespace pta::harness
