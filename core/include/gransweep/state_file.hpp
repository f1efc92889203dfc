// Checkpoint and specimen files (HDF5): a lossless SystemState with the run driver's
// JSON meta, and for checkpoints its time series so far.
//
// SystemState layout (group G, /system in these files). Every double is IEEE f64, so a
// write and a read give back the same bits:
//   G attrs   format = "gransweep-system-state", format_version = 1 (int),
//             neighbor_builds, step (uint64)
//   G/box                 size (3 doubles), periodic (3 uint8)
//   G/particles           x, v, w, f, t (N x 3); r, m, inv_m, inertia, inv_inertia (N)
//   G/group               N uint8 (may be empty)
//   G/x_at_build          K x 3 (K = 0 before the first neighbour build, else N)
//   G/contacts            i, j (M int32), ft, mr, fdt (M x 3), mtw, delta_max,
//                         delta_prev, fn_prev, fdn_prev (M doubles), touching (M uint8)
//   G/ledger  attrs       one double per scalar EnergyLedger field, and one 4-double
//                         attribute per ModeEnergies field, in the order
//                         normal, tangential, rolling, twisting (its mode_order attr)
//
// Checkpoint and specimen files share one layout:
//   /        attrs kind = "checkpoint" | "specimen", format_version = 1
//   /system  the SystemState (above)
//   /meta    scalar string dataset: JSON text of the run driver's small state
//   /arrays  checkpoints only: one 1-D double dataset per time series
// Every file is written to path + ".tmp", synced and renamed over path, so a reader (or
// a resume after a crash) sees the old file or the whole new one, never a partial one.
//
// HDF5 errors come out as std::runtime_error naming the file and the dataset; invalid
// arguments (bad sizes, names) as std::invalid_argument. HDF5's C++ API is not
// thread-safe (only Debian's C library is): call these from one thread at a time.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/system_state.hpp"

namespace gransweep {

struct Checkpoint {
  SystemState state;
  nlohmann::json meta;
  std::map<std::string, std::vector<double>> arrays;
};

// meta must hold only finite numbers (JSON has no NaN or infinity); every double in it
// is checked to read back bit-exactly before anything is written.
void write_checkpoint(const std::string& path, const SystemStateView& s, const nlohmann::json& meta,
                      const std::map<std::string, std::vector<double>>& arrays);
Checkpoint read_checkpoint(const std::string& path);

struct Specimen {
  SystemState state;
  nlohmann::json meta;
};

void write_specimen(const std::string& path, const SystemStateView& s, const nlohmann::json& meta);
Specimen read_specimen(const std::string& path);

}  // namespace gransweep
