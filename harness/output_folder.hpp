#pragma once
// An output folder belongs to one process at a time: two runs into one folder would mix their files (one run's
// signals.csv beside the other's report). The holder keeps an exclusive flock(2) on FOLDER/.lock, which names its pid
// and command line; the kernel drops the lock when the holder dies, however it dies, so a lock left behind by a dead
// process is taken over (with a warning), never waited for.

#include <fstream>
#include <stdexcept>
#include <string>

namespace pta::harness {

/// Another live process holds the folder; its message names the holder. Exit 2, and nothing of the holder's touched.
class FolderBusy : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

class OutputFolder {
public:
  /// Makes `path`, checks that it can be written (creating the lock file is that check) and locks it. Throws
  /// FolderBusy when a live process holds it, std::runtime_error when it cannot be made or written.
  explicit OutputFolder(std::string path);
  ~OutputFolder(); ///< removes the lock file and releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

private:
  std::string path_;
  int descriptor_ = -1;
};

/// Throws, naming `path` and the system's reason (a full disk, no permission), unless `out` opened and wrote all it
/// was given: no program names a file it did not write.
void expect_written(std::ofstream& out, const std::string& path);

} // namespace pta::harness
