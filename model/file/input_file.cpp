#include "model/file/input_file.hpp"

#include <filesystem>
#include <stdexcept>

namespace pta::file {

std::string input_file_problem(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) return "cannot be opened (no such file)";
  if (!fs::is_regular_file(status))
    return fs::is_fifo(status) ? "is a FIFO, not a file: refused (reading it would wait for a writer)"
                               : "is not a regular file (a device or a folder): refused";
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) return "cannot be opened (" + error.message() + ")";
  if (size > max_input_bytes)
    return "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_input_bytes) +
           " an input may have";
  return {};
}

common::FileInput open_input(const std::string& path) {
  if (const std::string problem = input_file_problem(path); !problem.empty())
    throw std::runtime_error(path + ": " + problem);
  return common::FileInput(path, max_input_bytes);
}

} // namespace pta::file
