// How many cores this process may use: its CPU affinity (taskset, Slurm, cpusets) and
// its cgroup's CPU quota (containers, systemd slices), not the machine's count.
#pragma once

#include <optional>
#include <string>

namespace gransweep::runner {

// min(CPUs in the affinity mask, ceil(quota / period) of the cgroup and its ancestors),
// at least 1.
int usable_cores();

// Cores a cgroup v2 cpu.max ("max 100000" or "150000 100000") allows: ceil(quota /
// period), or nullopt for no limit or an unreadable text.
std::optional<int> cores_of_cpu_max(const std::string& text);

}  // namespace gransweep::runner
