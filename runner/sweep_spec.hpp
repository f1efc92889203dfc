// Sweep specs (runner/sweep.schema.json): loading, validation and expansion into jobs.
//
// Every problem is reported against the JSON pointer of the SPEC field that causes it,
// e.g.
//   /grid/~1contact~1mup: the scene has no key /contact/mup (allowed: kn, ks, ...)
//   /grid/~1contact~1mu_p/2: -0.1 is rejected by the scene schema: /contact/mu_p: ...
//   /max_jobs: the spec expands to 12000 jobs (grid 100 x 120), above max_jobs = 10000
// and every expanded scene is validated (parse_scene_text, scene_data.hpp) before a sweep
// is returned. The run plan (the time step against the stable step, the step counts, a
// free scene's energies and overlaps) needs the kernel: given a RunPlanCheck (dem-sweep
// submit's asks dem-run, run_plan_check.hpp), the distinct scenes go to it once, after
// every other check has passed, and its errors are placed on spec pointers alike, e.g.
//   /grid/~1loading~1shear_velocity/1: 1e-09 makes the scene invalid: /loading/shear_velocity: ...
#pragma once

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gransweep::runner {

// One concrete job of a sweep.
struct SweepJob {
  std::string hash;        // SHA-256 of scene_text
  std::string scene_text;  // canonical resolved scene (gransweep/scene_fields.hpp)
  nlohmann::json params;   // scene pointer -> value set by the grid, zip and repeats
  // The shared specimen job this (simple_shear, no specimen.file) job waits for: the
  // preparation scene (preparation_scene_json, compact) and its SHA-256; empty otherwise.
  std::string specimen_hash;
  std::string specimen_text;
};

// A grid point whose resolved scene is that of an earlier point: the two differ only in
// swept values that resolve alike (0.4 and 0.40, dt_safety beside an explicit dt, ...).
struct MergedPoint {
  nlohmann::json params;              // the merged point's swept values
  nlohmann::json same_as;             // the earlier point's, whose job it shares
  std::vector<std::string> pointers;  // the swept pointers whose values differ
};

struct Sweep {
  std::string name;
  nlohmann::json spec;              // the spec, a file base replaced by the scene it names
  std::string spec_text;            // spec.dump(): canonical
  std::string spec_hash;            // SHA-256 of spec_text
  std::size_t points = 0;           // grid points x repeats, before merging identical scenes
  std::vector<SweepJob> jobs;       // distinct scenes, in expansion order
  std::vector<MergedPoint> merged;  // points - jobs.size() of them
};

constexpr long long kDefaultMaxJobs = 10000;

// The run plan's error lines of each scene text, in order ([] when it can run).
using RunPlanCheck =
    std::function<std::vector<std::vector<std::string>>(const std::vector<std::string>&)>;

// Throws gransweep::InvalidInput (one line per problem, each naming a spec pointer).
// spec_dir: the directory a relative base path (and an inline base's relative
// specimen.file) resolves against. Without check_run_plan the run plan is not checked.
Sweep load_sweep_text(const std::string& text, const std::string& spec_dir,
                      const RunPlanCheck& check_run_plan = {});
Sweep load_sweep_file(const std::string& path, const RunPlanCheck& check_run_plan = {});

// The job of one scene document (validated, resolved, hashed, with its shared specimen
// job when it has one) and the swept values that made it. Throws InvalidInput.
SweepJob make_job(const std::string& scene_text, const std::string& source_dir,
                  nlohmann::json params);

}  // namespace gransweep::runner
