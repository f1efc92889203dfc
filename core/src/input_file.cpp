#include "gransweep/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace gransweep {
namespace {

// An open descriptor, closed on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// O_NONBLOCK: opening a FIFO with no writer would otherwise wait forever.
Fd open_regular(const std::string& path, std::uintmax_t max_bytes) {
  if (path.find('\0') != std::string::npos) throw InputFileError("the path holds a NUL byte");
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) throw InputFileError(std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) throw InputFileError(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputFileError("it is " + kind_of(st.st_mode));
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
    throw InputFileError(std::to_string(st.st_size) + " bytes, more than the limit of " +
                         std::to_string(max_bytes));
  }
  return f;
}

}  // namespace

void require_regular_file(const std::string& path, std::uintmax_t max_bytes) {
  open_regular(path, max_bytes);
}

std::string read_regular_file(const std::string& path, std::uintmax_t max_bytes) {
  const Fd f = open_regular(path, max_bytes);
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(f.fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputFileError(std::strerror(errno));
    if (got == 0) return text;
    text.append(buffer, static_cast<std::size_t>(got));
    if (text.size() > max_bytes) {
      throw InputFileError("it grew past the limit of " + std::to_string(max_bytes) +
                           " bytes while being read");
    }
  }
}

}  // namespace gransweep
