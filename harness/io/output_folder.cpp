#include "harness/io/output_folder.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace pta::harness {
namespace {

namespace fs = std::filesystem;

/// This process's command line, its arguments separated by spaces, for the lock file.
std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && text.back() == '\0') text.pop_back();
  for (char& c : text)
    if (c == '\0' || c == '\n') c = ' ';
  return text;
}

/// The holder as its lock file names it ("pid 123: pta-harness run ..."), or "an unknown process".
std::string holder_of(int descriptor) {
  char text[4096];
  const ssize_t read = ::pread(descriptor, text, sizeof text - 1, 0);
  std::string holder(text, read > 0 ? static_cast<size_t>(read) : 0);
  while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
  return holder.empty() ? "an unknown process" : holder;
}

/// The entries of folder `at` (named `path` in messages), but "." and ".." and, with `keep_lock`, its lock file.
std::vector<std::string> entries_of(int at, const std::string& path, bool keep_lock) {
  DIR* listing = ::fdopendir(::dup(at));
  if (listing == nullptr) throw std::runtime_error(path + ": cannot be listed: " + std::strerror(errno));
  ::rewinddir(listing);
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(listing)) {
    const std::string name = entry->d_name;
    if (name != "." && name != ".." && !(keep_lock && name == ".lock")) names.push_back(name);
  }
  ::closedir(listing);
  return names;
}

/// Removes everything inside folder `at` (but its lock file when `keep_lock`), following no link: a link is removed,
/// never what it names. Throws naming `path` and the entry that cannot be removed.
void empty_folder(int at, const std::string& path, bool keep_lock) {
  for (const std::string& name : entries_of(at, path, keep_lock)) {
    struct stat seen {};
    if (::fstatat(at, name.c_str(), &seen, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(seen.st_mode)) {
      const common::Descriptor inner(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
      if (inner.get() < 0) throw std::runtime_error(path + "/" + name + ": cannot be opened: " + std::strerror(errno));
      empty_folder(inner.get(), path + "/" + name, false);
    }
    if (::unlinkat(at, name.c_str(), S_ISDIR(seen.st_mode) ? AT_REMOVEDIR : 0) != 0 && errno != ENOENT)
      throw std::runtime_error(path + "/" + name +
                               ": an earlier run's file cannot be removed: " + std::strerror(errno));
  }
}

/// The folder's path as the kernel resolved it when it was opened.
fs::path real_path(int at) { return fs::read_symlink("/proc/self/fd/" + std::to_string(at)); }

} // namespace

OutputFolder::OutputFolder(std::string path, const std::vector<std::string>& inputs)
    : path_(std::move(path)), folder_(common::open_folder(path_, true)) {
  const fs::path folder = real_path(folder_.get());
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    std::error_code ignored;
    const fs::path file = fs::weakly_canonical(input, ignored);
    const auto [end, _] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
    if (!ignored && end == folder.end())
      throw std::runtime_error(path_ + ": the output folder holds " + input +
                               ", which this command reads; choose another --out");
  }
  const int dir = folder_.get();
  // The lock file may be removed by a holder ending between our open and our flock: lock the file that is there.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::openat(dir, ".lock", O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno == ELOOP) { // a link planted as the lock file: removed, never followed
      ::unlinkat(dir, ".lock", 0);
      continue;
    }
    if (fd < 0) throw std::runtime_error(path_ + ": the output folder cannot be written: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const std::string holder = holder_of(fd);
      ::close(fd);
      throw FolderBusy(fmt::format("{}: the output folder is in use by {} (one process per output folder: wait for "
                                   "it or choose another --out)",
                                   path_, holder));
    }
    struct stat opened {
    }, named{};
    if (::fstat(fd, &opened) != 0 || ::fstatat(dir, ".lock", &named, AT_SYMLINK_NOFOLLOW) != 0 ||
        opened.st_ino != named.st_ino) {
      ::close(fd);
      continue;
    }
    if (const std::string previous = holder_of(fd); previous != "an unknown process")
      spdlog::warn("{}: taking over the output folder from {}, which is no longer running", path_, previous);
    const std::string text = fmt::format("pid {}: {}\n", ::getpid(), own_command_line());
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size())) {
      const int cause = errno;
      ::close(fd);
      throw std::runtime_error(path_ + "/.lock: cannot be written: " + std::strerror(cause));
    }
    descriptor_ = fd;
    break;
  }
  if (descriptor_ < 0) throw std::runtime_error(path_ + ": the output folder's lock file keeps being replaced");
  try {
    struct stat mark {};
    const bool marked = ::fstatat(dir, output_folder_mark, &mark, AT_SYMLINK_NOFOLLOW) == 0;
    if (marked && S_ISREG(mark.st_mode)) empty_folder(dir, path_, true);
    else if (marked)
      throw std::runtime_error(fmt::format("{}/{}: not a plain file (a link?), so the folder is not taken as one "
                                           "pta-harness wrote; choose a new or empty folder",
                                           path_, output_folder_mark));
    else if (const std::vector<std::string> others = entries_of(dir, path_, true); !others.empty())
      throw std::runtime_error(
          fmt::format("{}: the output folder holds {}, which no pta-harness command wrote (no {}); "
                      "choose a new or empty folder",
                      path_, others.front(), output_folder_mark));
    common::write_file(
        path_ + "/" + output_folder_mark,
        "Written by pta-harness: the next pta-harness command writing here empties this folder first.\n");
  } catch (...) {
    ::unlinkat(dir, ".lock", 0);
    ::close(descriptor_);
    descriptor_ = -1;
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (descriptor_ < 0) return;
  ::unlinkat(folder_.get(), ".lock", 0); // while still locked: the next holder opens a new file
  ::close(descriptor_);
}

} // namespace pta::harness
