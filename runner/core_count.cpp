#include "core_count.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gransweep::runner {
namespace {

std::string first_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

int affinity_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = ::sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

// The tightest cpu.max of this process's cgroup (v2: the "0::/path" line of
// /proc/self/cgroup) and of its ancestors up to the mount's root.
std::optional<int> cgroup_v2_cores() {
  std::ifstream in("/proc/self/cgroup");
  std::string line, path;
  while (std::getline(in, line)) {
    if (line.rfind("0::", 0) == 0) path = line.substr(3);
  }
  if (path.empty()) return std::nullopt;
  const std::filesystem::path root = "/sys/fs/cgroup";
  std::optional<int> tightest;
  for (std::filesystem::path p = std::filesystem::path(path).relative_path();;
       p = p.parent_path()) {
    if (const auto n = cores_of_cpu_max(first_line(root / p / "cpu.max"))) {
      tightest = tightest ? std::min(*tightest, *n) : *n;
    }
    if (p.empty()) break;
  }
  return tightest;
}

// cgroup v1: the cpu controller's quota and period at its mount.
std::optional<int> cgroup_v1_cores() {
  for (const char* dir : {"/sys/fs/cgroup/cpu", "/sys/fs/cgroup/cpu,cpuacct"}) {
    const std::string quota = first_line(std::string(dir) + "/cpu.cfs_quota_us");
    const std::string period = first_line(std::string(dir) + "/cpu.cfs_period_us");
    if (quota.empty() || period.empty()) continue;
    if (quota.front() == '-') return std::nullopt;  // -1: no limit
    return cores_of_cpu_max(quota + " " + period);
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> cores_of_cpu_max(const std::string& text) {
  std::istringstream in(text);
  std::string quota;
  double period = 0;
  if (!(in >> quota >> period) || quota == "max" || period <= 0) return std::nullopt;
  double q = 0;
  try {
    q = std::stod(quota);
  } catch (...) {
    return std::nullopt;
  }
  if (!(q > 0)) return std::nullopt;
  return std::max(1, static_cast<int>(std::ceil(q / period - 1e-9)));
}

int usable_cores() {
  int n = affinity_cores();
  if (const auto v2 = cgroup_v2_cores()) {
    n = std::min(n, *v2);
  } else if (const auto v1 = cgroup_v1_cores()) {
    n = std::min(n, *v1);
  }
  return std::max(1, n);
}

}  // namespace gransweep::runner
