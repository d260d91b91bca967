#include "harness/output_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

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

} // namespace

OutputFolder::OutputFolder(std::string path) : path_(std::move(path)) {
  std::error_code error;
  fs::create_directories(path_, error);
  if (error) throw std::runtime_error(path_ + ": the output folder cannot be made: " + error.message());
  const std::string lock = path_ + "/.lock";
  // The lock file may be removed by a holder ending between our open and our flock: lock the file that is there.
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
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
    if (::fstat(fd, &opened) != 0 || ::stat(lock.c_str(), &named) != 0 || opened.st_ino != named.st_ino) {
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
    return;
  }
  throw std::runtime_error(path_ + ": the output folder's lock file keeps being replaced");
}

OutputFolder::~OutputFolder() {
  if (descriptor_ < 0) return;
  ::unlink((path_ + "/.lock").c_str()); // while still locked: the next holder opens a new file
  ::close(descriptor_);
}

void expect_written(std::ofstream& out, const std::string& path) {
  errno = 0;
  if (out.is_open() && out.flush()) return;
  throw std::runtime_error(path + ": writing failed: " + (errno != 0 ? std::strerror(errno) : "cannot be opened"));
}

} // namespace pta::harness
