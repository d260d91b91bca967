#include "common/file_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace pta::common {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) { throw std::runtime_error(path + ": " + why); }

std::string reason(int error) { return std::strerror(error); }

/// Why `name` in folder `at` cannot be opened as a folder, in words.
std::string why_not_a_folder(int at, const std::string& name, int error) {
  struct stat seen {};
  if (::fstatat(at, name.c_str(), &seen, AT_SYMLINK_NOFOLLOW) == 0) {
    if (S_ISLNK(seen.st_mode))
      return "'" + name +
             "' is a symbolic link; output is never written through one (name the folder by its real path)";
    if (!S_ISDIR(seen.st_mode)) return "'" + name + "' is not a folder";
  }
  return "'" + name + "': " + reason(error);
}

} // namespace

Descriptor::~Descriptor() {
  if (fd_ >= 0) ::close(fd_);
}

Descriptor& Descriptor::operator=(Descriptor&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.release();
  }
  return *this;
}

Descriptor open_folder(const std::string& path, bool create) {
  if (path.empty()) fail("\"\"", "an empty folder name");
  const std::string cannot = create ? "the folder cannot be made: " : "the folder cannot be opened: ";
  constexpr int flags = O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC;
  Descriptor at(::open(path[0] == '/' ? "/" : ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (at.get() < 0) fail(path, cannot + reason(errno));
  size_t start = 0;
  while (start < path.size()) {
    size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string name = path.substr(start, end - start);
    start = end + 1;
    if (name.empty() || name == ".") continue;
    int fd = ::openat(at.get(), name.c_str(), flags);
    if (fd < 0 && errno == ENOENT && create) {
      if (::mkdirat(at.get(), name.c_str(), 0755) != 0 && errno != EEXIST)
        fail(path, cannot + "'" + name + "': " + reason(errno));
      fd = ::openat(at.get(), name.c_str(), flags);
    }
    if (fd < 0) fail(path, cannot + why_not_a_folder(at.get(), name, errno));
    at = Descriptor(fd);
  }
  return at;
}

PathParts split_path(const std::string& path) {
  const size_t slash = path.rfind('/');
  PathParts parts{slash == std::string::npos ? "."
                  : slash == 0               ? "/"
                                             : path.substr(0, slash),
                  slash == std::string::npos ? path : path.substr(slash + 1)};
  if (parts.name.empty() || parts.name == "." || parts.name == "..") fail(path, "names no file");
  return parts;
}

FileOutput::FileOutput(const std::string& path) : path_(path) {
  PathParts parts = split_path(path);
  name_ = std::move(parts.name);
  partial_ = name_ + ".partial";
  folder_ = open_folder(parts.folder, false);
  // A partial file left by a killed writer, or a link planted under its name, goes first; O_EXCL then refuses
  // whatever appears in between.
  if (::unlinkat(folder_.get(), partial_.c_str(), 0) != 0 && errno != ENOENT)
    fail(path + ".partial", "cannot be replaced: " + reason(errno));
  fd_ = ::openat(folder_.get(), partial_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path + ".partial", "cannot be written: " + reason(errno));
}

FileOutput::~FileOutput() {
  if (fd_ >= 0) ::close(fd_);
}

void FileOutput::write(std::string_view text) {
  if (fd_ < 0) fail(path_, "writing failed: already closed");
  while (!text.empty()) {
    const ssize_t written = ::write(fd_, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) fail(path_, "writing failed: " + reason(written < 0 ? errno : ENOSPC));
    text.remove_prefix(static_cast<size_t>(written));
  }
}

void FileOutput::commit() {
  if (fd_ < 0) fail(path_, "committed twice");
  const int closed = ::close(fd_);
  fd_ = -1;
  if (closed != 0) fail(path_, "writing failed: " + reason(errno));
  if (::renameat(folder_.get(), partial_.c_str(), folder_.get(), name_.c_str()) != 0)
    fail(path_, "cannot be put in place: " + reason(errno));
}

void FileOutput::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  (void)::unlinkat(folder_.get(), partial_.c_str(), 0);
}

void FileOutput::append(std::string_view text) noexcept {
  if (error_.empty() && !text.empty()) try {
      write(text);
    } catch (const std::exception& e) {
      error_ = e.what();
    }
}

void FileOutput::finish() noexcept {
  if (error_.empty() && fd_ >= 0) try {
      commit();
    } catch (const std::exception& e) {
      error_ = e.what();
    }
}

void write_file(const std::string& path, std::string_view text) {
  FileOutput out(path);
  try {
    out.write(text);
    out.commit();
  } catch (...) {
    out.discard(); // no half of a small file is worth keeping
    throw;
  }
}

} // namespace pta::common
