// Precision-targeted campaigns: the spec's rules, how many repeats a point gets next, the
// growth of points as a function of the database alone (jobs completed by SQL with chosen
// statistics), and a real campaign that grows, is killed and resumes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "campaign_db.hpp"
#include "gransweep/embedded_schemas.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/runner_embedded.hpp"
#include "point_view.hpp"
#include "precision.hpp"
#include "runner_test_support.hpp"
#include "sweep_spec.hpp"
#include "t_quantile.hpp"

namespace {

using runner_test::Db;
using runner_test::dem_sweep;
using runner_test::quoted;
using runner_test::ScratchDir;
using runner_test::write_file;
using Json = nlohmann::json;
namespace rn = gransweep::runner;

Json spec_with(const Json& precision, const Json& base = Json::parse(
                                          R"({"kind":"simple_shear","specimen":{"scale":0.03}})")) {
  return {{"name", "prec"},
          {"base", base},
          {"grid", {{"/contact/mu_p", {0.1, 0.4}}}},
          {"precision", precision}};
}

std::vector<std::string> errors_of(const Json& spec) {
  try {
    rn::load_sweep_text(spec.dump(), "/tmp");
  } catch (const gransweep::InvalidInput& e) {
    return e.errors();
  }
  ADD_FAILURE() << "the spec loaded: " << spec.dump();
  return {};
}

bool any_starts_with(const std::vector<std::string>& lines, const std::string& head) {
  for (const auto& l : lines) {
    if (l.rfind(head, 0) == 0) return true;
  }
  return false;
}

// Marks every pending run job of the campaign whose seed is in `seeds` done, with
// mu_s_mean = value_of(mu_p, seed) and a within-run sem of 0.001.
template <class F>
void complete(Db& db, F value_of) {
  for (const auto& row : db.rows(
           "SELECT c.job_hash, json_extract(c.params_json, '$.\"/contact/mu_p\"'), "
           "json_extract(c.params_json, '$.\"/specimen/seed\"') FROM campaign_jobs c JOIN jobs j "
           "ON j.hash = c.job_hash WHERE j.state = 'pending' AND j.role = 'run'")) {
    const double value = value_of(std::stod(row[1]), std::stoll(row[2]));
    db.exec("UPDATE jobs SET state = 'done', code_version = '" + std::string(rn::code_version()) +
            "' WHERE hash = '" + row[0] + "'");
    db.exec(
        "INSERT INTO results(job_hash, mu_s_mean, mu_s_sem, wall_seconds, summary_json) "
        "VALUES ('" +
        row[0] + "', " + std::to_string(value) + ", 0.001, 1, '{}')");
  }
}

// The seeds of a point's jobs, in order.
std::set<long long> seeds_of(Db& db, const std::string& mu_p) {
  std::set<long long> out;
  for (const auto& row : db.rows("SELECT json_extract(params_json, '$.\"/specimen/seed\"') FROM "
                                 "campaign_jobs WHERE json_extract(params_json, "
                                 "'$.\"/contact/mu_p\"') = " +
                                 mu_p)) {
    out.insert(std::stoll(row[0]));
  }
  return out;
}

}  // namespace

TEST(PrecisionNext, GrowsToTheRunsTheSpreadNeedsWithinOneMoreAndDouble) {
  const rn::PrecisionTarget t{"mu_s_mean", 0.01, 3, 20};
  // sd 0.01: t(0.975, m-1) 0.01 / sqrt(m) <= 0.01 first at m = 7 (2.447 / 2.646 = 0.925).
  EXPECT_EQ(rn::next_job_count(t, 3, 3, 0.01), 6);  // wants 7, at most double
  EXPECT_EQ(rn::next_job_count(t, 6, 6, 0.01), 7);
  // A failed job counts again: 4 jobs, 3 done -> 4 more runs -> 8 jobs.
  EXPECT_EQ(rn::next_job_count(t, 4, 3, 0.01), 8);
  // Nearly met at 6, met at 7 (0.0093).
  EXPECT_EQ(rn::next_job_count(t, 5, 5, 0.0101), 7);  // 6 runs give 0.0106
  // No spread yet (fewer than two runs done): one more.
  EXPECT_EQ(rn::next_job_count(t, 3, 1, std::nullopt), 4);
  // Capped by max_repeats.
  EXPECT_EQ(rn::next_job_count(t, 15, 15, 1.0), 20);
  EXPECT_EQ(rn::next_job_count(t, 20, 20, 1.0), 20);
  // The rule it implements, checked against the interval itself for many spreads.
  for (double sd : {0.002, 0.005, 0.01, 0.02, 0.05}) {
    for (long long n = 2; n < 20; ++n) {
      const long long next = rn::next_job_count(t, n, n, sd);
      EXPECT_GT(next, n);
      EXPECT_LE(next, std::min(2 * n, 20LL));
      // Fewer runs than it asks for would not meet the target (unless capped by doubling).
      if (next < std::min(2 * n, 20LL) && next > n + 1) {
        EXPECT_GT(rn::t975(next - 2) * sd / std::sqrt(next - 1.0), t.ci95) << sd << " " << n;
        EXPECT_LE(rn::t975(next - 1) * sd / std::sqrt(double(next)), t.ci95) << sd << " " << n;
      }
    }
  }
}

TEST(PrecisionSpec, RulesAreCheckedBeforeAnythingIsStored) {
  const Json ok = Json::parse(R"({"statistic":"mu_s_mean","ci95":0.01})");
  // Submit makes min_repeats (default 3) repeats per point.
  const rn::Sweep s = rn::load_sweep_text(spec_with(ok).dump(), "/tmp");
  EXPECT_EQ(s.jobs.size(), 6u);
  const auto target = rn::precision_target(s.spec);
  ASSERT_TRUE(target);
  EXPECT_EQ(target->min_repeats, 3);
  EXPECT_EQ(target->max_repeats, 10);

  Json both = spec_with(ok);
  both["repeats"] = 2;
  EXPECT_TRUE(any_starts_with(errors_of(both), "/precision: give repeats or precision"));
  Json order = ok;
  order["min_repeats"] = 5;
  order["max_repeats"] = 4;
  EXPECT_TRUE(any_starts_with(errors_of(spec_with(order)), "/precision/max_repeats: 4 is below"));
  Json stat = ok;
  stat["statistic"] = "mu_x_mean";
  EXPECT_TRUE(any_starts_with(errors_of(spec_with(stat)), "/precision/statistic"));
  Json zero = ok;
  zero["ci95"] = 0;
  EXPECT_TRUE(any_starts_with(errors_of(spec_with(zero)), "/precision/ci95"));
  // max_jobs counts every point at max_repeats: 2 points x 10 > 15.
  Json capped = spec_with(ok);
  capped["max_jobs"] = 15;
  EXPECT_TRUE(any_starts_with(errors_of(capped), "/max_jobs: the spec expands to 20 jobs"));
  // The seeds repeats may reach must be seeds the scene allows: max_repeats = 10 from
  // 2^63 - 10 reaches 2^63 - 1, the largest; one more does not fit.
  Json near_max = spec_with(
      ok, Json::parse(
              R"({"kind":"simple_shear","specimen":{"scale":0.03,"seed":9223372036854775798}})"));
  EXPECT_EQ(rn::load_sweep_text(near_max.dump(), "/tmp").jobs.size(), 6u);
  near_max["base"]["specimen"]["seed"] = 9223372036854775799ull;
  const auto beyond = errors_of(near_max);
  EXPECT_TRUE(any_starts_with(beyond,
                              "/precision/max_repeats: 10 repeats from seed 9223372036854775799 "
                              "reach seed 9223372036854775808, which the scene does not allow "
                              "(/specimen/seed:"))
      << (beyond.empty() ? "" : beyond[0]);
  // A specimen read from file has no seed to vary.
  const Json file_base =
      Json::parse(R"({"kind":"simple_shear","specimen":{"file":"/data/spec.h5"}})");
  EXPECT_TRUE(any_starts_with(errors_of(spec_with(ok, file_base)),
                              "/precision: the scene shears specimen.file"));
  Json repeats_of_file = {{"name", "r"}, {"base", file_base}, {"repeats", 2}};
  EXPECT_TRUE(
      any_starts_with(errors_of(repeats_of_file), "/repeats: the scene shears specimen.file"));
}

// Every statistic the spec schema offers is one results_by_point aggregates, and the
// defaults the schema states are PrecisionTarget's.
TEST(PrecisionSpec, SchemaStatisticsAndDefaultsMatchTheCode) {
  ScratchDir dir;
  auto db = rn::CampaignDb::open((dir / "c.db").string());
  const auto stats = rn::point_statistics(db.handle());
  const Json schema = Json::parse(gransweep::runner::embedded::kSweepSchema);
  const Json& p = schema["properties"]["precision"]["properties"];
  for (const Json& s : p["statistic"]["enum"]) {
    const std::string name = s.get<std::string>();
    const std::string x = name.substr(0, name.size() - 5);
    EXPECT_NE(std::find(stats.begin(), stats.end(), x), stats.end())
        << name << " is not a results_by_point statistic";
  }
  const rn::PrecisionTarget defaults;
  EXPECT_NE(p["min_repeats"]["description"].get<std::string>().find(
                "Default " + std::to_string(defaults.min_repeats) + "."),
            std::string::npos);
  EXPECT_NE(p["max_repeats"]["description"].get<std::string>().find(
                "Default " + std::to_string(defaults.max_repeats) + "."),
            std::string::npos);
}

// Growth is a function of the database: points wait while a job is unfinished, grow by
// the spread's need when all are done, stop when met or at max_repeats, and growing twice
// adds nothing.
TEST(PrecisionGrowth, PointsGrowUntilMetOrMaxAndGrowthIsIdempotent) {
  ScratchDir dir;
  const auto path = dir / "c.db";
  write_file(
      dir / "p.json",
      spec_with(
          Json::parse(R"({"statistic":"mu_s_mean","ci95":0.01,"min_repeats":3,"max_repeats":8})"))
          .dump());
  ASSERT_EQ(
      dem_sweep("submit " + quoted((dir / "p.json").string()) + " --db " + quoted(path.string()),
                dir.path())
          .exit_code,
      0);
  auto campaign = rn::CampaignDb::open(path.string());
  Db db(path);
  // Nothing finished: nothing grows.
  EXPECT_EQ(rn::grow_precision_points(campaign), 0u);
  // mu_p 0.1: tight (sd 0.001), met at 3. mu_p 0.4: sd 0.02, needs many more runs.
  complete(db, [](double mu_p, long long seed) {
    return mu_p < 0.2 ? 0.3 + 0.001 * (seed - 2) : 0.7 + 0.02 * (seed - 2);
  });
  EXPECT_EQ(seeds_of(db, "0.1"), (std::set<long long>{1, 2, 3}));
  const std::size_t added = rn::grow_precision_points(campaign);
  EXPECT_EQ(added, 3u);  // the wide point doubles: 3 -> 6 jobs
  EXPECT_EQ(seeds_of(db, "0.1"), (std::set<long long>{1, 2, 3}));
  EXPECT_EQ(seeds_of(db, "0.4"), (std::set<long long>{1, 2, 3, 4, 5, 6}));
  // The new jobs are ordinary pending jobs with their own specimen jobs.
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'pending'"), 3);
  EXPECT_EQ(db.scalar("SELECT count(DISTINCT depends_on) FROM jobs WHERE role = 'run'"), 6);
  // Again: the new jobs are unfinished, so nothing is added twice.
  EXPECT_EQ(rn::grow_precision_points(campaign), 0u);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM campaign_jobs"), 9);

  // Still wide after 6 (sd 0.02 -> ci95 0.021): grows to at most 8 (max_repeats), then
  // stops there.
  complete(db, [](double, long long seed) { return 0.7 + 0.02 * ((seed % 3) - 1); });
  EXPECT_EQ(rn::grow_precision_points(campaign), 2u);
  EXPECT_EQ(seeds_of(db, "0.4").size(), 8u);
  complete(db, [](double, long long seed) { return 0.7 + 0.02 * ((seed % 3) - 1); });
  EXPECT_EQ(rn::grow_precision_points(campaign), 0u);
  const auto target = rn::campaign_precision(campaign, 1);
  ASSERT_TRUE(target);
  const auto progress = rn::precision_progress(campaign, 1, *target);
  ASSERT_EQ(progress.size(), 2u);
  EXPECT_EQ(progress[0].verdict, "met");
  EXPECT_EQ(progress[0].n, 3);
  EXPECT_EQ(progress[1].verdict, "max_repeats reached");
  EXPECT_EQ(progress[1].n, 8);
  // ci95 as the view computes it: t(0.975, 7) sd / sqrt(8).
  EXPECT_NEAR(*progress[1].ci95, rn::t975(7) * *progress[1].sd / std::sqrt(8.0), 1e-12);
  EXPECT_GT(*progress[1].ci95, 0.01);
}

// A real campaign: an unreachable target (max_repeats 3) grows each point from 2 to 3
// runs. The runner is killed once the first runs are in; the next one adds what the
// killed one did not and finishes, each repeat run once, with one result each.
TEST(PrecisionGrowth, RealCampaignGrowsAndSurvivesAKilledRunner) {
  ScratchDir dir;
  const auto db_path = dir / "c.db";
  const Json base = Json::parse(R"({"kind": "simple_shear", "specimen": {"scale": 0.03},
      "numerics": {"rotational_inertia_scale": 100},
      "loading": {"max_strain": 0.02, "steady_from": 0.005}})");
  Json spec = spec_with(
      Json::parse(R"({"statistic":"mu_s_mean","ci95":1e-9,"min_repeats":2,"max_repeats":3})"),
      base);
  spec["grid"] = {{"/contact/mu_p", {0.3}}};
  write_file(dir / "p.json", spec.dump());
  ASSERT_EQ(
      dem_sweep("submit " + quoted((dir / "p.json").string()) + " --db " + quoted(db_path.string()),
                dir.path())
          .exit_code,
      0);
  // Run in the background; SIGKILL it as soon as the first run job is done.
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl(DEM_SWEEP_PATH, DEM_SWEEP_PATH, "run", "--db", db_path.c_str(), "--workers", "1",
            "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  {
    Db db(db_path);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done'") < 1 &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const auto r =
      dem_sweep("run --db " + quoted(db_path.string()) + " --workers 2 --quiet", dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db db(db_path);
  EXPECT_EQ(seeds_of(db, "0.3"), (std::set<long long>{1, 2, 3}));
  EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run' AND state = 'done'"), 3);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM results"), 3);
  EXPECT_EQ(db.scalar("SELECT n FROM results_by_point"), 3);
  const auto status_out = dem_sweep("status --db " + quoted(db_path.string()), dir.path());
  EXPECT_NE(status_out.out.find("precision: mu_s_mean to a 95 % interval of +-1e-09"),
            std::string::npos)
      << status_out.out;
  EXPECT_NE(status_out.out.find(R"({"/contact/mu_p":0.3}: n 3 of 3 jobs, ci95 )"),
            std::string::npos)
      << status_out.out;
  EXPECT_NE(status_out.out.find("core-s: max_repeats reached"), std::string::npos)
      << status_out.out;
}
