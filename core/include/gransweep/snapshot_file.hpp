// Particle snapshots (HDF5) with an XDMF 3 sidecar, and a temporal collection of them,
// for ParaView and meshio.
//
// Errors as in state_file.hpp: HDF5 failures as std::runtime_error naming the file,
// invalid arguments as std::invalid_argument; call from one thread at a time.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gransweep/box.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// One particle snapshot. stress is the particle's mean stress tensor (paper eq. 16),
// row-major sigma_ij, compression positive (Pa); sigma_max its largest principal stress.
struct Snapshot {
  double strain = 0;            // shear strain u / h0, signed
  double travelled_strain = 0;  // strain travelled (|increments| summed): the time axis
  double time = 0;              // simulation time (s)
  std::uint64_t step = 0;
  Box box;  // the cell: lengths and periodic axes (not sheared: the platens shear)
  std::vector<Vec3> x, v, w;
  std::vector<double> r;
  std::vector<std::uint8_t> group;
  std::vector<std::array<double, 9>> stress;
  std::vector<double> sigma_max;
};

// Writes h5_path (/positions, /velocities, /angular_velocities, /radius, /group,
// /stress, /sigma_max, each with a `units` attribute, and /point_ids 0..N-1, the
// Polyvertex connectivity; root attributes strain, travelled_strain, time, step,
// box_size_m and periodic) and the XDMF 3 sidecar h5_path with extension .xmf, which
// refers to the .h5 by file name only so the pair can be moved together. The sidecar is
// one Uniform grid without <Time> (meshio.read takes nothing else); its header comment
// repeats the root attributes.
void write_snapshot(const std::string& h5_path, const Snapshot& s);

// A temporal collection of snapshots (each a .h5 or .xmf path), in order. The time of
// each is its travelled_strain, read from the .h5 with the rest of the root attributes,
// which go in <Information> elements; the grid is repeated with the .h5 referred to
// relative to the collection's directory.
void write_snapshot_collection(const std::string& xmf_path, const std::vector<std::string>& files);

}  // namespace gransweep
