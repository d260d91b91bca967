#pragma once
// The fuzzers of file readers hand each input to the reader as a file: one per process, rewritten for each input.

#include <cstdint>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace pta::fuzz {

/// Writes the input to `folder`/input`suffix` (a file of this process) and returns its path.
inline std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& folder,
                              const std::string& suffix) {
  const std::string path = folder + "/input-" + std::to_string(::getpid()) + suffix;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, file) != size) std::abort();
  std::fclose(file);
  return path;
}

} // namespace pta::fuzz
