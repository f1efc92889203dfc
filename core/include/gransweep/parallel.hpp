// Threading policy shared by the kernel loops.
#pragma once

#include <cstdint>

namespace gransweep {

// Loops over fewer items than this run on one thread: opening a parallel region costs
// more than it saves there, and far more on a loaded machine where a waiting thread
// may be descheduled. Results do not depend on it (all sums use fixed chunks).
inline constexpr std::int64_t kParallelMin = 2048;

}  // namespace gransweep
