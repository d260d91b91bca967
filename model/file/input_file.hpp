#pragma once
// What every reader of a text input checks before it opens the file: a FIFO would block the reader for ever and a
// device such as /dev/zero never ends, so only regular files of a bounded size are read; a gzip-compressed file is
// read decompressed, to a bounded size too.

#include "common/file_output.hpp"

#include <cstdint>
#include <string>

namespace pta::file {

/// Inputs larger than this are refused: a day of recording at 1 kHz is about 100 MB.
constexpr std::uintmax_t max_input_bytes = std::uintmax_t{1} << 30; ///< bytes (1 GiB)

/// Why `path` cannot be read as an input ("" when it can): missing, not a regular file, or beyond max_input_bytes.
[[nodiscard]] std::string input_file_problem(const std::string& path);

/// `path` opened for reading, decompressed when it is gzip (a run's frames.log.gz): throws std::runtime_error
/// "PATH: PROBLEM" when input_file_problem names one or it cannot be opened.
[[nodiscard]] common::FileInput open_input(const std::string& path);

} // namespace pta::file
