// Small POSIX file helpers with errors that name the path. Thread-safe: no shared state.
#ifndef RILO_COMMON_FILE_UTIL_H_
#define RILO_COMMON_FILE_UTIL_H_

#include <string>

namespace rilo {

// Owns a POSIX file descriptor and closes it when destroyed (errors on that close are
// ignored: call Close() where they matter).
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.Release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;
  ~UniqueFd();

  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int Release();
  // Closes now; returns close()'s result (0, or -1 with errno set).
  int Close();

 private:
  int fd_ = -1;
};

// Opens `path` with open(2) flags; throws IoError naming the path.
UniqueFd OpenOrThrow(const std::string& path, int flags, int mode = 0644);

// fsyncs the directory holding `path`, so that a file created or renamed there survives a
// crash. Throws IoError.
void SyncParentDirectory(const std::string& path);

// Writes all of `size` bytes to fd, retrying on EINTR and short writes. Throws IoError
// naming `path`.
void WriteAll(int fd, const void* data, size_t size, const std::string& path);

// Reads a whole file; throws IoError.
std::string ReadFileToString(const std::string& path);

// Writes a whole file (truncating); throws IoError.
void WriteStringToFile(const std::string& path, const std::string& data);

// Replaces `path` with `data` so that a crash leaves either the old or the new file, never a
// mix: write a temporary file beside it, fsync it, rename it over `path`, fsync the
// directory. Throws IoError.
void WriteFileAtomically(const std::string& path, const std::string& data);

}  // namespace rilo

#endif  // RILO_COMMON_FILE_UTIL_H_
