#include "runner_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace gransweep::runner {

bool RunnerLock::acquire(const std::string& db_path, long* holder) {
  const std::string path = lock_path(db_path);
  // O_CLOEXEC: workers must not inherit the lock (an orphan would keep it).
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) {
    throw std::runtime_error("cannot open the lock file \"" + path + "\": " + std::strerror(errno));
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (holder) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      *holder = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
    }
    ::close(fd);
    if (err == EWOULDBLOCK) return false;
    throw std::runtime_error("cannot lock \"" + path + "\": " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds regardless; only the message of a refused runner suffers.
  }
  fd_ = fd;
  return true;
}

RunnerLock::~RunnerLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

}  // namespace gransweep::runner
