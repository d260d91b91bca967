#pragma once
// Every file a program writes is created inside its folder without following a symbolic link anywhere on the way,
// and appears under its name only when complete. A link planted in a shared folder (CI runs as root) can then
// redirect nothing, and an interrupted program leaves the previous complete file or none beside the partial one.
//
// - A folder is opened component by component with O_NOFOLLOW | O_DIRECTORY: a symbolic link on the path is refused.
// - A file is written as NAME.partial (an old one removed first, then created with O_EXCL | O_NOFOLLOW) and renamed
//   over NAME when complete; rename(2) replaces a link named NAME, it never writes through it.
// - A stream cut short (the program killed) stays as NAME.partial: what was recorded is kept, under a name that says
//   it is incomplete.
// - On request a file is gzip-compressed as it is written (a run's --compress), each write flushed through to the file
//   (Z_SYNC_FLUSH), so that a NAME.gz.partial left by a killed writer decompresses up to its last write.

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <string_view>

namespace pta::common {

/// A file descriptor, closed when this ends.
class Descriptor {
public:
  explicit Descriptor(int fd = -1) : fd_(fd) {}
  ~Descriptor();
  Descriptor(Descriptor&& other) noexcept : fd_(other.release()) {}
  Descriptor& operator=(Descriptor&& other) noexcept;
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  [[nodiscard]] int get() const { return fd_; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }

private:
  int fd_;
};

/// The folder `path` (absolute, or relative to the working folder), opened without following a symbolic link in any
/// component; with `create`, missing components are made (mode 0755). Throws std::runtime_error naming the path, the
/// component and why (a link, not a folder, no permission).
[[nodiscard]] Descriptor open_folder(const std::string& path, bool create);

/// The folder part of a file's path ("." for a bare name) and its name; throws std::runtime_error naming the path
/// when there is no file name in it (empty, ".", "..", a trailing '/').
struct PathParts {
  std::string folder, name;
};
[[nodiscard]] PathParts split_path(const std::string& path);

/// How a file's bytes are written: as given, or gzip-compressed (what gzip, zcat, python's gzip module, python-can's
/// LogReader and pandas read).
enum class Encoding { plain, gzip };

/// A file being written: PATH.partial until commit() renames it to PATH.
class FileOutput {
public:
  /// Opens PATH.partial in PATH's folder (which must exist, reached without a link). Throws std::runtime_error
  /// naming the path and the system's reason. PATH names the file as it is stored: ".gz" is the caller's to add.
  explicit FileOutput(const std::string& path, Encoding encoding = Encoding::plain);
  /// Stays PATH.partial unless committed: the data is kept, its name says it is incomplete.
  ~FileOutput();
  FileOutput(const FileOutput&) = delete;
  FileOutput& operator=(const FileOutput&) = delete;
  /// The descriptor to hand a child process as its output (a plain file's).
  [[nodiscard]] int descriptor() const { return fd_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Writes all of `text`, unbuffered: callers gather their own (compressed, each write is flushed through). Throws
  /// naming the path and why (a full disk).
  void write(std::string_view text);
  /// Closes the file (a compressed one's stream ended first) and renames it to its name. Throws std::runtime_error
  /// naming the path and why, then leaving PATH.partial. Once only.
  void commit();
  /// Closes and removes the partial file: what was written is not worth keeping.
  void discard();

  /// For a recorder, which goes on when its file fails (a full disk) and reports it at the end: write() and
  /// commit() whose first failure is kept in error() ("PATH: writing failed: REASON"), after which nothing more is
  /// written and the file stays PATH.partial.
  void append(std::string_view text) noexcept;
  void finish() noexcept;
  [[nodiscard]] const std::string& error() const { return error_; }

private:
  class Deflater;
  /// Writes `bytes` as they are.
  void write_bytes(std::string_view bytes);

  std::string path_, name_, partial_, error_;
  Descriptor folder_;
  int fd_ = -1;
  std::unique_ptr<Deflater> deflater_; ///< gzip only
};

/// A file read as it is or, when it is gzip-compressed (told by its first bytes, as `zcat -f` does), decompressed:
/// whatever reads a run's frames.log reads frames.log.gz alike. Seeking is to a position of the decompressed text.
/// A damaged or cut-off compressed stream, and one that decompresses to more than `max_bytes`, throws
/// std::runtime_error naming the path from the read that meets it (the stream's exceptions include badbit).
class FileInput : public std::istream {
public:
  /// Throws std::runtime_error naming the path and the system's reason when it cannot be opened.
  FileInput(const std::string& path, std::uintmax_t max_bytes);
  ~FileInput() override;
  FileInput(const FileInput&) = delete;
  FileInput& operator=(const FileInput&) = delete;

private:
  class Buffer;
  std::unique_ptr<Buffer> buffer_;
};

/// Writes `text` to `path` whole or not at all (FileOutput, committed; on failure the partial file is removed).
void write_file(const std::string& path, std::string_view text);

} // namespace pta::common
