#include "common/file_output.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#define ZLIB_CONST
#include <zlib.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <streambuf>
#include <vector>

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

/// A gzip stream being written, each piece flushed to a byte boundary so that what was written can be read back.
class FileOutput::Deflater {
public:
  Deflater() {
    if (deflateInit2(&stream_, Z_DEFAULT_COMPRESSION, Z_DEFLATED, gzip_window_bits, 8, Z_DEFAULT_STRATEGY) != Z_OK)
      throw std::bad_alloc();
  }
  ~Deflater() { deflateEnd(&stream_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  /// `text` compressed and flushed (Z_SYNC_FLUSH), or with `end` the stream's end and trailer (Z_FINISH); valid until
  /// the next call.
  std::string_view deflate(std::string_view text, bool end) {
    stream_.next_in = reinterpret_cast<const Bytef*>(text.data());
    stream_.avail_in = static_cast<uInt>(text.size());
    out_.clear();
    int result = Z_OK;
    do { // until deflate leaves room unused: all of the input and the flush are out
      const size_t used = out_.size();
      out_.resize(used + chunk);
      stream_.next_out = reinterpret_cast<Bytef*>(out_.data() + used);
      stream_.avail_out = chunk;
      result = ::deflate(&stream_, end ? Z_FINISH : Z_SYNC_FLUSH);
      out_.resize(used + chunk - stream_.avail_out);
    } while (stream_.avail_out == 0 && result != Z_STREAM_END);
    return {out_.data(), out_.size()};
  }

private:
  static constexpr int gzip_window_bits = 15 + 16; ///< the largest window, with a gzip header and trailer
  static constexpr uInt chunk = 1 << 16;           ///< bytes of output room added at a time
  z_stream stream_{};
  std::vector<char> out_;
};

FileOutput::FileOutput(const std::string& path, Encoding encoding)
    : path_(path), deflater_(encoding == Encoding::gzip ? std::make_unique<Deflater>() : nullptr) {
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
  write_bytes(deflater_ ? deflater_->deflate(text, false) : text);
}

void FileOutput::write_bytes(std::string_view text) {
  while (!text.empty()) {
    const ssize_t written = ::write(fd_, text.data(), text.size());
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) fail(path_, "writing failed: " + reason(written < 0 ? errno : ENOSPC));
    text.remove_prefix(static_cast<size_t>(written));
  }
}

void FileOutput::commit() {
  if (fd_ < 0) fail(path_, "committed twice");
  if (deflater_) write_bytes(deflater_->deflate({}, true));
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

/// The bytes of a file as it is, or decompressed when it is gzip (zlib tells which from the first bytes).
class FileInput::Buffer : public std::streambuf {
public:
  Buffer(const std::string& path, std::uintmax_t max_bytes) : path_(path), max_bytes_(max_bytes) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) common::fail(path, "cannot be opened: " + reason(errno));
    file_ = gzdopen(fd, "rb");
    if (file_ == nullptr) {
      ::close(fd);
      throw std::bad_alloc();
    }
    gzbuffer(file_, text_.size());
  }
  ~Buffer() override { gzclose_r(file_); }
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

protected:
  int_type underflow() override {
    const int got = gzread(file_, text_.data(), text_.size());
    int code = Z_OK;
    const char* message = gzerror(file_, &code);
    if (got < 0) { // zlib's message is "<fd:N>: WHAT"
      const std::string_view what = message;
      const size_t colon = what.find(": ");
      common::fail(path_, "the compressed data is damaged: " +
                              std::string(what.substr(colon == std::string_view::npos ? 0 : colon + 2)));
    }
    if (got == 0 && code == Z_BUF_ERROR)
      common::fail(path_,
                   "the compressed data ends early (a file cut off, or still being written); `zcat` recovers what "
                   "it holds");
    if (got == 0) return traits_type::eof();
    read_ += static_cast<std::uintmax_t>(got);
    if (read_ > max_bytes_)
      common::fail(path_, "decompresses to more than the " + std::to_string(max_bytes_) + " bytes an input may have");
    setg(text_.data(), text_.data(), text_.data() + got);
    return traits_type::to_int_type(text_[0]);
  }

  pos_type seekoff(off_type offset, std::ios_base::seekdir from, std::ios_base::openmode which) override {
    if (from == std::ios_base::cur) offset += static_cast<off_type>(read_) - (egptr() - gptr());
    else if (from != std::ios_base::beg) return {off_type{-1}};
    return seekpos(offset, which);
  }

  pos_type seekpos(pos_type position, std::ios_base::openmode) override {
    if (gzseek(file_, static_cast<z_off_t>(position), SEEK_SET) < 0) return {off_type{-1}};
    read_ = static_cast<std::uintmax_t>(static_cast<off_type>(position));
    setg(text_.data(), text_.data(), text_.data());
    return position;
  }

private:
  std::string path_;
  std::uintmax_t max_bytes_;
  std::uintmax_t read_ = 0; ///< bytes of text up to the end of what the buffer holds
  gzFile file_ = nullptr;
  std::array<char, 1 << 16> text_{};
};

FileInput::FileInput(const std::string& path, std::uintmax_t max_bytes)
    : std::istream(nullptr), buffer_(std::make_unique<Buffer>(path, max_bytes)) {
  rdbuf(buffer_.get());
  exceptions(std::ios::badbit); // what the buffer throws reaches the reader, naming the path
}

FileInput::~FileInput() = default;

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
