#include "gransweep/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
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

struct Opened {
  Fd f;
  std::uintmax_t size;
};

Opened open_regular(const std::string& path, const InputFileRules& rules) {
  if (path.find('\0') != std::string::npos) throw InputFileError("the path holds a NUL byte");
  const int flags = O_RDONLY | O_NONBLOCK | O_CLOEXEC | (rules.follow_symlinks ? 0 : O_NOFOLLOW);
  Opened o{Fd{::open(path.c_str(), flags)}, 0};
  if (o.f.fd < 0) {
    const int e = errno;
    throw InputFileError(e == ELOOP && !rules.follow_symlinks
                             ? "it is a symlink, which is not followed here"
                             : std::string(std::strerror(e)));
  }
  struct stat st {};
  if (::fstat(o.f.fd, &st) != 0) throw InputFileError(std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw InputFileError("it is " + kind_of(st.st_mode));
  o.size = static_cast<std::uintmax_t>(st.st_size);
  if (o.size > rules.max_bytes && !rules.tail_if_larger) {
    throw InputFileError(std::to_string(o.size) + " bytes, more than the limit of " +
                         std::to_string(rules.max_bytes));
  }
  return o;
}

}  // namespace

void require_regular_file(const std::string& path, const InputFileRules& rules) {
  open_regular(path, rules);
}

std::string read_regular_file(const std::string& path, const InputFileRules& rules) {
  const Opened o = open_regular(path, rules);
  // What fstat saw, or its tail; a file that grows meanwhile is read only that far.
  const std::uintmax_t want = std::min(o.size, rules.max_bytes);
  const auto from = static_cast<off_t>(o.size - want);
  std::string text(static_cast<std::size_t>(want), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n =
        ::pread(o.f.fd, text.data() + got, text.size() - got, from + static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputFileError(std::strerror(errno));
    if (n == 0) break;  // it shrank meanwhile
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace gransweep
