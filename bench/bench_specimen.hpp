// The consolidated specimen a benchmark shears, prepared once and cached on disk so a
// repeated benchmark starts in seconds.
#pragma once

#include <string>

#include "gransweep/scene.hpp"
#include "gransweep/system_state.hpp"

namespace gransweep::bench {

struct CachedSpecimen {
  SystemState state;
  std::string path;            // the cache file
  double prepare_seconds = 0;  // 0 when it came from the cache
  double load_seconds = 0;     // reading the cache file
  bool from_cache = false;
};

// Key of everything the preparation depends on in the scene file's JSON (specimen,
// density, contact, numerics, time, normal stress): FNV-1a of its canonical text.
std::string preparation_key(const std::string& scene_file);

// Reads cache_dir/specimen-<key>.h5, or prepares the specimen and writes it there.
CachedSpecimen cached_specimen(const Scene& scene, const std::string& scene_file,
                               const std::string& cache_dir);

}  // namespace gransweep::bench
