#include "run_dir_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "gransweep/message_text.hpp"

namespace gransweep::runner {

std::string read_run_dir_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                              Oversize oversize) {
  const std::string shown = echoed(path.string());
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    throw RunDirFileError(
        e == ELOOP ? shown +
                         " is a symlink (a run directory's files are read only as regular "
                         "files of the directory itself)"
                   : "cannot open " + shown + ": " + std::strerror(e));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw RunDirFileError("cannot stat " + shown + ": " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    throw RunDirFileError(shown + " is not a regular file (a FIFO, device, socket or directory)");
  }
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  off_t from = 0;
  if (size > max_bytes) {
    if (oversize == Oversize::kRefuse) {
      throw RunDirFileError(shown + " is " + std::to_string(size) + " bytes, more than the " +
                            std::to_string(max_bytes) + " it may have");
    }
    from = static_cast<off_t>(size - max_bytes);
  }
  std::string text(static_cast<std::size_t>(std::min(size, max_bytes)), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n =
        ::pread(fd, text.data() + got, text.size() - got, from + static_cast<off_t>(got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw RunDirFileError("cannot read " + shown + ": " + std::strerror(errno));
    if (n == 0) break;  // it shrank meanwhile
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

}  // namespace gransweep::runner
