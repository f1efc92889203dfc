// dem-bench: whole-run benchmark of the kernel on a sheared specimen.
//
//   dem-bench [--scene FILE] [--threads N] [--steps K] [--repeats R] [--effects]
//             [--tile NX,NZ [--spatial-order]] [--export-lammps FILE]
//
// Prepares the scene's specimen once (cached under the build tree), then shears it for K
// timed steps, R times, and reports the median. --tile shears NX x NZ copies of it side
// by side in x and z (specimen_tiling.hpp) instead, e.g. 8,8 for 1.12e6 spheres of the
// paper base case; --spatial-order then numbers the copies along one Morton curve through
// the whole box (spatial_order.hpp), as a specimen prepared at that size would be, instead
// of tile by tile. --effects also times the scene with each
// effect switched off, interleaved with the full scene, and prints each effect's cost.
// --export-lammps writes the specimen as a LAMMPS data file instead of timing anything
// (lammps_data.hpp), and the JSON line then holds what LAMMPS needs to run it the same way
// (scripts/bench-vs-lammps). The last stdout line is one JSON object with the figures.
#include <omp.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_specimen.hpp"
#include "gransweep/contact_models/registry.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/exit_codes.hpp"
#include "gransweep/spatial_order.hpp"
#include "gransweep/specimen_tiling.hpp"
#include "gransweep/state_file.hpp"
#include "gransweep/summary.hpp"
#include "lammps_data.hpp"
#include "shear_bench.hpp"

namespace {

using namespace gransweep;
using namespace gransweep::bench;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The process's peak resident set, VmHWM of /proc/self/status (KiB). Not getrusage's
// ru_maxrss: Linux carries that over exec, so a dem-bench started by a large parent (a
// Python script) would report the parent's peak when it is the larger.
double peak_rss_mb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  rusage u{};  // no /proc: the inherited figure is better than none
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// One line of the effect table: how the scene is changed to leave the effect out.
struct Variant {
  std::string name;
  std::function<void(Scene&, ShearBenchOptions&)> apply;
};

void use_hertz_mindlin(ContactParams& c) {
  c.normal_model = NormalModels::index_of("hertz");
  c.tangential_model = TangentialModels::index_of("mindlin");
  c.youngs_modulus = 5.1e8;
  c.poisson_ratio = 0.25;
}

std::vector<Variant> effect_variants() {
  return {
      {"full scene", [](Scene&, ShearBenchOptions&) {}},
      {"no rolling", [](Scene& s, ShearBenchOptions&) { s.contact.mu_r = 0; }},
      {"no twisting", [](Scene& s, ShearBenchOptions&) { s.contact.mu_tw = 0; }},
      {"no damping", [](Scene& s, ShearBenchOptions&) { s.contact.damping = 0; }},
      {"no energy ledger", [](Scene&, ShearBenchOptions& o) { o.energy_ledger = false; }},
      {"normal + Coulomb only",
       [](Scene& s, ShearBenchOptions&) {
         s.contact.mu_r = 0;
         s.contact.mu_tw = 0;
         s.contact.damping = 0;
       }},
      {"with gravity (9.81 m/s^2 in -y)",
       [](Scene&, ShearBenchOptions& o) { o.gravity = Vec3(0, -9.81, 0); }},
      {"stress every step (not on demand)",
       [](Scene&, ShearBenchOptions& o) { o.stress_every_step = true; }},
      // The other contact models on the same packing (registry.hpp). E = 5.1e8 Pa, nu 0.25
      // gives the paper's K_n = 12000 N/m as the Hertz tangent stiffness of two mean spheres
      // (R* = 64 um) at the paper's mean contact force (about 0.06 N).
      {"twisting coupled (one cap)",
       [](Scene& s, ShearBenchOptions&) {
         s.contact.twisting_model = TwistingModels::index_of("coupled");
       }},
      {"hertz + mindlin", [](Scene& s, ShearBenchOptions&) { use_hertz_mindlin(s.contact); }},
      {"hertz + mindlin, twisting coupled",
       [](Scene& s, ShearBenchOptions&) {
         use_hertz_mindlin(s.contact);
         s.contact.twisting_model = TwistingModels::index_of("coupled");
       }},
  };
}

nlohmann::json phases_json(const StepPhaseTimes& p, double steps) {
  const double ms = 1e3 / steps;
  return {
      {"integrate_ms_per_step", p.integrate * ms}, {"neighbor_ms_per_step", p.neighbor * ms},
      {"contacts_ms_per_step", p.contacts * ms},   {"gather_ms_per_step", p.gather * ms},
      {"ledger_ms_per_step", p.ledger * ms},       {"thread_idle_ms_per_step", p.thread_idle * ms}};
}

// The default scene and specimen cache: those of the build tree, or for an installed
// dem-bench (P/bin, with the scenes in P/share/gransweep) the installed scene and a
// per-user cache, so an install works without its source and build trees.
struct Defaults {
  std::string scene_file = GRANSWEEP_SOURCE_DIR "/sweeps/scenes/paper-base.json";
  std::string cache_dir = GRANSWEEP_BINARY_DIR "/bench-cache";
};

Defaults defaults() {
  Defaults d;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path installed =
      exe.parent_path() / ".." / "share" / "gransweep" / "sweeps" / "scenes" / "paper-base.json";
  if (ec || !std::filesystem::exists(installed, ec)) return d;
  d.scene_file = installed.lexically_normal().string();
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path cache = xdg && *xdg     ? std::filesystem::path(xdg)
                                      : home && *home ? std::filesystem::path(home) / ".cache"
                                                      : std::filesystem::temp_directory_path();
  d.cache_dir = (cache / "gransweep" / "bench-cache").string();
  return d;
}

// What a LAMMPS run of the specimen needs besides the data file: the shear run's time step
// and skin, the contact law's parameters and the loading.
nlohmann::json lammps_export_json(const Scene& scene, const SystemConfig& config,
                                  const std::string& file, const LammpsData& data) {
  const ContactParams& c = scene.contact;
  nlohmann::json out = to_json(data);
  out["data_file"] = file;
  std::size_t particles = 0;
  for (const LammpsAtomType& t : data.types) particles += t.count;
  out["particles"] = particles;
  out["dt"] = config.dt;
  out["skin"] = config.skin_length;
  out["contact"] = {
      {"normal", NormalModels::names[c.normal_model]},
      {"tangential", TangentialModels::names[c.tangential_model]},
      {"twisting", TwistingModels::names[c.twisting_model]},
      {"rolling_stiffness", kRollingStiffnessModelTable.models[c.rolling_stiffness_model].name},
      {"kn", c.kn},
      {"ks", c.ks},
      {"kr", c.kr},
      {"ktw", c.ktw},
      {"er", c.er},
      {"mu_p", c.mu_p},
      {"mu_r", c.mu_r},
      {"mu_tw", c.mu_tw},
      {"damping", c.damping}};
  out["shear_velocity"] = scene.loading.shear_velocity;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dem-bench: particle-steps per second of a sheared specimen"};
  const Defaults found = defaults();
  std::string scene_file = found.scene_file;
  std::string cache_dir = found.cache_dir;
  int threads = 1, repeats = 3;
  bool spatial = false;
  std::uint64_t steps = 1000, warmup = 100;
  bool effects = false, phases = false;
  std::vector<int> tile{1, 1};
  std::string export_lammps;
  app.add_option("--scene", scene_file, "simple_shear scene (default: the paper base case)");
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 256));
  app.add_option("--steps", steps, "timed shear steps per repeat")->check(CLI::Range(1, 100000000));
  app.add_option("--warmup", warmup, "untimed shear steps before each repeat");
  app.add_option("--repeats", repeats, "repeats (median reported)")->check(CLI::Range(1, 1000));
  app.add_option("--cache", cache_dir, "directory of cached specimens");
  app.add_flag("--effects", effects, "also time each effect switched off (effect-cost table)");
  app.add_flag("--phases", phases, "time each phase of the step");
  app.add_option("--tile", tile, "shear NX x NZ copies of the specimen, side by side in x and z")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(1, 1024));
  app.add_flag("--spatial-order", spatial,
               "with --tile: number the tiled particles along one Morton curve through the "
               "whole box (default: tile by tile)")
      ->needs("--tile");
  app.add_option("--export-lammps", export_lammps,
                 "write the specimen as a LAMMPS data file and exit (no timing)");
  app.set_version_flag("--version", version_line("dem-bench"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Help and --version exit 0; a bad option exits 2, as in dem-run and dem-sweep.
    const int code = app.exit(e);
    return code == 0 ? exit_code::kDone : exit_code::kInvalidInput;
  }
  omp_set_num_threads(threads);

  try {
    const Scene scene = load_scene_file(scene_file);
    if (scene.kind != gransweep::SceneKind::kSimpleShear)
      throw std::runtime_error("dem-bench needs a simple_shear scene");
    CachedSpecimen specimen = cached_specimen(scene, scene_file, cache_dir);
    std::printf("specimen: %s (%zu particles), %s, loaded in %.2f s\n", specimen.path.c_str(),
                specimen.state.particles.size(),
                specimen.from_cache ? "from cache" : "prepared now", specimen.load_seconds);
    if (!specimen.from_cache) std::printf("preparation: %.1f s\n", specimen.prepare_seconds);
    if (!export_lammps.empty()) {
      const SystemConfig config = shear_config(scene, specimen.state);
      const LammpsData data = write_lammps_data(export_lammps, specimen.state, config.skin_length);
      std::cout << lammps_export_json(scene, config, export_lammps, data).dump() << std::endl;
      return 0;
    }

    std::vector<Variant> variants = effect_variants();
    if (!effects) variants.resize(1);
    std::vector<SystemConfig> configs;
    for (const Variant& v : variants) {
      Scene s = scene;
      ShearBenchOptions o;
      v.apply(s, o);
      configs.push_back(shear_config(s, specimen.state));
    }
    // Each repeat gets its specimen afresh from the file and hands it over to the System,
    // so the process holds one copy of the state, as dem-run does (its peak memory is the
    // kernel's, plus the original when tiled).
    const TileCounts tiles{tile[0], 1, tile[1]};
    const std::size_t base_particles = specimen.state.particles.size();
    specimen.state = SystemState{};
    double tile_seconds = 0;
    auto fresh_specimen = [&] {
      SystemState s = read_specimen(specimen.path).state;
      if (tiles == TileCounts{1, 1, 1}) return s;
      const auto t0 = std::chrono::steady_clock::now();
      SystemState tiled = tile_specimen(s, tiles);
      if (spatial) {
        // One Morton curve through the whole tiled box, as a specimen prepared at that
        // size would be numbered (tile-major copies are each in their own order).
        const auto& x = tiled.particles.x;
        Vec3 lo = x.empty() ? Vec3::Zero() : x[0];
        for (const Vec3& xp : x) lo = lo.cwiseMin(xp);
        const double r_max = *std::max_element(tiled.particles.r.begin(), tiled.particles.r.end());
        tiled = renumbered(tiled, spatial_order(x, 2 * r_max, lo));
      }
      tile_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return tiled;
    };
    std::vector<std::vector<ShearBenchResult>> runs(variants.size());
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t v = 0; v < variants.size(); ++v) {
        Scene s = scene;
        ShearBenchOptions o;
        o.steps = steps;
        o.warmup_steps = warmup;
        o.phase_timing = phases;
        variants[v].apply(s, o);
        runs[v].push_back(shear_steps(s, fresh_specimen(), configs[v], o));
        std::fprintf(stderr, "  repeat %d %-36s %.3e particle-steps/s\n", r + 1,
                     variants[v].name.c_str(), runs[v].back().particle_steps_per_second);
      }
    }

    auto median_rate = [&](std::size_t v) {
      std::vector<double> rates;
      for (const auto& x : runs[v]) rates.push_back(x.particle_steps_per_second);
      return median(rates);
    };
    const ShearBenchResult& last = runs[0].back();
    const double rate = median_rate(0);
    const double per_particle = last.touching_contacts / static_cast<double>(last.particles);
    std::printf(
        "shear: %llu steps x %d repeats, %d thread(s): median %.3e particle-steps/s "
        "(%.2f ms/step)\n",
        static_cast<unsigned long long>(steps), repeats, threads, rate,
        1e3 * static_cast<double>(last.particles) / rate);
    std::printf(
        "contacts: %.2f touching per particle (coordination %.2f), %.2f listed pairs "
        "per particle, %llu neighbour builds per repeat\n",
        per_particle, 2 * per_particle, last.listed_pairs / last.particles,
        static_cast<unsigned long long>(last.neighbor_builds));

    nlohmann::json out = {{"scene", scene_file},
                          {"particles", last.particles},
                          {"steps", steps},
                          {"repeats", repeats},
                          {"threads", threads},
                          {"dt", last.dt},
                          {"contacts_per_particle", per_particle},
                          {"coordination_number", 2 * per_particle},
                          {"listed_pairs_per_particle", last.listed_pairs / last.particles},
                          {"neighbor_builds", last.neighbor_builds},
                          {"particle_steps_per_second", rate},
                          {"energy_balance_error", last.energy_balance_error},
                          {"specimen_from_cache", specimen.from_cache},
                          {"prepare_seconds", specimen.prepare_seconds},
                          {"specimen_load_seconds", specimen.load_seconds},
                          {"tile", {tiles[0], tiles[2]}},
                          {"spatial_order", spatial},
                          {"base_particles", base_particles},
                          {"tile_seconds", tile_seconds}};
    nlohmann::json all = nlohmann::json::array(), all_cpu = nlohmann::json::array();
    std::vector<double> cpu_rates;
    for (const auto& x : runs[0]) {
      all.push_back(x.particle_steps_per_second);
      all_cpu.push_back(x.particle_steps_per_cpu_second);
      cpu_rates.push_back(x.particle_steps_per_cpu_second);
    }
    out["particle_steps_per_second_each"] = all;
    // Per CPU second of the whole process (all threads): on a busy machine closer to
    // what the code costs than wall time; per thread when divided by threads.
    out["particle_steps_per_cpu_second"] = median(cpu_rates);
    out["particle_steps_per_cpu_second_each"] = all_cpu;
    if (phases) {
      out["phases"] = phases_json(last.phases, static_cast<double>(steps));
      for (auto& [k, val] : out["phases"].items())
        std::printf("  %-24s %.3f\n", k.c_str(), val.get<double>());
    }
    if (effects) {
      std::printf(
          "\n| variant | particle-steps/s (median of %d) | time vs full scene |\n"
          "| --- | ---: | ---: |\n",
          repeats);
      nlohmann::json table = nlohmann::json::array();
      for (std::size_t v = 0; v < variants.size(); ++v) {
        const double rv = median_rate(v);
        const double relative = rate / rv - 1.0;  // time per step relative to the full scene
        std::printf("| %s | %.3e | %+.1f %% |\n", variants[v].name.c_str(), rv, 100 * relative);
        table.push_back({{"variant", variants[v].name},
                         {"particle_steps_per_second", rv},
                         {"time_relative_to_full", relative}});
      }
      out["effects"] = table;
    }
    out["peak_rss_mb"] = peak_rss_mb();
    std::cout << out.dump() << std::endl;
  } catch (const InvalidInput& e) {
    std::cerr << "dem-bench: invalid scene:\n" << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dem-bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
