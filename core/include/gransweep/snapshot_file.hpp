// Particle snapshots (HDF5) with an XDMF 3 sidecar, and a temporal collection of them,
// for ParaView.
//
// Errors as in state_file.hpp: HDF5 failures as std::runtime_error naming the file,
// invalid arguments as std::invalid_argument; call from one thread at a time.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gransweep/vec.hpp"

namespace gransweep {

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
