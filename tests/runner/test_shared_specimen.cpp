// Shared specimens: simple_shear jobs that prepare the same specimen wait for one
// specimen job (dem-run --prepare-only) and shear its specimen.h5, to the same result as
// each preparing its own specimen.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/exit_codes.hpp"
#include "runner_test_support.hpp"

namespace {

using runner_test::Db;
using runner_test::dem_sweep;
using runner_test::quoted;
using runner_test::read_file;
using runner_test::ScratchDir;
using runner_test::write_file;
namespace fs = std::filesystem;
using json = nlohmann::json;
const json kShearBase = json::parse(R"({"kind": "simple_shear", "specimen": {"scale": 0.03},
    "numerics": {"rotational_inertia_scale": 100},
    "loading": {"max_strain": 0.02, "steady_from": 0.005}})");

void submit_grid(const ScratchDir& dir, const fs::path& db, const json& grid) {
  write_file(dir / "spec.json",
             json{{"name", "shared"}, {"base", kShearBase}, {"grid", grid}}.dump());
  auto r =
      dem_sweep("submit " + quoted((dir / "spec.json").string()) + " --db " + quoted(db.string()),
                dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace

TEST(SharedSpecimen, OneSpecimenJobServesBothShearJobsWithIdenticalResults) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  const fs::path runs = fs::absolute(fs::path(db.string() + ".runs")).lexically_normal();
  submit_grid(dir, db, {{"/contact/mu_p", {0.0, 0.4}}});
  Db d(db);
  ASSERT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE role = 'specimen'"), 1);
  ASSERT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE role = 'run'"), 2);
  const std::string spec_hash = d.text("SELECT hash FROM jobs WHERE role = 'specimen'");
  EXPECT_EQ(
      d.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND depends_on = '" + spec_hash + "'"),
      2);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM campaign_jobs"), 2);
  // The preparation scene: the preparation's friction, no shear loading, no output.
  const json prep = json::parse(d.text("SELECT scene_json FROM jobs WHERE role = 'specimen'"));
  EXPECT_FALSE(prep.contains("output"));
  EXPECT_EQ(prep["contact"]["mu_p"], prep["specimen"]["preparation"]["mu_p"]);
  EXPECT_EQ(prep["loading"]["max_strain"], 0.25);  // the default, not the base's 0.02

  auto r = dem_sweep("run --db " + quoted(db.string()) + " --workers 2", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The campaign's 2 jobs, as status counts them; the shared preparation apart.
  EXPECT_NE(r.err.find("finished: 2 done, 0 failed; shared specimens: 1 prepared"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(d.text("SELECT state || ' ' || attempts FROM jobs WHERE role = 'specimen'"), "done 1");
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done' AND "
                     "attempts = 1"),
            2);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results WHERE job_hash = '" + spec_hash + "'"), 0);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results_by_params"), 2);
  const fs::path specimen_file = runs / spec_hash / "specimen.h5";
  EXPECT_TRUE(fs::exists(specimen_file));
  EXPECT_NE(read_file(runs / spec_hash / "worker.log").find("--prepare-only"), std::string::npos);
  EXPECT_EQ(json::parse(read_file(runs / spec_hash / "summary.json"))["kind"], "specimen");

  // Each run job sheared the shared specimen, and equals the same scene run directly
  // with dem-run (preparing its own specimen), bit for bit.
  const auto jobs = d.rows("SELECT hash, scene_json FROM jobs WHERE role = 'run' ORDER BY hash");
  ASSERT_EQ(jobs.size(), 2u);
  for (const auto& row : jobs) {
    const std::string& hash = row[0];
    const json worker_scene = json::parse(read_file(runs / hash / "scene.json"));
    EXPECT_EQ(worker_scene["specimen"]["file"], specimen_file.string());
    const json scene = json::parse(row[1]);
    EXPECT_FALSE(scene["specimen"].contains("file"));
    const fs::path direct = dir / ("direct-" + hash.substr(0, 8));
    write_file(dir / (hash + ".json"), scene.dump(2));
    const std::string command = std::string(DEM_RUN_PATH) + " " +
                                quoted((dir / (hash + ".json")).string()) + " --out " +
                                quoted(direct.string()) + " --quiet >/dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    const json want = json::parse(read_file(direct / "summary.json"));
    const json got =
        json::parse(d.text("SELECT summary_json FROM results WHERE job_hash = '" + hash + "'"));
    for (const char* c : {"mu_s_mean", "mu_s_std", "mu_s_sem", "mu_e_mean", "mu_d_mean",
                          "mu_stored_mean", "energy_balance_error", "coordination",
                          "sliding_fraction", "sigma_n_mean", "dt", "steps", "particles"}) {
      EXPECT_EQ(got[c], want[c]) << c;
    }
    EXPECT_EQ(got["energy_fraction"], want["energy_fraction"]);
    EXPECT_EQ(got["regime"], want["regime"]);
  }
}

TEST(SharedSpecimen, FailedSpecimenJobFailsItsRunJobs) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit_grid(dir, db, {{"/contact/mu_p", {0.0, 0.4}}});
  {
    Db d(db);
    // A preparation that cannot be run (dem-run rejects it: exit 2, not retried).
    d.rows(
        "UPDATE jobs SET scene_json = '{\"kind\": \"simple_shear\", \"nonsense\": 1}' "
        "WHERE role = 'specimen'");
  }
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --workers 2 --quiet", dir.path());
  ASSERT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  Db d(db);
  const std::string spec_hash = d.text("SELECT hash FROM jobs WHERE role = 'specimen'");
  EXPECT_EQ(d.text("SELECT state FROM jobs WHERE role = 'specimen'"), "failed");
  // Their error carries the specimen job's, so status can say why.
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'failed' AND "
                     "attempts = 0 AND error = 'specimen job " +
                     spec_hash +
                     " failed' || char(10) || (SELECT error FROM jobs WHERE "
                     "role = 'specimen')"),
            2);
  r = dem_sweep("status --db " + quoted(db.string()), dir.path());
  EXPECT_NE(r.out.find("specimen job " + spec_hash + " failed: error: /nonsense"),
            std::string::npos)
      << r.out;
}
