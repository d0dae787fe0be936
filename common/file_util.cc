#include "common/file_util.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "common/error.h"

namespace rilo {

std::string ErrnoMessage(const std::string& what, const std::string& path, int error_number) {
  return what + " " + path + ": " + std::strerror(error_number);
}

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = other.Release();
  }
  return *this;
}

UniqueFd::~UniqueFd() { Close(); }

int UniqueFd::Release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

int UniqueFd::Close() {
  if (fd_ < 0) return 0;
  const int rc = ::close(fd_);
  fd_ = -1;
  return rc;
}

UniqueFd OpenOrThrow(const std::string& path, int flags, int mode) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, mode);
  if (fd < 0) {
    const bool creating = (flags & O_CREAT) != 0;
    throw IoError(ErrnoMessage(creating ? "cannot create" : "cannot open", path, errno));
  }
  return UniqueFd(fd);
}

void SyncParentDirectory(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  UniqueFd dir = OpenOrThrow(parent.string(), O_RDONLY | O_DIRECTORY);
  if (::fsync(dir.get()) != 0) {
    throw IoError(ErrnoMessage("cannot fsync directory", parent.string(), errno));
  }
}

void WriteAll(int fd, const void* data, size_t size, const std::string& path) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(ErrnoMessage("cannot write", path, errno));
    }
    p += n;
    size -= static_cast<size_t>(n);
  }
}

std::string ReadFileToString(const std::string& path) {
  UniqueFd fd = OpenOrThrow(path, O_RDONLY);
  std::string out;
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(ErrnoMessage("cannot read", path, errno));
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  return out;
}

void WriteStringToFile(const std::string& path, const std::string& data) {
  UniqueFd fd = OpenOrThrow(path, O_WRONLY | O_CREAT | O_TRUNC);
  WriteAll(fd.get(), data.data(), data.size(), path);
  if (fd.Close() != 0) throw IoError(ErrnoMessage("cannot close", path, errno));
}

void WriteFileAtomically(const std::string& path, const std::string& data) {
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  {
    UniqueFd fd = OpenOrThrow(temp, O_WRONLY | O_CREAT | O_TRUNC);
    WriteAll(fd.get(), data.data(), data.size(), temp);
    if (::fsync(fd.get()) != 0) throw IoError(ErrnoMessage("cannot fsync", temp, errno));
    if (fd.Close() != 0) throw IoError(ErrnoMessage("cannot close", temp, errno));
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    throw IoError(ErrnoMessage("cannot rename " + temp + " to", path, saved));
  }
  SyncParentDirectory(path);
}

}  // namespace rilo
