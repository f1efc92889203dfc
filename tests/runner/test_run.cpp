// dem-sweep run, retry and cancel, end to end: real dem-sweep and dem-run processes on
// small free scenes (a 2-sphere impact, 0.1-0.5 s per job) and one small shear scene.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "campaign_db.hpp"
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
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

// A spinning 150 um sphere hits a 100 um one: ~20000 steps per 0.0002 s of duration.
json free_base(double duration = 0.0002) {
  json s = json::parse(R"({
    "kind": "free",
    "box": { "size": [0.002, 0.002, 0.002], "periodic": [true, true, true] },
    "particles": [
      { "x": [0.00080, 0.0010, 0.0010], "v": [ 0.5, 0.1, 0.0], "w": [0, 0, 200], "r": 0.00015 },
      { "x": [0.00122, 0.0011, 0.0010], "v": [-0.5, 0.0, 0.0], "w": [0, 0, 0],   "r": 0.00010 }
    ],
    "time": { "dt_safety": 0.15 }
  })");
  s["time"]["duration"] = duration;
  return s;
}

// Writes a spec with an inline base and the given grid; returns its path.
fs::path write_spec(const ScratchDir& dir, const std::string& name, const json& base,
                    const json& grid) {
  const fs::path path = dir / (name + ".json");
  write_file(path, json{{"name", name}, {"base", base}, {"grid", grid}}.dump());
  return path;
}

void submit(const fs::path& spec, const fs::path& db, const ScratchDir& dir) {
  auto r =
      dem_sweep("submit " + quoted(spec.string()) + " --db " + quoted(db.string()), dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
}
// dem-sweep as a child process (stdout and stderr into files in dir).
pid_t spawn_dem_sweep(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all = {DEM_SWEEP_PATH};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for a child; its exit code, -signal, or -1000 on timeout (then it is killed).
int wait_child(pid_t pid, double timeout_s = 60) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (true) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (Clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Live (non-zombie) dem-run processes whose command line mentions `needle`.
std::vector<pid_t> dem_runs_mentioning(const std::string& needle) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_file(e.path() / "stat");
    const auto paren = stat.rfind(')');
    if (paren == std::string::npos || paren + 2 >= stat.size() || stat[paren + 2] == 'Z') continue;
    const std::string cmd = read_file(e.path() / "cmdline");
    if (cmd.find("dem-run") != std::string::npos && cmd.find(needle) != std::string::npos) {
      out.push_back(static_cast<pid_t>(std::stol(name)));
    }
  }
  return out;
}

// Waits until no dem-run mentions the directory (orphans die with their runner).
bool no_workers_left(const std::string& needle, double timeout_s = 5) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!dem_runs_mentioning(needle).empty()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

std::vector<std::string> run_args(const fs::path& db, int workers,
                                  const std::vector<std::string>& extra = {}) {
  std::vector<std::string> a = {"run", "--db", db.string(), "--workers", std::to_string(workers)};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// summary.json minus what depends on the machine's speed.
json comparable(const std::string& summary_text) {
  json s = json::parse(summary_text);
  s.erase("wall_seconds");
  s.erase("particle_steps_per_second");
  return s;
}

std::map<std::string, json> results_by_hash(Db& db) {
  std::map<std::string, json> out;
  for (const auto& row : db.rows("SELECT job_hash, summary_json FROM results")) {
    out[row[0]] = comparable(row[1]);
  }
  return out;
}

fs::path runs_dir(const fs::path& db) {
  return fs::path(db.string() + ".runs");
}

}  // namespace

// (a) Six free jobs, two workers: all done, and every results row holds what the run's
// summary.json says.
TEST(DemSweepRun, FreeCampaignWithTwoWorkers) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "free6", free_base(), {{"/contact/mu_p", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}}}),
         db, dir);
  const auto t0 = Clock::now();
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --workers 2", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("done 6 / running 0 / failed 0 / pending 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("finished: 6 done, 0 failed"), std::string::npos) << r.err;
  std::cout << "6 free jobs, 2 workers: "
            << std::chrono::duration<double>(Clock::now() - t0).count() << " s\n";

  Db d(db);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'done' AND attempts = 1 AND "
                     "exit_code = 0 AND finished IS NOT NULL AND pid IS NOT NULL"),
            6);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 6);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM provenance p JOIN jobs j ON j.hash = p.job_hash "
                     "WHERE p.code_version = j.code_version AND p.seed IS NULL"),
            6);
  for (const auto& row : d.rows("SELECT hash, run_dir FROM jobs")) {
    const std::string hash = row[0];
    // Stored relative to the database's directory (a moved database keeps working).
    EXPECT_EQ(fs::path(row[1]), fs::path(db.filename().string() + ".runs") / hash);
    const std::string text = read_file(runs_dir(db) / hash / "summary.json");
    const json s = json::parse(text);
    const std::string where = " FROM results WHERE job_hash = '" + hash + "'";
    EXPECT_EQ(d.text("SELECT summary_json" + where), text);
    EXPECT_EQ(d.scalar("SELECT steps" + where), s["steps"].get<long long>());
    EXPECT_EQ(d.scalar("SELECT particles" + where), 2);
    EXPECT_EQ(d.real("SELECT dt" + where), s["dt"].get<double>());
    EXPECT_EQ(d.real("SELECT energy_balance_error" + where),
              s["energy_balance_error"].get<double>());
    EXPECT_EQ(d.real("SELECT wall_seconds" + where), s["wall_seconds"].get<double>());
    EXPECT_TRUE(fs::exists(runs_dir(db) / hash / "worker.log"));
    // The worker's last progress, as the runner's ETA reads it: the phase done.
    const json progress = json::parse(read_file(runs_dir(db) / hash / "progress.json"));
    EXPECT_EQ(progress["phase"], "free");
    EXPECT_EQ(progress["fraction"], 1.0);
    EXPECT_EQ(progress["eta_seconds"], 0.0);
    EXPECT_EQ(progress["steps"], s["steps"]);
    // The scene the worker ran is the job's scene.
    EXPECT_EQ(json::parse(read_file(runs_dir(db) / hash / "scene.json")),
              json::parse(d.text("SELECT scene_json FROM jobs WHERE hash = '" + hash + "'")));
  }
  // Every job is a row of results_by_params, with its swept value and its statistics.
  const auto view = d.rows(
      "SELECT job_hash, \"contact.mu_p\", energy_balance_error, steps "
      "FROM results_by_params");
  ASSERT_EQ(view.size(), 6u);
  for (const auto& row : view) {
    const json s = json::parse(read_file(runs_dir(db) / row[0] / "summary.json"));
    const json scene = json::parse(read_file(runs_dir(db) / row[0] / "scene.json"));
    // Doubles read as doubles: SQLite's text form of a REAL keeps only 15 digits.
    const std::string where = " FROM results_by_params WHERE job_hash = '" + row[0] + "'";
    EXPECT_EQ(d.real("SELECT \"contact.mu_p\"" + where), scene["contact"]["mu_p"].get<double>());
    EXPECT_EQ(d.real("SELECT energy_balance_error" + where),
              s["energy_balance_error"].get<double>());
    EXPECT_EQ(std::stoll(row[3]), s["steps"].get<long long>());
  }
  // A runner killed between a worker's exit and the ingest: the next one ingests the
  // summary already in the run dir instead of running the job again.
  const std::string first = d.text("SELECT hash FROM jobs ORDER BY hash LIMIT 1");
  d.rows("DELETE FROM results WHERE job_hash = '" + first + "'");
  d.rows("DELETE FROM provenance WHERE job_hash = '" + first + "'");
  d.rows("UPDATE jobs SET state = 'running', pid = NULL WHERE hash = '" + first + "'");
  r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.text("SELECT summary_json FROM results WHERE job_hash = '" + first + "'"),
            read_file(runs_dir(db) / first / "summary.json"));
  const std::string log = read_file(runs_dir(db) / first / "worker.log");
  EXPECT_EQ(log.find("=== dem-sweep: attempt"), log.rfind("=== dem-sweep: attempt")) << log;
  // Nothing left: a second run does nothing and says so.
  r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE attempts = 1"), 6);
}

// A run directory whose summary.json and scene.json belong to another scene (copied in,
// or left by another database) is not taken as the job's result: the job runs again.
// The issue that made the scene field table: a free-scene gravity sweep gave one job,
// and its run had no gravity. Three values are three jobs, each run with its gravity.
// Contact forces are internal, so the centre of mass falls freely and gravity's work is
// exactly g . (P0 t + M g t^2 / 2) for the initial momentum P0 and the total mass M.
TEST(DemSweepRun, GravitySweepRunsEachGravity) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  const json base = free_base();
  submit(write_spec(dir, "gravity", base,
                    {{"/gravity", json::parse("[[0,0,0],[0,0,-9.81],[0,-50,0]]")}}),
         db, dir);
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --workers 2", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  double mass = 0, momentum[3] = {0, 0, 0};
  for (const json& p : base["particles"]) {
    const double m = 2650 * 4.0 / 3.0 * M_PI * std::pow(p["r"].get<double>(), 3);
    mass += m;
    for (int k = 0; k < 3; ++k) momentum[k] += m * p["v"][k].get<double>();
  }
  Db d(db);
  ASSERT_EQ(d.scalar("SELECT count(*) FROM results"), 3);
  for (const auto& row : d.rows("SELECT c.params_json, r.summary_json FROM campaign_jobs c "
                                "JOIN results r ON r.job_hash = c.job_hash")) {
    const json g = json::parse(row[0])["/gravity"];
    const json summary = json::parse(row[1]);
    const double t = summary["time"].get<double>();
    double expected = 0;
    for (int k = 0; k < 3; ++k) {
      const double gk = g[k].get<double>();
      expected += gk * (momentum[k] * t + 0.5 * mass * gk * t * t);
    }
    const double work = summary["energy"]["work_gravity"].get<double>();
    SCOPED_TRACE(g.dump());
    if (expected == 0) {
      EXPECT_EQ(work, 0.0);
    } else {
      EXPECT_NEAR(work, expected, 1e-9 * std::abs(expected));
    }
  }
}

// Two free jobs a and b, run to done: their results by hash.
std::map<std::string, json> run_two_jobs(const ScratchDir& dir, const fs::path& db, std::string* a,
                                         std::string* b) {
  submit(write_spec(dir, "two", free_base(), {{"/contact/mu_p", {0.1, 0.5}}}), db, dir);
  const auto r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Db d(db);
  const auto hashes = d.rows("SELECT hash FROM jobs ORDER BY hash");
  EXPECT_EQ(hashes.size(), 2u);
  *a = hashes.at(0).at(0);
  *b = hashes.at(1).at(0);
  return results_by_hash(d);
}

// The job as a runner killed after its worker finished leaves it: running, nothing
// ingested (its run directory holds whatever the test put there).
void as_if_runner_died_before_ingest(Db& d, const std::string& hash) {
  d.rows("DELETE FROM results WHERE job_hash = '" + hash + "'");
  d.rows("DELETE FROM provenance WHERE job_hash = '" + hash + "'");
  d.rows("UPDATE jobs SET state = 'running', pid = NULL WHERE hash = '" + hash + "'");
}

TEST(DemSweepRun, ResultOfAnotherSceneInTheRunDirIsNotIngested) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  std::string a, b;
  const auto before = run_two_jobs(dir, db, &a, &b);
  ASSERT_NE(before.at(a), before.at(b));
  Db d(db);
  for (const char* f : {"summary.json", "scene.json"}) {
    fs::copy_file(runs_dir(db) / a / f, runs_dir(db) / b / f, fs::copy_options::overwrite_existing);
  }
  as_if_runner_died_before_ingest(d, b);
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(results_by_hash(d), before);  // b's own result, not a's
  const std::string log = read_file(runs_dir(db) / b / "worker.log");
  EXPECT_NE(log.find("=== dem-sweep: attempt"), log.rfind("=== dem-sweep: attempt")) << log;
  EXPECT_EQ(json::parse(read_file(runs_dir(db) / b / "scene.json")),
            json::parse(d.text("SELECT scene_json FROM jobs WHERE hash = '" + b + "'")));
}

// A run directory's files are read only as its own regular files: a summary.json that
// is a symlink to another run's result is not ingested, and a summary.json or worker.log
// that is a FIFO blocks nothing (the job runs afresh).
TEST(DemSweepRun, RunDirFilesThatAreSymlinksOrFifosAreNeitherFollowedNorBlocking) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  std::string a, b;
  const auto before = run_two_jobs(dir, db, &a, &b);
  Db d(db);
  const fs::path b_dir = runs_dir(db) / b;
  for (const std::string kind : {"symlink", "fifo"}) {
    SCOPED_TRACE(kind);
    fs::remove(b_dir / "summary.json");
    if (kind == "symlink") {
      fs::create_symlink(runs_dir(db) / a / "summary.json", b_dir / "summary.json");
    } else {
      ASSERT_EQ(::mkfifo((b_dir / "summary.json").c_str(), 0644), 0);
      fs::remove(b_dir / "worker.log");
      ASSERT_EQ(::mkfifo((b_dir / "worker.log").c_str(), 0644), 0);
    }
    as_if_runner_died_before_ingest(d, b);
    const pid_t runner = spawn_dem_sweep({"run", "--db", db.string(), "--quiet"}, dir / "run.log");
    ASSERT_EQ(wait_child(runner, 120), 0) << read_file(dir / "run.log");
    EXPECT_EQ(results_by_hash(d), before);  // b's own result, run again
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(b_dir / "summary.json")));
  }
}

// Jobs another host's runner left running are not run twice from here: the runner warns,
// leaves them, and finishes the rest; `retry --host` releases them, never while a runner
// holds the database.
TEST(DemSweepRun, JobsRunningOnAnotherHostAreLeftUntilReleased) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "two", free_base(), {{"/contact/mu_p", {0.1, 0.5}}}), db, dir);
  Db d(db);
  const std::string held = d.text("SELECT hash FROM jobs ORDER BY hash LIMIT 1");
  d.rows(
      "UPDATE jobs SET state = 'running', attempts = 1, pid = 4242, host = 'node-b' "
      "WHERE hash = '" +
      held + "'");
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: 1 job is marked running on host node-b"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("retry --db " + db.string() + " --host node-b"), std::string::npos) << r.err;
  EXPECT_EQ(d.text("SELECT state || ' ' || host FROM jobs WHERE hash = '" + held + "'"),
            "running node-b");
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'done'"), 1);

  // Refused while a runner holds the lock (flock(1) plays that runner).
  r = dem_sweep("retry --db " + quoted(db.string()) + " --host node-b", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "1 jobs of host node-b queued again\n");
  d.rows("UPDATE jobs SET state = 'running', host = 'node-b' WHERE hash = '" + held + "'");
  const std::string lock = db.string() + ".runner.lock";
  const int locked =
      std::system(("flock -n " + quoted(lock) + " " + DEM_SWEEP_PATH + " retry --db " +
                   quoted(db.string()) + " --host node-b >/dev/null 2>&1")
                      .c_str());
  EXPECT_EQ(WEXITSTATUS(locked), 1);
  EXPECT_EQ(d.text("SELECT state FROM jobs WHERE hash = '" + held + "'"), "running");
  r = dem_sweep("retry --db " + quoted(db.string()) + " --host node-b", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_EQ(d.text("SELECT state || ' ' || attempts FROM jobs WHERE hash = '" + held + "'"),
            "done 1");
}

// The shear path: checkpoints every minute in the worker's scene, mu and energy columns
// from the summary, the specimen seed in the provenance; and a runner killed after a
// checkpoint resumes the job from it, to the same result as an undisturbed run.
TEST(DemSweepRun, ShearJobAndResumeFromCheckpoint) {
  ScratchDir dir;
  const fs::path db = dir / "c.db", ref_db = dir / "ref.db";
  const json base = json::parse(R"({"kind": "simple_shear", "specimen": {"scale": 0.03},
      "numerics": {"rotational_inertia_scale": 100},
      "loading": {"max_strain": 0.02, "steady_from": 0.005},
      "output": {"checkpoint_every_steps": 400}})");
  const fs::path spec = write_spec(dir, "shear", base, {{"/contact/mu_p", {0.4}}});
  submit(spec, db, dir);
  submit(spec, ref_db, dir);
  auto r = dem_sweep("run --db " + quoted(ref_db.string()) + " --workers 1 --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db d(ref_db);
  ASSERT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done'"), 1);
  const std::string hash = d.text("SELECT hash FROM jobs WHERE role = 'run'");
  const fs::path run = runs_dir(ref_db) / hash;
  const json s = json::parse(read_file(run / "summary.json"));
  EXPECT_EQ(json::parse(read_file(run / "scene.json"))["output"]["checkpoint_every_minutes"], 1);
  EXPECT_FALSE(fs::exists(run / "checkpoint.h5"));
  const std::string where = " FROM results WHERE job_hash = '" + hash + "'";
  for (const char* c : {"mu_s_mean", "mu_s_std", "mu_e_mean", "mu_d_mean", "mu_stored_mean",
                        "energy_balance_error", "coordination", "sigma_n_mean", "dt"}) {
    EXPECT_EQ(d.real(std::string("SELECT ") + c + where), s[c].get<double>()) << c;
  }
  for (const char* mode : {"normal", "tangential", "rolling", "twisting"}) {
    EXPECT_EQ(d.real(std::string("SELECT \"energy_fraction.") + mode + "\"" + where),
              s["energy_fraction"][mode].get<double>())
        << mode;
    EXPECT_EQ(d.real(std::string("SELECT \"energy.dissipated.") + mode + "\"" + where),
              s["energy"]["dissipated"][mode].get<double>())
        << mode;
  }
  for (const char* c : {"mu_stored_sem", "sigma_n_max_rel_deviation"})
    EXPECT_EQ(d.real(std::string("SELECT ") + c + where), s[c].get<double>()) << c;
  for (const char* c :
       {"mu_s_sem", "mu_s_neff", "mu_d_neff", "mu_stored_sem", "steady_from_detected"}) {
    EXPECT_EQ(d.real(std::string("SELECT ") + c + where), s[c].get<double>()) << c;
  }
  EXPECT_EQ(d.scalar("SELECT window_before_steady_state" + where),
            s["window_before_steady_state"].get<bool>());
  EXPECT_EQ(d.text("SELECT regime" + where), s["regime"].get<std::string>());
  EXPECT_EQ(d.scalar("SELECT particles" + where), s["particles"].get<long long>());
  EXPECT_EQ(d.scalar("SELECT seed FROM provenance WHERE job_hash = '" + hash + "'"), 1);
  EXPECT_EQ(d.text("SELECT host FROM provenance WHERE job_hash = '" + hash + "'"),
            s["provenance"]["host"].get<std::string>());

  // Kill the runner (its worker dies with it) once a checkpoint exists, then run again.
  const pid_t runner = spawn_dem_sweep(run_args(db, 1, {"--quiet"}), dir / "run.log");
  const fs::path checkpoint = runs_dir(db) / hash / "checkpoint.h5";
  // Generous: the wait ends when the file appears; a sanitizer build needs ~40 s for it.
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  while (!fs::exists(checkpoint) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(fs::exists(checkpoint));
  ::kill(runner, SIGKILL);
  EXPECT_EQ(wait_child(runner), -SIGKILL);
  EXPECT_TRUE(no_workers_left(dir.path().string()));
  r = dem_sweep("run --db " + quoted(db.string()) + " --workers 1 --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = read_file(runs_dir(db) / hash / "worker.log");
  EXPECT_NE(log.find("--resume " + (runs_dir(db) / hash).string()), std::string::npos) << log;
  Db resumed(db);
  EXPECT_EQ(resumed.text("SELECT state || ' ' || attempts FROM jobs WHERE role = 'run'"), "done 1");
  EXPECT_EQ(results_by_hash(resumed), results_by_hash(d));
}

// (b) Chaos: SIGKILL the runner, and now and then a worker, at random moments; each
// restart recovers; the end state equals an undisturbed campaign's.
TEST(DemSweepRun, ChaosKillsThenCompletion) {
  ScratchDir dir;
  const fs::path ref_db = dir / "ref.db", db = dir / "chaos.db";
  const fs::path spec =
      write_spec(dir, "chaos", free_base(),
                 {{"/contact/mu_p", {0.1, 0.2, 0.3, 0.4}}, {"/time/duration", {0.0004, 0.0016}}});
  submit(spec, ref_db, dir);
  submit(spec, db, dir);
  auto t0 = Clock::now();
  ASSERT_EQ(wait_child(spawn_dem_sweep(run_args(ref_db, 2, {"--quiet"}), dir / "ref.log")), 0)
      << read_file(dir / "ref.log");
  const double undisturbed = std::chrono::duration<double>(Clock::now() - t0).count();

  std::mt19937 rng(std::random_device{}());
  const unsigned seed = rng();
  rng.seed(seed);
  SCOPED_TRACE("chaos seed " + std::to_string(seed));
  // Each round lives at most a tenth of the undisturbed campaign, so the campaign cannot
  // finish before the 5 kills asserted below however fast the machine is.
  std::uniform_real_distribution<double> when(undisturbed / 50, undisturbed / 10);
  std::map<std::string, int> worker_kills;  // at most 2 per job: 3 attempts are allowed
  int runner_kills = 0, killed_workers = 0;
  t0 = Clock::now();
  for (int round = 0; round < 10 && runner_kills < 6; ++round) {
    const pid_t runner = spawn_dem_sweep(run_args(db, 2), dir / "chaos.log");
    std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
    if (rng() % 2 == 0) {
      Db d(db);
      auto running = d.rows("SELECT hash, pid FROM jobs WHERE state = 'running' AND pid > 0");
      if (!running.empty()) {
        const auto& pick = running[rng() % running.size()];
        const pid_t w = static_cast<pid_t>(std::stol(pick[1]));
        const auto live = dem_runs_mentioning(pick[0]);
        if (worker_kills[pick[0]] < 2 && std::find(live.begin(), live.end(), w) != live.end()) {
          ::kill(w, SIGKILL);
          ++worker_kills[pick[0]];
          ++killed_workers;
          std::this_thread::sleep_for(std::chrono::duration<double>(when(rng) / 4));
        }
      }
    }
    ::kill(runner, SIGKILL);
    const int rc = wait_child(runner);
    if (rc == -SIGKILL) {
      ++runner_kills;
    } else {
      ASSERT_EQ(rc, 0) << read_file(dir / "chaos.log");  // it finished first
      Db d(db);
      if (d.scalar("SELECT count(*) FROM jobs WHERE state <> 'done'") == 0) {
        break;  // everything done already
      }
    }
  }
  EXPECT_GE(runner_kills, 5);
  std::cout << "chaos: " << runner_kills << " runner kills, " << killed_workers
            << " worker kills\n";
  const int rc = wait_child(spawn_dem_sweep(run_args(db, 2, {"--quiet"}), dir / "chaos.log"));
  ASSERT_EQ(rc, 0) << read_file(dir / "chaos.log");
  std::cout << "chaos campaign: " << std::chrono::duration<double>(Clock::now() - t0).count()
            << " s (undisturbed " << undisturbed << " s)\n";

  Db ref(ref_db), d(db);
  EXPECT_EQ(d.text("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs"), 8);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'done'"), 8);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 8);
  EXPECT_EQ(d.scalar("SELECT count(DISTINCT job_hash) FROM results"), 8);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM provenance"), 8);
  const auto expected = results_by_hash(ref), got = results_by_hash(d);
  ASSERT_EQ(expected.size(), 8u);
  EXPECT_EQ(got, expected);
  // Every job has its result file and the result is the one in its run dir.
  for (const auto& row : d.rows("SELECT job_hash, summary_json FROM results")) {
    EXPECT_EQ(read_file(runs_dir(db) / row[0] / "summary.json"), row[1]);
  }
  EXPECT_TRUE(no_workers_left(dir.path().string())) << "orphan dem-run processes";
}

// (c) One runner per database.
TEST(DemSweepRun, SecondRunnerRefuses) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "short", free_base(), {{"/contact/mu_p", {0.1, 0.2}}}), db, dir);
  const pid_t first = spawn_dem_sweep(run_args(db, 2, {"--follow", "--quiet"}), dir / "first.log");
  const fs::path lock = db.string() + ".runner.lock";
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (read_file(lock) != std::to_string(first) + "\n" && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  auto r = dem_sweep("run --db " + quoted(db.string()), dir.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "dem-sweep: another runner (pid " + std::to_string(first) + ") is using " +
                       db.string() + "; stop it or wait\n");
  // --follow: a campaign submitted meanwhile (from another shell) is picked up.
  submit(write_spec(dir, "later", free_base(), {{"/contact/mu_p", {0.7}}}), db, dir);
  Db d(db);
  const auto later = Clock::now() + std::chrono::seconds(20);
  while (d.scalar("SELECT count(*) FROM jobs WHERE state = 'done'") < 3 && Clock::now() < later) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 3);
  ::kill(first, SIGTERM);
  EXPECT_EQ(wait_child(first, 20), 130) << read_file(dir / "first.log");
  // The lock went with the runner.
  r = dem_sweep("run --db " + quoted(db.string()) + " --quiet --campaign 1", dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// (d) Exit 2 (a specimen file that is not one passes submit, dem-run refuses it) is
// deterministic: failed at once, not retried, the stderr tail kept; retry re-queues it.
TEST(DemSweepRun, InvalidJobFailsAndRetryRequeues) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  // Invalid in a way only the run can find: the specimen file is not a specimen.
  write_file(dir / "junk.h5", "not HDF5\n");
  const json bad = {{"kind", "simple_shear"}, {"specimen", {{"file", (dir / "junk.h5").string()}}}};
  submit(write_spec(dir, "bad", bad, {{"/contact/mu_p", {0.3}}}), db, dir);
  submit(write_spec(dir, "good", free_base(), {{"/contact/mu_p", {0.3}}}), db, dir);
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --workers 2", dir.path());
  ASSERT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  EXPECT_NE(r.err.find("finished: 1 done, 1 failed"), std::string::npos) << r.err;
  Db d(db);
  const std::string job = "(SELECT job_hash FROM campaign_jobs WHERE campaign_id = 1)";
  EXPECT_EQ(d.text("SELECT state FROM jobs WHERE hash = " + job), "failed");
  EXPECT_EQ(d.scalar("SELECT exit_code FROM jobs WHERE hash = " + job), 2);
  EXPECT_EQ(d.scalar("SELECT attempts FROM jobs WHERE hash = " + job), 1);
  const std::string error = d.text("SELECT error FROM jobs WHERE hash = " + job);
  EXPECT_NE(error.find("error: /specimen/file: cannot read \"" + (dir / "junk.h5").string() +
                       "\" as a specimen: "),
            std::string::npos)
      << error;
  EXPECT_EQ(d.text("SELECT state FROM jobs WHERE hash <> " + job), "done");
  // status lists it.
  r = dem_sweep("status --db " + quoted(db.string()), dir.path());
  EXPECT_NE(r.out.find("exit 2: error: /specimen/file"), std::string::npos) << r.out;

  r = dem_sweep("retry --db " + quoted(db.string()) + " --campaign 2", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "0 failed jobs queued again\n");
  r = dem_sweep("retry --db " + quoted(db.string()), dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "1 failed jobs queued again\n");
  EXPECT_EQ(d.text("SELECT state FROM jobs WHERE hash = " + job), "pending");
  EXPECT_EQ(d.scalar("SELECT attempts FROM jobs WHERE hash = " + job), 0);
  r = dem_sweep("retry --db " + quoted(db.string()) + " --campaign 9", dir.path());
  EXPECT_EQ(r.exit_code, 2);
  // It fails the same way again, once.
  r = dem_sweep("run --db " + quoted(db.string()) + " --campaign 1 --quiet", dir.path());
  EXPECT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  EXPECT_EQ(d.text("SELECT state || ' ' || attempts FROM jobs WHERE hash = " + job), "failed 1");
}

// (e) SIGTERM: the workers are stopped, their jobs pending again with the claim undone.
TEST(DemSweepRun, SigtermStopsGracefully) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "long", free_base(0.5), {{"/contact/mu_p", {0.1, 0.2, 0.3}}}), db, dir);
  const pid_t runner = spawn_dem_sweep(run_args(db, 2), dir / "run.log");
  Db d(db);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (d.scalar("SELECT count(*) FROM jobs WHERE state = 'running' AND pid > 0") < 2 &&
         Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // A claimed job's pid is recorded at fork; its /proc cmdline names dem-run only once
  // execv has happened, so wait for both workers to be real dem-run processes.
  while (dem_runs_mentioning(dir.path().string()).size() < 2 && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(dem_runs_mentioning(dir.path().string()).size(), 2u);
  const auto t0 = Clock::now();
  ::kill(runner, SIGTERM);
  EXPECT_EQ(wait_child(runner, 20), 130) << read_file(dir / "run.log");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 5.0);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'pending' AND attempts = 0"), 3);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 0);
  EXPECT_TRUE(no_workers_left(dir.path().string(), 0.5));
  EXPECT_NE(read_file(dir / "run.log").find("stopped by signal 15"), std::string::npos);
}

// cancel: pending jobs cancelled, running ones stopped by the runner.
TEST(DemSweepRun, CancelStopsTheCampaign) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "long", free_base(0.5), {{"/contact/mu_p", {0.1, 0.2, 0.3}}}), db, dir);
  const pid_t runner = spawn_dem_sweep(run_args(db, 2, {"--quiet"}), dir / "run.log");
  Db d(db);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (d.scalar("SELECT count(*) FROM jobs WHERE state = 'running' AND pid > 0") < 2 &&
         Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  auto r = dem_sweep("cancel --db " + quoted(db.string()) + " --campaign 1", dir.path());
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "3 jobs cancelled\n");
  EXPECT_EQ(wait_child(runner, 20), 0) << read_file(dir / "run.log");
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'cancelled'"), 3);
  EXPECT_TRUE(no_workers_left(dir.path().string(), 0.5));
  r = dem_sweep("cancel --db " + quoted(db.string()) + " --campaign 7", dir.path());
  EXPECT_EQ(r.exit_code, 2);
}

// A worker that ignores the cancel's SIGTERM and finishes: the job stays cancelled (the
// user's decision), its result stays in the run directory, no results row appears.
TEST(DemSweepRun, CancelledWorkerThatFinishesAnywayStaysCancelled) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "one", free_base(0.004), {{"/contact/mu_p", {0.3}}}), db, dir);
  fs::create_directories(dir / "fake");
  const fs::path fake = dir / "fake" / "dem-run";
  // The pause holds the job in 'running' until the cancel has come (the run itself takes
  // a fraction of a second); sleep and dem-run inherit the ignored SIGTERM.
  write_file(fake,
             "#!/bin/sh\ntrap '' TERM\nsleep 1\n\"" + std::string(DEM_RUN_PATH) + "\" \"$@\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  const pid_t runner =
      spawn_dem_sweep(run_args(db, 1, {"--quiet", "--dem-run", fake.string()}), dir / "run.log");
  Db d(db);
  const auto deadline = Clock::now() + std::chrono::seconds(10);
  while (d.scalar("SELECT count(*) FROM jobs WHERE state = 'running' AND pid > 0") < 1 &&
         Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  auto r = dem_sweep("cancel --db " + quoted(db.string()) + " --campaign 1", dir.path());
  EXPECT_EQ(r.out, "1 jobs cancelled\n");
  EXPECT_EQ(wait_child(runner, 60), 0) << read_file(dir / "run.log");
  EXPECT_EQ(d.text("SELECT state || ' ' || exit_code FROM jobs"), "cancelled 0");
  EXPECT_NE(d.text("SELECT error FROM jobs").find("it finished; its result is kept"),
            std::string::npos);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 0);
  EXPECT_TRUE(fs::exists(runs_dir(db) / d.text("SELECT hash FROM jobs") / "summary.json"));
}

// A job hash that is not 64 hex digits (a database edited by hand) never becomes a path.
TEST(DemSweepRun, InvalidJobHashInTheDatabaseIsNotUsedAsAPath) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "one", free_base(), {{"/contact/mu_p", {0.3}}}), db, dir);
  {
    Db d(db);  // a plain connection: foreign keys off
    d.rows("UPDATE campaign_jobs SET job_hash = '../../escape'");
    d.rows("UPDATE jobs SET hash = '../../escape'");
  }
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  EXPECT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  Db d(db);
  EXPECT_EQ(d.text("SELECT state FROM jobs"), "failed");
  EXPECT_NE(d.text("SELECT error FROM jobs").find("invalid job hash \"../../escape\""),
            std::string::npos)
      << d.text("SELECT error FROM jobs");
  EXPECT_FALSE(fs::exists(dir / "escape"));
  EXPECT_FALSE(fs::exists(dir.path().parent_path() / "escape"));
}

// Exit 1 (or a signal) is retried up to 3 attempts in all; exit 0 without a readable
// summary.json fails at once. A fake dem-run plays the worker.
TEST(DemSweepRun, RetryPolicyAndUnreadableSummary) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "two", free_base(), {{"/contact/mu_p", {0.1, 0.2}}}), db, dir);
  fs::create_directories(dir / "fake");
  const fs::path fake = dir / "fake" / "dem-run";
  // $1 scene, $3 the run dir: mu_p 0.1 exits 1, mu_p 0.2 writes a broken summary.
  write_file(fake,
             "#!/bin/sh\n"
             "if grep -q '\"mu_p\": 0.1' \"$1\"; then echo \"worker trouble\" >&2; exit 1; fi\n"
             "echo '{not json' > \"$3/summary.json\"; exit 0\n");
  fs::permissions(fake, fs::perms::owner_all);
  auto r =
      dem_sweep("run --db " + quoted(db.string()) + " --quiet --dem-run " + quoted(fake.string()),
                dir.path());
  ASSERT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  Db d(db);
  const auto rows = d.rows(
      "SELECT json_extract(c.params_json, '$.\"/contact/mu_p\"'), j.state, j.attempts, "
      "j.exit_code, j.error FROM jobs j JOIN campaign_jobs c ON c.job_hash = j.hash "
      "ORDER BY 1");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"0.1", "failed", "3", "1", "worker trouble"}));
  EXPECT_EQ(rows[1][1], "failed");
  EXPECT_EQ(rows[1][2], "1");
  EXPECT_EQ(rows[1][3], "0");
  EXPECT_EQ(rows[1][4].rfind("summary.json missing or unreadable: ", 0), 0u) << rows[1][4];
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 0);
}

// A summary that parses and looks like one but breaks summary.schema.json (a statistic of
// the wrong type) is not ingested: the job fails at once, naming the field.
TEST(DemSweepRun, SummaryThatBreaksTheSummarySchemaIsNotIngested) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "one", free_base(), {{"/contact/mu_p", {0.1}}}), db, dir);
  fs::create_directories(dir / "fake");
  const fs::path fake = dir / "fake" / "dem-run";
  // The real run, then its summary with "particles" as a string.
  write_file(fake, "#!/bin/sh\n\"" + std::string(DEM_RUN_PATH) +
                       "\" \"$@\" || exit $?\n"
                       "sed -i 's/\"particles\": *[0-9]*/\"particles\": \"two\"/' "
                       "\"$3/summary.json\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  auto r =
      dem_sweep("run --db " + quoted(db.string()) + " --quiet --dem-run " + quoted(fake.string()),
                dir.path());
  EXPECT_EQ(r.exit_code, gransweep::exit_code::kJobsFailed) << r.err;
  Db d(db);
  EXPECT_EQ(d.text("SELECT state FROM jobs"), "failed");
  EXPECT_EQ(d.scalar("SELECT attempts FROM jobs"), 1);
  const std::string error = d.text("SELECT error FROM jobs");
  EXPECT_NE(error.find("does not hold to summary.schema.json: /particles"), std::string::npos)
      << error;
  EXPECT_EQ(d.scalar("SELECT count(*) FROM results"), 0);
}

// A database moved, or copied, together with its runs dir keeps working: run dirs are
// stored relative to the database's directory, the runner reruns nothing, a new job
// runs beside the copy, and a schema-5 file's absolute run dirs become relative.
TEST(DemSweepRun, DatabaseMovedOrCopiedWithItsRunsKeepsWorking) {
  ScratchDir dir;
  fs::create_directories(dir / "a");
  const fs::path db = dir / "a" / "c.db";
  submit(write_spec(dir, "free2", free_base(), {{"/contact/mu_p", {0.1, 0.2}}}), db, dir);
  auto r = dem_sweep("run --db " + quoted(db.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;

  // Moved: the files are found under the new place, and a second run does nothing.
  fs::rename(dir / "a", dir / "b");
  const fs::path moved = dir / "b" / "c.db";
  {
    Db d(moved);
    for (const auto& row : d.rows("SELECT hash, run_dir FROM jobs")) {
      const fs::path stored(row[1]);
      ASSERT_TRUE(stored.is_relative()) << row[1];
      EXPECT_TRUE(fs::exists(moved.parent_path() / stored / "summary.json")) << row[1];
    }
  }
  r = dem_sweep("run --db " + quoted(moved.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db d(moved);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE state = 'done' AND attempts = 1"), 2);

  // Copied, then extended: the new job's run dir lies beside the copy; the original is
  // untouched.
  fs::copy(dir / "b", dir / "copy", fs::copy_options::recursive);
  const fs::path copy = dir / "copy" / "c.db";
  submit(write_spec(dir, "free3", free_base(), {{"/contact/mu_p", {0.1, 0.2, 0.3}}}), copy, dir);
  r = dem_sweep("run --db " + quoted(copy.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db c(copy);
  EXPECT_EQ(c.scalar("SELECT count(*) FROM jobs WHERE state = 'done' AND attempts = 1"), 3);
  EXPECT_EQ(c.scalar("SELECT count(*) FROM jobs WHERE run_dir LIKE 'c.db.runs/%'"), 3);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs"), 2);
  std::size_t runs_in_original = 0;
  for (const auto& e : fs::directory_iterator(dir / "b" / "c.db.runs")) {
    runs_in_original += e.is_directory() ? 1 : 0;
  }
  EXPECT_EQ(runs_in_original, 2u);

  // Schema 5 stored absolute run dirs: the first writer makes those inside the
  // database's directory relative, and leaves one outside it as it is.
  d.rows("UPDATE jobs SET run_dir = '" + (dir / "b").string() + "/' || run_dir");
  d.rows(
      "UPDATE jobs SET run_dir = '/elsewhere/runs/' || hash WHERE rowid = "
      "(SELECT min(rowid) FROM jobs)");
  d.rows("PRAGMA user_version = 5");
  r = dem_sweep("run --db " + quoted(moved.string()) + " --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(d.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE run_dir = 'c.db.runs/' || hash"), 1);
  EXPECT_EQ(d.scalar("SELECT count(*) FROM jobs WHERE run_dir = '/elsewhere/runs/' || hash"), 1);
}

// The runner shares out the cores it may use: under `taskset -c 0` one worker of one
// thread (not the machine's two), and --threads sets each worker's OpenMP threads.
TEST(DemSweepRun, WorkersAndThreadsFollowTheAffinityMaskAndTheThreadsOption) {
  ScratchDir dir;
  const fs::path db = dir / "c.db";
  submit(write_spec(dir, "free2", free_base(), {{"/contact/mu_p", {0.1, 0.2}}}), db, dir);
  auto r = dem_sweep("run --db " + quoted(db.string()), dir.path(), "taskset -c 0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db d(db);
  for (const auto& row : d.rows("SELECT hash FROM jobs")) {
    const std::string log = read_file(runs_dir(db) / row[0] / "worker.log");
    EXPECT_NE(log.find("--threads 1 ==="), std::string::npos) << log;
    EXPECT_EQ(json::parse(read_file(runs_dir(db) / row[0] / "summary.json"))["threads"], 1);
  }
  EXPECT_NE(r.err.find("1 worker"), std::string::npos) << r.err;

  submit(write_spec(dir, "free1", free_base(), {{"/contact/mu_p", {0.3}}}), db, dir);
  r = dem_sweep("run --db " + quoted(db.string()) + " --threads 2 --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string job =
      d.text("SELECT job_hash FROM results_by_params WHERE \"contact.mu_p\" = 0.3 LIMIT 1");
  EXPECT_EQ(json::parse(read_file(runs_dir(db) / job / "summary.json"))["threads"], 2);
}
