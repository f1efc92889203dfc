// Resource caps of one run: values far beyond any study, so that a typo in a scene (a
// shear velocity 1e6 times too small, a sampling interval of 1e-9) is an error naming
// the field instead of a run that never ends or fills the disk.
#pragma once

#include <cstdint>

namespace gransweep {

// Time steps of one run (the paper's cyclic run takes 7e6; 1e10 is days at full speed).
constexpr double kMaxRunSteps = 1e10;
// Steps of a shear run's steady window (one cycle, cyclic) at least, so that its
// statistics have samples to average.
constexpr double kMinWindowSteps = 2;
// Samples of a shear run's series (series.h5 holds ~60 columns of doubles per sample).
constexpr double kMaxSeriesSamples = 1e6;
// Bytes of all snapshot files of one run, estimated as snapshots x particles x
// kSnapshotBytesPerParticle (measured: 165 B for the paper's 17,500-sphere snapshots).
constexpr double kMaxSnapshotBytes = 16.0 * (1ull << 30);
constexpr double kSnapshotBytesPerParticle = 170;
// Particles of a simple_shear specimen, generated or read from a file (the paper's has
// 17,500; 2e6 need about 2 GB of memory).
constexpr long long kMaxShearParticles = 2000000;
// Contact records per particle in a specimen or checkpoint file (a dense packing has
// about 6 contacts, and a record exists only while two spheres touch or keep history).
constexpr long long kMaxContactsPerParticle = 64;
// Neighbours within the cutoff of one particle: a sphere 30 times the smallest radius has
// about 4 (R/r + 1)^2 ~ 3800 of the smallest in contact; this allows a ratio of about 45.
constexpr long long kMaxNeighboursOfOneParticle = 8192;
// Bytes of a scene file (a free scene of 2e6 particles is about 300 MB of JSON) and of a
// specimen file (2e6 particles with 64 contact records each is about 17 GB; a real
// packing holds 6-10).
constexpr std::uint64_t kMaxSceneFileBytes = 512ull << 20;
constexpr std::uint64_t kMaxSpecimenFileBytes = 4ull << 30;
// Particles whose final state summary.json may list (about 250 bytes of JSON each).
constexpr long long kMaxFinalStateParticles = 100000;

}  // namespace gransweep
