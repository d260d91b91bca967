#pragma once
// What every reader of a text input checks before it opens the file: a FIFO would block the reader for ever and a
// device such as /dev/zero never ends, so only regular files of a bounded size are read.

#include <cstdint>
#include <string>

namespace pta::file {

/// Inputs larger than this are refused: a day of recording at 1 kHz is about 100 MB.
constexpr std::uintmax_t max_input_bytes = std::uintmax_t{1} << 30; ///< bytes (1 GiB)

/// Why `path` cannot be read as an input ("" when it can): missing, not a regular file, or beyond max_input_bytes.
[[nodiscard]] std::string input_file_problem(const std::string& path);

} // namespace pta::file
