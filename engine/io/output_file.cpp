#include "engine/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace magchain {

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISREG(mode)) return "";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISDIR(mode)) return "a folder";
  return "not a regular file";
}

[[noreturn]] void refuse(const std::string& path, const std::string& kind) {
  throw std::runtime_error(path + ": is " + kind + ", not a regular file: refusing to write there");
}

}  // namespace

std::string non_regular_kind(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";  // nothing there (or unreachable: open says why)
  return kind_of(st.st_mode);
}

void require_regular_or_absent(const std::string& path) {
  const std::string kind = non_regular_kind(path);
  if (!kind.empty()) refuse(path, kind);
}

int open_output_fd(const std::string& path, OutputMode mode) {
  require_regular_or_absent(path);
  const int flags = O_WRONLY | O_CREAT | O_NONBLOCK | O_NOCTTY | O_CLOEXEC |
                    (mode == OutputMode::Append ? O_APPEND : O_TRUNC);
  const int fd = ::open(path.c_str(), flags, 0644);
  if (fd < 0) {
    const int e = errno;
    require_regular_or_absent(path);  // (ENXIO: a FIFO without reader or a socket came)
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string kind = kind_of(st.st_mode);
    ::close(fd);
    refuse(path, kind.empty() ? "not a regular file" : kind);
  }
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl < 0 || ::fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(e));
  }
  return fd;
}

std::FILE* open_output_file(const std::string& path, OutputMode mode) {
  const int fd = open_output_fd(path, mode);
  std::FILE* f = ::fdopen(fd, mode == OutputMode::Append ? "ab" : "wb");
  if (!f) {
    const int e = errno;
    ::close(fd);
    throw std::runtime_error(path + ": cannot open for writing: " + std::strerror(e));
  }
  return f;
}

void prepare_output_file(const std::string& path, OutputMode mode) {
  ::close(open_output_fd(path, mode));
}

void rename_output(const std::string& tmp, const std::string& path) {
  const std::string kind = non_regular_kind(path);
  if (!kind.empty()) {
    ::unlink(tmp.c_str());
    refuse(path, kind);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename " + tmp + " into place: " + std::strerror(e));
  }
}

}  // namespace magchain
