#include "disk_reserve.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "gransweep/message_text.hpp"

namespace gransweep::runner {
namespace {

namespace fs = std::filesystem;

fs::path directory_of(const std::string& file) {
  std::error_code ec;
  const fs::path p = fs::absolute(file, ec).parent_path();
  return ec || p.empty() ? fs::path(".") : p;
}

// Where the file system holding `dir` is mounted: the last directory up from it on the
// same device.
fs::path mount_point(fs::path dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) return dir;
  const dev_t dev = st.st_dev;
  while (dir.has_parent_path() && dir.parent_path() != dir) {
    struct stat up {};
    if (::stat(dir.parent_path().c_str(), &up) != 0 || up.st_dev != dev) break;
    dir = dir.parent_path();
  }
  return dir;
}

std::string bytes_text(double b) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB"};
  int u = 0;
  while (b >= 1000 && u < 4) {
    b /= 1000;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", b, units[u]);
  return buf;
}

}  // namespace

void DiskReserve::hold_beside(const std::string& file) {
  release();
  const fs::path dir = directory_of(file);
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0 && (errno == EOPNOTSUPP || errno == EISDIR || errno == EINVAL)) {
    // No O_TMPFILE on this file system: a named file, unlinked at once.
    const fs::path named = dir / (".dem-sweep-reserve." + std::to_string(::getpid()));
    fd = ::open(named.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd >= 0) ::unlink(named.c_str());
  }
  if (fd < 0) {
    const int e = errno;
    if (e == ENOSPC || e == EDQUOT) {
      throw DiskFull(describe_file_system(file) + " is full (" + std::strerror(e) + ")");
    }
    throw std::runtime_error("cannot create the disk reserve in " + echoed(dir.string()) + ": " +
                             std::strerror(e));
  }
  const int rc = ::posix_fallocate(fd, 0, static_cast<off_t>(kDiskReserveBytes));
  if (rc != 0) {
    ::close(fd);
    if (rc == ENOSPC || rc == EDQUOT) {
      throw DiskFull(describe_file_system(file) + " is full: not even " +
                     bytes_text(static_cast<double>(kDiskReserveBytes)) +
                     " are free for the runner's reserve");
    }
    throw std::runtime_error("cannot reserve disk space in " + echoed(dir.string()) + ": " +
                             std::strerror(rc));
  }
  fd_ = fd;
}

void DiskReserve::release() {
  if (fd_ >= 0) ::close(fd_);  // unlinked: closing frees its blocks
  fd_ = -1;
}

std::string describe_file_system(const std::string& path) {
  const fs::path dir = directory_of(path);
  std::string out = "the file system mounted at " + echoed(mount_point(dir).string());
  struct statvfs vfs {};
  if (::statvfs(dir.c_str(), &vfs) == 0) {
    const double unit = static_cast<double>(vfs.f_frsize);
    out += " (" + bytes_text(static_cast<double>(vfs.f_bavail) * unit) + " free of " +
           bytes_text(static_cast<double>(vfs.f_blocks) * unit) + ")";
  }
  return out;
}

}  // namespace gransweep::runner
