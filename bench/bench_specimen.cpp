#include "bench_specimen.hpp"

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "gransweep/shear_run.hpp"
#include "gransweep/specimen.hpp"
#include "gransweep/state_file.hpp"

namespace gransweep::bench {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string preparation_key(const std::string& scene_file) {
  std::ifstream in(scene_file);
  const nlohmann::json scene = nlohmann::json::parse(in);
  nlohmann::json keyed;
  for (const char* k : {"specimen", "density", "contact", "numerics", "time"})
    keyed[k] = scene.contains(k) ? scene[k] : nullptr;
  keyed["normal_stress_kpa"] = scene.value("/loading/normal_stress_kpa"_json_pointer, 700.0);
  keyed["preparation_version"] = kPreparationVersion;
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : keyed.dump()) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

CachedSpecimen cached_specimen(const Scene& scene, const std::string& scene_file,
                               const std::string& cache_dir) {
  CachedSpecimen out;
  fs::create_directories(cache_dir);
  out.path = cache_dir + "/specimen-" + preparation_key(scene_file) + ".h5";
  if (!fs::exists(out.path)) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string work = out.path + ".prepare";
    fs::remove_all(work);
    prepare_specimen_only(scene, work);
    fs::rename(work + "/specimen.h5", out.path);
    fs::remove_all(work);
    out.prepare_seconds = seconds_since(t0);
  } else {
    out.from_cache = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  out.state = read_specimen(out.path).state;
  out.load_seconds = seconds_since(t0);
  return out;
}

}  // namespace gransweep::bench
