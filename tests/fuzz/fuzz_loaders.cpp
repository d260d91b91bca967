// The plant, controller and scenario loaders on any text: a loaded file, or an error naming the file; never a crash.
// The first byte picks the loader. The file lies in a folder whose plants/, controllers/, valve/ and grids/ are the
// scenario library's, so that the seeds (the library's files) load and mutations reach past their references.

#include "controller/file/controller_file.hpp"
#include "harness/scenario/scenario.hpp"
#include "model/file/plant_file.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace fs = std::filesystem;

namespace {

std::string library_folder() {
  const fs::path folder = fs::temp_directory_path() / ("pta-fuzz-loaders-" + std::to_string(::getpid()));
  fs::create_directories(folder);
  for (const char* part : {"plants", "controllers", "valve", "grids"})
    if (!fs::exists(folder / part))
      fs::create_directory_symlink(fs::path(PTA_SOURCE_DIR) / "scenarios" / part, folder / part);
  return folder.string();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string folder = library_folder();
  if (size == 0) return 0;
  const std::string path = pta::fuzz::input_file(data + 1, size - 1, folder, ".yaml");
  try {
    switch (data[0] % 3) {
    case 0: (void)pta::file::load_plant(path); break;
    case 1: (void)pta::file::load_controller(path); break;
    default: (void)pta::harness::load_scenario(path); break;
    }
  } catch (const std::exception& e) {
    if (std::string(e.what()).find(folder) == std::string::npos) std::abort(); // names the file (or one it refers to)
  }
  return 0;
}
