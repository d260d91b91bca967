// The CSV reader (valve profiles, map grids, recordings) and the recording reader (CSV or candump log, for diagnose):
// any bytes as a file give a table, a recording, or an error that names the file; never a crash or a hang.

#include "harness/diagnosis/recording_reader.hpp"
#include "harness/io/csv.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

#include <cstdlib>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pta::fuzz::input_file(data, size, "/tmp", ".csv");
  const auto names_the_file = [&](const std::exception& e) {
    if (std::string(e.what()).find(path) == std::string::npos) std::abort();
  };
  try {
    (void)pta::harness::read_csv(path);
  } catch (const std::exception& e) {
    names_the_file(e);
  }
  try {
    (void)pta::harness::read_recording(path);
  } catch (const std::exception& e) {
    names_the_file(e);
  }
  return 0;
}
