// HDF5 files: checkpoints and specimens (lossless SystemState), time series, and
// particle snapshots with an XDMF sidecar for ParaView.
//
// SystemState layout (group G, e.g. /system). Every double is IEEE f64, so a write and
// a read give back the same bits:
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

#include <H5Cpp.h>

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "gransweep/system_state.hpp"

namespace gransweep {

void write_system_state(H5::Group& g, const SystemState& s);
SystemState read_system_state(const H5::Group& g);

struct Checkpoint {
  SystemState state;
  nlohmann::json meta;
  std::map<std::string, std::vector<double>> arrays;
};

// meta must hold only finite numbers (JSON has no NaN or infinity); every double in it
// is checked to read back bit-exactly before anything is written.
void write_checkpoint(const std::string& path, const SystemState& s, const nlohmann::json& meta,
                      const std::map<std::string, std::vector<double>>& arrays);
Checkpoint read_checkpoint(const std::string& path);

struct Specimen {
  SystemState state;
  nlohmann::json meta;
};

void write_specimen(const std::string& path, const SystemState& s, const nlohmann::json& meta);
Specimen read_specimen(const std::string& path);

// Series file: one 1-D double dataset per column at the root, named by `name`, with
// string attributes `units` and `description`. Root attributes come from a JSON object:
// strings as strings, integers as int64/uint64, other numbers as doubles, booleans as
// uint8, anything else as its JSON text.
struct SeriesColumn {
  std::string name, unit, description;
  std::vector<double> values;
};

void write_series(const std::string& path, const std::vector<SeriesColumn>& columns,
                  const nlohmann::json& attributes);

// One particle snapshot. stress is the particle's mean stress tensor (paper eq. 16),
// row-major sigma_ij, compression positive (Pa); sigma_max its largest principal stress.
struct Snapshot {
  double strain = 0, time = 0;
  std::uint64_t step = 0;
  std::vector<Vec3> x, v, w;
  std::vector<double> r;
  std::vector<std::uint8_t> group;
  std::vector<std::array<double, 9>> stress;
  std::vector<double> sigma_max;
};

// Writes h5_path (/positions, /velocities, /angular_velocities, /radius, /group,
// /stress, /sigma_max, each with a `units` attribute, and /point_ids 0..N-1, the
// Polyvertex connectivity, without which ParaView's Xdmf3 reader makes no cells; root
// attributes strain, time, step) and the XDMF 3 sidecar h5_path with extension .xmf,
// which refers to the .h5 by file name only so the pair can be moved together.
void write_snapshot(const std::string& h5_path, const Snapshot& s);

// A temporal collection of snapshots for ParaView to step through. Each entry is the
// time and a snapshot's .h5 (or .xmf) path; the snapshot's grid is repeated in the
// collection with the .h5 referred to relative to the collection's directory.
void write_snapshot_collection(const std::string& xmf_path,
                               const std::vector<std::pair<double, std::string>>& time_and_files);

}  // namespace gransweep
