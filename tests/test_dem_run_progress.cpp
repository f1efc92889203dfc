// dem-run's progress as a log reads it (stderr not a terminal): per phase, percentages
// that never fall and end at 100, strain that grows while shearing, mu_s once sampled,
// and one closing line with the run's numbers and the summary's path.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "dem_run_process.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gransweep::testing::ScratchDir;

namespace {

struct Line {
  std::string phase;
  int percent;
  double strain;  // NaN when the line has none
  bool has_mu_s;
  int cycle;  // 0 when the line has none
};

struct Log {
  std::vector<Line> progress;
  std::vector<std::string> other;  // every line that is not a progress line, in order
};

Log run_logged(const std::vector<std::string>& args, const fs::path& err) {
  const int code = gransweep::testing::wait_exit(gransweep::testing::spawn_dem_run(args, err));
  EXPECT_EQ(code, 0);
  std::ifstream in(err);
  const std::regex progress(R"(^\[(\w+)\] +(\d+)%(.*)$)"), strain(R"(strain (-?[0-9.]+))"),
      cycle(R"(cycle (\d+)/)");
  Log log;
  for (std::string l; std::getline(in, l);) {
    EXPECT_EQ(l.find('\r'), std::string::npos) << "a log gets whole lines: " << l;
    std::smatch m, s, c;
    if (!std::regex_match(l, m, progress)) {
      log.other.push_back(l);
      continue;
    }
    const std::string rest = m[3];
    log.progress.push_back({m[1], std::stoi(m[2]),
                            std::regex_search(rest, s, strain) ? std::stod(s[1]) : std::nan(""),
                            rest.find("mu_s ") != std::string::npos,
                            std::regex_search(rest, c, cycle) ? std::stoi(c[1]) : 0});
  }
  return log;
}

// A small specimen (scale 0.03, about 525 spheres) with the given loading and output,
// every report printed (--progress-interval 0).
Log run_small_shear(nlohmann::json scene, const fs::path& dir) {
  scene["kind"] = "simple_shear";
  scene["specimen"] = {{"scale", 0.03}};
  scene["numerics"] = {{"rotational_inertia_scale", 100}};
  std::ofstream(dir / "scene.json") << scene.dump();
  return run_logged({(dir / "scene.json").string(), "--out", (dir / "run").string(), "--threads",
                     "1", "--progress-interval", "0"},
                    dir / "stderr.txt");
}

// Phases in order of appearance, each with its lines; a phase never comes back.
std::vector<std::pair<std::string, std::vector<Line>>> by_phase(const Log& log) {
  std::vector<std::pair<std::string, std::vector<Line>>> phases;
  for (const Line& l : log.progress) {
    if (phases.empty() || phases.back().first != l.phase) {
      for (const auto& p : phases) EXPECT_NE(p.first, l.phase) << "phase came back";
      phases.push_back({l.phase, {}});
    }
    phases.back().second.push_back(l);
  }
  return phases;
}

void expect_monotone_to_100(const std::string& phase, const std::vector<Line>& lines) {
  for (std::size_t k = 1; k < lines.size(); ++k)
    EXPECT_GE(lines[k].percent, lines[k - 1].percent) << phase << " line " << k;
  EXPECT_EQ(lines.back().percent, 100) << phase;
  for (std::size_t k = 0; k + 1 < lines.size(); ++k)
    EXPECT_LT(lines[k].percent, 100) << phase << ": 100 % only at its end";
}

TEST(DemRunProgress, ShearRunReportsEveryPhaseUpTo100AndClosesNamingTheSummary) {
  const ScratchDir scratch("progress");
  const fs::path& dir = scratch.path();
  const nlohmann::json scene = {
      {"loading", {{"shear_velocity", 1.0}, {"max_strain", 0.02}, {"steady_from", 0.005}}},
      {"output", {{"every_strain", 0.0025}}}};
  const Log log = run_small_shear(scene, dir);

  const auto phases = by_phase(log);
  ASSERT_EQ(phases.size(), 3u);
  EXPECT_EQ(phases[0].first, "consolidate");
  EXPECT_EQ(phases[1].first, "settle");
  EXPECT_EQ(phases[2].first, "shear");
  for (const auto& [phase, lines] : phases) expect_monotone_to_100(phase, lines);

  const std::vector<Line>& shear = phases[2].second;
  ASSERT_GT(shear.size(), 5u);
  for (std::size_t k = 1; k < shear.size(); ++k)
    EXPECT_GT(shear[k].strain, shear[k - 1].strain) << "line " << k;
  EXPECT_NEAR(shear.back().strain, 0.02, 1e-4);
  EXPECT_TRUE(shear.back().has_mu_s);

  // The time-step line first, the closing line last, nothing else.
  ASSERT_EQ(log.other.size(), 2u);
  EXPECT_EQ(log.other[0].rfind("dem-run: dt ", 0), 0u) << log.other[0];
  const std::string& done = log.other[1];
  const nlohmann::json summary = gransweep::testing::read_json(dir / "run/summary.json");
  char mu[32];
  std::snprintf(mu, sizeof mu, "mu_s %.4f", summary["mu_s_mean"].get<double>());
  EXPECT_EQ(done.rfind("done: simple_shear, ", 0), 0u) << done;
  EXPECT_NE(done.find(mu), std::string::npos) << done;
  EXPECT_NE(done.find(", wall "), std::string::npos) << done;
  const std::string tail = "; wrote " + (dir / "run/summary.json").string();
  ASSERT_GE(done.size(), tail.size());
  EXPECT_EQ(done.substr(done.size() - tail.size()), tail) << done;
}

// A cyclic run's phase is "cyclic" and counts its cycles up to the last.
TEST(DemRunProgress, CyclicRunCountsItsCycles) {
  const ScratchDir scratch("progress");
  const fs::path& dir = scratch.path();
  const nlohmann::json scene = {
      {"loading",
       {{"mode", "cyclic"}, {"shear_velocity", 1.0}, {"strain_amplitude", 0.005}, {"cycles", 2}}}};
  const Log log = run_small_shear(scene, dir);
  const auto phases = by_phase(log);
  ASSERT_EQ(phases.size(), 3u);
  ASSERT_EQ(phases[2].first, "cyclic");
  const std::vector<Line>& cyclic = phases[2].second;
  expect_monotone_to_100("cyclic", cyclic);
  EXPECT_EQ(cyclic.front().cycle, 1);
  for (std::size_t k = 1; k < cyclic.size(); ++k)
    EXPECT_GE(cyclic[k].cycle, cyclic[k - 1].cycle) << "line " << k;
  EXPECT_EQ(cyclic.back().cycle, 2);
}

TEST(DemRunProgress, ALogOfAShortRunHasOnlyTheClosingLineOfEachPhase) {
  const ScratchDir scratch("progress");
  const fs::path& dir = scratch.path();
  const fs::path scene = fs::path(GRANSWEEP_SOURCE_DIR) / "sweeps/scenes/free-pair.json";
  const Log log = run_logged({scene.string(), "--out", (dir / "run").string(), "--threads", "1"},
                             dir / "stderr.txt");  // the default interval of a log: a minute
  ASSERT_EQ(log.progress.size(), 1u);
  EXPECT_EQ(log.progress[0].phase, "free");
  EXPECT_EQ(log.progress[0].percent, 100);
  ASSERT_EQ(log.other.size(), 2u);
  EXPECT_EQ(log.other[1].rfind("done: free, 2 particles, ", 0), 0u) << log.other[1];
}

}  // namespace
