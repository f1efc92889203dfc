// dem-sweep submit and status, end to end through the executable.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <string>
#include <vector>

#include "campaign_db.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"
#include "runner_test_support.hpp"

namespace {

using runner_test::Db;
using runner_test::dem_sweep;
using runner_test::quoted;
using runner_test::read_file;
using runner_test::ScratchDir;
using runner_test::write_file;
namespace fs = std::filesystem;

const char* const kBase = runner_test::kSmallShearBase;

std::string spec(const std::string& name, const std::string& rest) {
  return std::string(R"({"name":")") + name + R"(","base":)" + kBase + rest + "}";
}

// The job of a campaign whose mu_p is the given value.
std::string job_with_mu_p(Db& db, const std::string& mu_p) {
  return db.text(
      "SELECT job_hash FROM campaign_jobs WHERE json_extract(params_json, "
      "'$.\"/contact/mu_p\"') = " +
      mu_p);
}

}  // namespace

// --version, "help", a bare call and an unknown word: the version, the usage, and an error
// that names the word (exit 2, as for every invalid input).
TEST(DemSweepCli, VersionHelpAndUnknownSubcommands) {
  ScratchDir dir;
  auto r = dem_sweep("--version", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("dem-sweep ", 0), 0u) << r.out;
  r = dem_sweep("help", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Usage:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("submit"), std::string::npos) << r.out;
  r = dem_sweep("", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: a subcommand is required"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Usage:"), std::string::npos) << r.err;
  r = dem_sweep("frobnicate", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("error: unknown subcommand \"frobnicate\""), std::string::npos) << r.err;
}

TEST(DemSweepSubmit, SubmitTwiceAddsNoDuplicateJobs) {
  ScratchDir dir;
  write_file(dir / "grid.json",
             spec("grid", R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8],"/contact/mu_r":[0,0.4]})"));
  const std::string args =
      "submit " + quoted((dir / "grid.json").string()) + " --db " + quoted((dir / "c.db").string());
  auto r = dem_sweep(args, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "campaign 1: 6 jobs (6 new, 0 already done, 0 stale)");

  r = dem_sweep(args, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "campaign 1: 6 jobs (0 new, 0 already done, 0 stale)");

  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run'"), 6);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM campaigns"), 1);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM campaign_jobs"), 6);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'pending'"), 6);
  EXPECT_EQ(db.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
  EXPECT_EQ(db.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");
  // Each job's hash is the SHA-256 of its stored scene, and the campaign keeps the spec.
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND length(hash) = 64"), 6);
  EXPECT_EQ(db.text("SELECT name FROM campaigns"), "grid");
  EXPECT_EQ(db.text("SELECT code_version FROM campaigns"), gransweep::runner::code_version());
}

// A schema-1 database (before the Slurm executor) is read as it is and upgraded in place
// by the first command that writes it.
TEST(DemSweepSubmit, SchemaOneDatabaseIsUpgraded) {
  ScratchDir dir;
  write_file(dir / "grid.json", spec("grid", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  const std::string db_arg = " --db " + quoted((dir / "c.db").string());
  ASSERT_EQ(
      dem_sweep("submit " + quoted((dir / "grid.json").string()) + db_arg, dir.path()).exit_code,
      0);
  {
    Db db(dir / "c.db");
    db.exec("ALTER TABLE jobs DROP COLUMN slurm_job");
    db.exec("PRAGMA user_version = 1");
  }
  auto r = dem_sweep("status" + db_arg, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 jobs: 2 pending"), std::string::npos) << r.out;
  r = dem_sweep("retry" + db_arg, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM pragma_table_info('jobs') WHERE name = 'slurm_job'"),
            1);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM pragma_table_info('results') "
                      "WHERE name = 'window_before_steady_state'"),
            1);
  EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");
}

// The results columns schemas 3 and 4 added (runner/schema.sql, after summary_json).
const char* const kColumnsAfterSchemaTwo[] = {"mu_s_neff",
                                              "mu_e_neff",
                                              "mu_d_neff",
                                              "mu_stored_std",
                                              "mu_stored_sem",
                                              "mu_stored_neff",
                                              "steady_from_detected",
                                              "window_before_steady_state",
                                              "solid_fraction",
                                              "coordination_backbone",
                                              "rattler_fraction"};

// A schema-2 database with a done job is read as it is (status) and upgraded in place by
// the first command that writes it (here retry): the new columns appear, in the order of
// a created database, the old row keeps its values, and results_by_params is regenerated
// with the new columns.
TEST(DemSweepSubmit, SchemaTwoDatabaseIsUpgraded) {
  ScratchDir dir;
  write_file(dir / "grid.json", spec("grid", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  const std::string db_arg = " --db " + quoted((dir / "c.db").string());
  ASSERT_EQ(
      dem_sweep("submit " + quoted((dir / "grid.json").string()) + db_arg, dir.path()).exit_code,
      0);
  std::string created_columns, hash;
  {
    Db db(dir / "c.db");
    created_columns = db.text(
        "SELECT group_concat(name) FROM (SELECT name FROM pragma_table_info('results') "
        "ORDER BY name)");
    db.exec("DROP VIEW results_by_params");  // a view's columns cannot be dropped
    db.exec("DROP VIEW results_by_point");   // nor those it reads (and schema 2 had none)
    for (const char* c : kColumnsAfterSchemaTwo) {
      db.exec(std::string("ALTER TABLE results DROP COLUMN ") + c);
    }
    db.exec(
        "CREATE VIEW results_by_params AS SELECT c.campaign_id, r.mu_s_mean FROM campaign_jobs "
        "c LEFT JOIN results r ON r.job_hash = c.job_hash");
    db.exec("PRAGMA user_version = 2");
    hash = job_with_mu_p(db, "0.1");
    db.exec("UPDATE jobs SET state = 'done' WHERE hash = '" + hash + "'");
    db.exec("INSERT INTO results(job_hash, mu_s_mean, mu_s_sem) VALUES ('" + hash +
            "', 0.5, 0.01)");
  }
  auto r = dem_sweep("status" + db_arg, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 jobs: 1 pending, 0 running, 1 done"), std::string::npos) << r.out;
  {
    Db db(dir / "c.db");
    EXPECT_EQ(db.scalar("PRAGMA user_version"), 2);  // status only reads
  }
  r = dem_sweep("retry" + db_arg, dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
  // The same columns (appended in another order: the views list them in the generated one).
  EXPECT_EQ(db.text("SELECT group_concat(name) FROM (SELECT name FROM "
                    "pragma_table_info('results') ORDER BY name)"),
            created_columns);
  EXPECT_EQ(db.text("SELECT type FROM pragma_table_info('results') "
                    "WHERE name = 'window_before_steady_state'"),
            "INTEGER");
  EXPECT_EQ(db.text("SELECT mu_s_mean || ' ' || mu_s_sem || ' ' || "
                    "coalesce(window_before_steady_state, 'null') "
                    "FROM results WHERE job_hash = '" +
                    hash + "'"),
            "0.5 0.01 null");
  for (const char* c : kColumnsAfterSchemaTwo) {
    EXPECT_EQ(db.scalar(std::string("SELECT count(*) FROM pragma_table_info('results_by_params') "
                                    "WHERE name = '") +
                        c + "'"),
              1)
        << c;
  }
  EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");
}

TEST(DemSweepSubmit, OverlappingSpecReusesDoneJobs) {
  ScratchDir dir;
  const std::string db_arg = " --db " + quoted((dir / "c.db").string());
  write_file(dir / "a.json", spec("a", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  write_file(dir / "b.json", spec("b", R"(,"grid":{"/contact/mu_p":[0.40,0.8]})"));
  ASSERT_EQ(dem_sweep("submit " + quoted((dir / "a.json").string()) + db_arg, dir.path()).exit_code,
            0);
  {
    Db db(dir / "c.db");
    const std::string hash = job_with_mu_p(db, "0.4");
    ASSERT_EQ(hash.size(), 64u);
    db.exec("UPDATE jobs SET state = 'done', code_version = '" +
            std::string(gransweep::runner::code_version()) + "' WHERE hash = '" + hash + "'");
  }
  auto r = dem_sweep("submit " + quoted((dir / "b.json").string()) + db_arg, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "campaign 2: 2 jobs (1 new, 1 already done, 0 stale)");
  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run'"), 3);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done'"), 1);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM campaign_jobs"), 4);
}

TEST(DemSweepSubmit, StaleResultsAreReportedAndRerunOnlyWhenAsked) {
  ScratchDir dir;
  const std::string args =
      "submit " + quoted((dir / "a.json").string()) + " --db " + quoted((dir / "c.db").string());
  write_file(dir / "a.json", spec("a", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  ASSERT_EQ(dem_sweep(args, dir.path()).exit_code, 0);
  {
    Db db(dir / "c.db");
    db.exec("UPDATE jobs SET state = 'done', code_version = 'v0-old' WHERE hash = '" +
            job_with_mu_p(db, "0.1") + "'");
  }
  auto r = dem_sweep(args, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "campaign 1: 2 jobs (0 new, 0 already done, 1 stale)");
  EXPECT_NE(r.out.find("--rerun-stale"), std::string::npos) << r.out;
  {
    Db db(dir / "c.db");
    EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done'"), 1);
  }
  auto st = dem_sweep("status --db " + quoted((dir / "c.db").string()), dir.path());
  ASSERT_EQ(st.exit_code, 0) << st.err;
  EXPECT_NE(st.out.find("(1 stale)"), std::string::npos) << st.out;

  r = dem_sweep(args + " --rerun-stale", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'pending'"), 2);
}

TEST(DemSweepSubmit, BadSpecsExit2NamingTheFieldAndLeaveTheDbUnchanged) {
  ScratchDir dir;
  const fs::path db_path = dir / "c.db";
  write_file(dir / "good.json", spec("good", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  ASSERT_EQ(dem_sweep("submit " + quoted((dir / "good.json").string()) + " --db " +
                          quoted(db_path.string()),
                      dir.path())
                .exit_code,
            0);
  ASSERT_FALSE(fs::exists(dir / "c.db-wal"));
  const std::string before = read_file(db_path);
  ASSERT_FALSE(before.empty());

  std::string big = "[";
  for (int i = 0; i < 101; ++i) {
    if (i > 0) big += ',';
    big += std::to_string(i * 0.01);
  }
  big += "]";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"name":"x","base":)" + std::string(kBase) + R"(,"grid":{"/contact/mu_p":[0.1})",
       "/: invalid JSON"},
      {spec("x", R"(,"grid":{"/contact/mu_p":[0.1]},"colour":"red")"), "/colour: unknown key"},
      {spec("x", R"(,"repeats":"two")"), "/repeats: expected an integer"},
      {spec("x", R"(,"grid":{"/contact/mu_p":[]})"), "/grid/~1contact~1mu_p: expected an array"},
      {spec("x", R"(,"grid":{"/contact/mu_p":)" + big + R"(,"/contact/mu_r":)" + big + "}"),
       "/grid: the spec expands to 10201 jobs"},
      {spec("x", R"(,"grid":{"/contact/mu_p":[0.1,0.2,0.3]},"max_jobs":2)"),
       "/max_jobs: the spec expands to 3 jobs"},
      {spec("x", R"(,"grid":{"/contac/mu_p":[0.1]})"),
       "/grid/~1contac~1mu_p: the scene has no key /contac/mu_p"},
      {spec("x", R"(,"grid":{"/contact/mup":[0.1]})"),
       "/grid/~1contact~1mup: the scene has no key /contact/mup"},
      {spec("x", R"(,"grid":{"/contact/mu_p":[0.1,-0.1]})"),
       "/grid/~1contact~1mu_p/1: -0.1 is rejected by the scene schema: /contact/mu_p: expected a "
       "number >= 0"},
  };
  for (const auto& [text, expected] : cases) {
    write_file(dir / "bad.json", text);
    for (const fs::path& db : {db_path, dir / "never.db"}) {
      const auto r = dem_sweep(
          "submit " + quoted((dir / "bad.json").string()) + " --db " + quoted(db.string()),
          dir.path());
      EXPECT_EQ(r.exit_code, 2) << text;
      EXPECT_NE(r.err.find("error: " + expected), std::string::npos)
          << "expected: " << expected << "\ngot: " << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
    EXPECT_EQ(read_file(db_path), before) << text;
    EXPECT_FALSE(fs::exists(dir / "c.db-wal")) << text;
    EXPECT_FALSE(fs::exists(dir / "never.db")) << text;
  }
  // A missing spec file too.
  const auto r = dem_sweep("submit " + quoted((dir / "nope.json").string()) + " --db " +
                               quoted((dir / "never.db").string()),
                           dir.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot read sweep spec file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "never.db"));
}

TEST(DemSweepStatus, ListsCountsPerCampaign) {
  ScratchDir dir;
  const std::string db_arg = " --db " + quoted((dir / "c.db").string());
  write_file(dir / "a.json", spec("alpha", R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8]})"));
  write_file(dir / "b.json", spec("beta", R"(,"grid":{"/contact/mu_r":[0.1]})"));
  ASSERT_EQ(dem_sweep("submit " + quoted((dir / "a.json").string()) + db_arg, dir.path()).exit_code,
            0);
  ASSERT_EQ(dem_sweep("submit " + quoted((dir / "b.json").string()) + db_arg, dir.path()).exit_code,
            0);
  {
    Db db(dir / "c.db");
    db.exec(
        "UPDATE jobs SET state = 'failed', exit_code = 3, error = 'overlap too large\nmore' "
        "WHERE hash = '" +
        job_with_mu_p(db, "0.8") + "'");
    db.exec("UPDATE jobs SET state = 'running' WHERE hash = '" + job_with_mu_p(db, "0.1") + "'");
  }
  const std::string before = read_file(dir / "c.db");
  const auto r = dem_sweep("status" + db_arg, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("campaign 1 \"alpha\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": 3 jobs: 1 pending, 1 running, 0 done, 1 failed, 0 cancelled (0 stale)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("campaign 2 \"beta\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": 1 jobs: 1 pending, 0 running, 0 done, 0 failed, 0 cancelled (0 stale)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(": exit 3: overlap too large\n"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(dir / "c.db"), before);  // read-only

  const auto missing = dem_sweep("status --db " + quoted((dir / "none.db").string()), dir.path());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("no database"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir / "none.db"));
}

// Done jobs whose summary warns that the steady window starts before the detected steady
// state are listed under their campaign; sem warnings are counted.
TEST(DemSweepStatus, WarnsAboutWindowsThatStartBeforeTheSteadyState) {
  ScratchDir dir;
  const std::string db_arg = " --db " + quoted((dir / "c.db").string());
  write_file(dir / "a.json", spec("alpha", R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8]})"));
  ASSERT_EQ(dem_sweep("submit " + quoted((dir / "a.json").string()) + db_arg, dir.path()).exit_code,
            0);
  std::string early;
  {
    Db db(dir / "c.db");
    const char* const warnings[] = {
        R"x('["steady_window: starts at travelled strain 0.1000 (loading.steady_from), before the steady state MSER-5 detects in mu_s and mu_d from 0.1250 (steady_from_detected)", "mu_s_sem: no blocking plateau"]')x",
        R"('["mu_e_sem: no blocking plateau"]')", R"('[]')"};
    const char* const mu_p[] = {"0.1", "0.4", "0.8"};
    for (int k = 0; k < 3; ++k) {
      const std::string hash = job_with_mu_p(db, mu_p[k]);
      if (k == 0) early = hash;
      db.exec("UPDATE jobs SET state = 'done' WHERE hash = '" + hash + "'");
      db.exec("INSERT INTO results(job_hash, window_before_steady_state, summary_json) VALUES ('" +
              hash + "', " + (k == 0 ? "1" : "0") + ", '{\"warnings\": ' || " + warnings[k] +
              " || '}')");
    }
  }
  const auto r = dem_sweep("status" + db_arg, dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  warning: 1 done jobs start their steady window before the steady state"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("    " + early.substr(0, 12) +
                       ": steady_window: starts at travelled strain 0.1000"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("  note: 2 done jobs report a sem without a blocking plateau"),
            std::string::npos)
      << r.out;
}

// Only submit creates a database: run, retry and cancel on a wrong path exit 2 and leave
// no file behind.
TEST(DemSweepCommands, OnlySubmitCreatesADatabase) {
  ScratchDir dir;
  const std::string none = quoted((dir / "none.db").string());
  for (const std::string& args :
       {"run --db " + none, "retry --db " + none, "retry --db " + none + " --host h",
        "cancel --db " + none + " --campaign 1"}) {
    const auto r = dem_sweep(args, dir.path());
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("no database at"), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "none.db")) << args;
    EXPECT_FALSE(fs::exists(dir / "none.db.runner.lock")) << args;
  }
}

// Grid points that resolve to one scene are merged, and submit names each merged point,
// the point whose job it shares and the pointer whose values resolved alike.
TEST(DemSweepSubmit, MergedPointsAreNamedWithThePointerThatCollapsedThem) {
  ScratchDir dir;
  write_file(dir / "merge.json",
             spec("merge", R"(,"grid":{"/contact/mu_p":[0.1,0.4],)"
                           R"("/specimen/file":["a.h5","./a.h5","sub/../b.h5"]})"));
  const auto r = dem_sweep("submit " + quoted((dir / "merge.json").string()) + " --db " +
                               quoted((dir / "c.db").string()),
                           dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("campaign 1: 4 jobs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 grid points give the same resolved scene as another and were merged:"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find(R"(    {"/contact/mu_p":0.1,"/specimen/file":"./a.h5"} runs as )"
                       R"({"/contact/mu_p":0.1,"/specimen/file":"a.h5"} (/specimen/file )"
                       R"(resolves to the same scene))"),
            std::string::npos)
      << r.out;
}

namespace {

// The run plan's error for a scene, as dem-run gives it when it loads the scene (the
// kernel's check, linked by this test only).
std::string kernel_error(const std::string& scene) {
  try {
    gransweep::load_scene_text(scene);
  } catch (const gransweep::InvalidInput& e) {
    return e.errors().at(0);
  }
  ADD_FAILURE() << "the kernel accepts " << scene;
  return "";
}

// A --dem-run that records each start in `log`, then is the real dem-run.
fs::path counting_dem_run(const ScratchDir& dir, const fs::path& log) {
  const fs::path script = dir / "counting-dem-run";
  write_file(script, "#!/bin/sh\necho started >> " + quoted(log.string()) + "\nexec " +
                         quoted(DEM_RUN_PATH) + " \"$@\"\n");
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

}  // namespace

// A point that the contract accepts but whose run plan dem-run refuses (too many steps,
// a dt above the stable step) fails the submit with the kernel's own line, placed on the
// spec pointer and value of the point, exit 2, the database untouched; one dem-run checks
// all the distinct scenes of a submit.
TEST(DemSweepSubmit, RunPlanRefusalsExit2NamingThePointAndLeaveTheDbUnchanged) {
  ScratchDir dir;
  const fs::path db_path = dir / "c.db";
  const fs::path log = dir / "starts.log";
  const std::string dem_run = " --dem-run " + quoted(counting_dem_run(dir, log).string());
  write_file(dir / "good.json", spec("good", R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8]})"));
  auto r = dem_sweep("submit " + quoted((dir / "good.json").string()) + " --db " +
                         quoted(db_path.string()) + dem_run,
                     dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("3 jobs (3 new"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(log), "started\n");  // once for the three scenes
  const std::string before = read_file(db_path);

  const std::string slow = R"({"kind":"simple_shear","specimen":{"scale":0.03},)"
                           R"("loading":{"shear_velocity":1e-09}})";
  const std::string stiff_dt = R"({"kind":"simple_shear","specimen":{"scale":0.03},)"
                               R"("numerics":{"dt":1e-05}})";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {spec("x", R"(,"grid":{"/loading/shear_velocity":[0.01,1e-9],"/contact/mu_p":[0.2,0.3]})"),
       "/grid/~1loading~1shear_velocity/1: 1e-09 makes the scene invalid: " + kernel_error(slow)},
      {spec("x", R"(,"grid":{"/numerics/dt":[1e-9,1e-5]},"repeats":2)"),
       "/grid/~1numerics~1dt/1: 1e-05 makes the scene invalid: " + kernel_error(stiff_dt)},
      {R"({"name":"x","base":)" + slow + R"(,"grid":{"/contact/mu_p":[0.2,0.3]}})",
       "/base: " + kernel_error(slow)},
  };
  for (const auto& [text, expected] : cases) {
    write_file(dir / "bad.json", text);
    for (const fs::path& db : {db_path, dir / "never.db"}) {
      fs::remove(log);
      r = dem_sweep("submit " + quoted((dir / "bad.json").string()) + " --db " +
                        quoted(db.string()) + dem_run,
                    dir.path());
      EXPECT_EQ(r.exit_code, 2) << text;
      EXPECT_EQ(r.err, "error: " + expected + "\n") << text;
      EXPECT_TRUE(r.out.empty()) << r.out;
      EXPECT_EQ(read_file(log), "started\n") << text;
    }
    EXPECT_EQ(read_file(db_path), before) << text;
    EXPECT_FALSE(fs::exists(dir / "c.db-wal")) << text;
    EXPECT_FALSE(fs::exists(dir / "never.db")) << text;
  }
}

// Without a dem-run that answers (none at the path given, one that fails), submit cannot
// check the run plan: exit 1 naming the dem-run, the database untouched. A spec invalid
// otherwise is still exit 2 without starting any dem-run.
TEST(DemSweepSubmit, WithoutAWorkingDemRunSubmitExits1AndLeavesTheDbUnchanged) {
  ScratchDir dir;
  const fs::path db_path = dir / "c.db";
  write_file(dir / "a.json", spec("a", R"(,"grid":{"/contact/mu_p":[0.1,0.4]})"));
  ASSERT_EQ(
      dem_sweep("submit " + quoted((dir / "a.json").string()) + " --db " + quoted(db_path.string()),
                dir.path())
          .exit_code,
      0);
  const std::string before = read_file(db_path);
  write_file(dir / "b.json", spec("b", R"(,"grid":{"/contact/mu_p":[0.2]})"));
  write_file(dir / "garbling", "#!/bin/sh\necho '{\"ok\": true}'\n");
  fs::permissions(dir / "garbling", fs::perms::owner_all);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(dir / "no-such-dem-run").string(), "not an executable file"},
      {"/bin/false",
       "error: cannot check the scenes' run plan: /bin/false --check-scenes exited "
       "with status 1"},
      {(dir / "garbling").string(),
       "--check-scenes answered wrongly: answer 1 is not a JSON "
       "array of strings"},
  };
  for (const auto& [dem_run, expected] : cases) {
    for (const fs::path& db : {db_path, dir / "never.db"}) {
      const auto r = dem_sweep("submit " + quoted((dir / "b.json").string()) + " --db " +
                                   quoted(db.string()) + " --dem-run " + quoted(dem_run),
                               dir.path());
      EXPECT_EQ(r.exit_code, 1) << dem_run;
      EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
    EXPECT_EQ(read_file(db_path), before) << dem_run;
    EXPECT_FALSE(fs::exists(dir / "never.db")) << dem_run;
  }
  write_file(dir / "bad.json", spec("bad", R"(,"grid":{"/contact/mu_p":[-0.1]})"));
  const auto r = dem_sweep("submit " + quoted((dir / "bad.json").string()) + " --db " +
                               quoted(db_path.string()) + " --dem-run /bin/false",
                           dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/grid/~1contact~1mu_p/0: -0.1 is rejected"), std::string::npos) << r.err;
}
