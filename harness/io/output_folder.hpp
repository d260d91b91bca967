#pragma once
// An output folder belongs to one process at a time: two runs into one folder would mix their files (one run's
// signals.csv beside the other's report). The holder keeps an exclusive flock(2) on FOLDER/.lock, which names its pid
// and command line; the kernel drops the lock when the holder dies, however it dies, so a lock left behind by a dead
// process is taken over (with a warning), never waited for.
//
// At its end the folder holds only that process's files: it is reached through no symbolic link
// (common/open_folder), and a folder an earlier pta-harness command wrote (it left `.pta-output`) is emptied first;
// one holding anything else is refused rather than emptied, and so is one holding an input of the command.

#include "common/file_output.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace pta::harness {

/// Another live process holds the folder; its message names the holder. Exit 2, and nothing of the holder's touched.
class FolderBusy : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The file that marks a folder as written by pta-harness, so that the next command may empty it.
inline constexpr const char* output_folder_mark = ".pta-output";

class OutputFolder {
public:
  /// Makes `path`, checks that it can be written (creating the lock file is that check), locks it and empties it of
  /// an earlier command's files. Throws FolderBusy when a live process holds it, std::runtime_error when it cannot
  /// be made or written, reaching it would follow a symbolic link, it holds files no pta-harness command wrote, or
  /// it holds one of `inputs` (files the command reads).
  explicit OutputFolder(std::string path, const std::vector<std::string>& inputs = {});
  ~OutputFolder(); ///< removes the lock file and releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

private:
  std::string path_;
  common::Descriptor folder_;
  int descriptor_ = -1; ///< the lock file's
};

} // namespace pta::harness
