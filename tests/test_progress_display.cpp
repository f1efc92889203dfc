// dem-run's progress display, on a fake clock: the percentage never falls within a phase,
// a phase ends at 100 %, updates are throttled by wall time (not by reports), a terminal
// line is rewritten in place, and the closing line names the summary.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "gransweep/progress_display.hpp"
#include "gransweep/progress_file.hpp"

namespace {

using gransweep::Progress;
using gransweep::ProgressDisplay;

// A display writing into a string, with a clock the test moves.
struct Capture {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = open_memstream(&buf, &size);
  double now = 0;
  ~Capture() {
    std::fclose(out);
    std::free(buf);
  }
  ProgressDisplay display(bool terminal, double interval) {
    return ProgressDisplay(out, terminal, interval, [this] { return now; });
  }
  std::vector<std::string> lines() {
    std::fflush(out);
    std::vector<std::string> v;
    std::istringstream in(std::string(buf, size));
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  }
};

Progress at(std::string_view phase, double fraction, double steps, double total = 0) {
  Progress p;
  p.phase = phase;
  p.fraction = fraction;
  p.steps = steps;
  p.total_steps = total;
  return p;
}

TEST(ProgressDisplay, PercentNeverFallsWithinAPhaseAndEachPhaseEndsAt100) {
  Capture c;
  ProgressDisplay d = c.display(false, 0.0);
  // A consolidation estimate that oscillates, as the stress error does.
  for (double f : {0.0, 0.3, 0.1, 0.5, 0.2, 1.0}) d.report(at("consolidate", f, 10));
  d.report(at("settle", 0.0, 0));  // a new phase may start from 0 again
  d.report(at("settle", 1.0, 5));
  const std::vector<std::string> expected_starts = {
      "[consolidate]   0%", "[consolidate]  30%", "[consolidate]  30%", "[consolidate]  50%",
      "[consolidate]  50%", "[consolidate] 100%", "[settle]   0%",      "[settle] 100%"};
  const auto lines = c.lines();
  ASSERT_EQ(lines.size(), expected_starts.size());
  for (std::size_t k = 0; k < lines.size(); ++k)
    EXPECT_EQ(lines[k].rfind(expected_starts[k], 0), 0u) << lines[k];
}

TEST(ProgressDisplay, AlmostDoneIs99NotARounded100) {
  Capture c;
  ProgressDisplay d = c.display(false, 0.0);
  d.report(at("shear", 0.9999, 9999, 10000));
  EXPECT_EQ(c.lines().at(0).rfind("[shear]  99%", 0), 0u);
}

TEST(ProgressDisplay, LogLinesAreThrottledByWallTimeNotByReports) {
  Capture c;
  ProgressDisplay d = c.display(false, 10.0);
  for (int k = 0; k < 1000; ++k) {  // 1000 reports over 25 s
    c.now = 0.025 * k;
    d.report(at("shear", k / 1000.0, k, 1000));
  }
  d.report(at("shear", 1.0, 1000, 1000));
  // At 10 s and 20 s (a log waits one interval before the first line), then the end.
  const auto lines = c.lines();
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].rfind("[shear]  40%", 0), 0u) << lines[0];
  EXPECT_EQ(lines[2].rfind("[shear] 100%", 0), 0u) << lines[2];
}

TEST(ProgressDisplay, ShowsStrainMuRateAndAnEtaFromStepsLeft) {
  Capture c;
  ProgressDisplay d = c.display(false, 0.0);
  Progress p = at("shear", 0.0, 0, 1000);
  p.strain = 0.0;
  d.report(p);
  c.now = 2.0;
  p = at("shear", 0.25, 250, 1000);
  p.strain = 0.0625;
  p.mu_s = 0.3125;
  d.report(p);
  const std::string line = c.lines().at(1);
  // 125 steps/s, 750 steps left: 6 s.
  EXPECT_EQ(line, "[shear]  25%  strain 0.0625  mu_s 0.312  step 250  125 steps/s  ETA 6.0 s");
}

TEST(ProgressDisplay, ATerminalLineIsRewrittenAndEndedBeforeTheNextPhase) {
  Capture c;
  ProgressDisplay d = c.display(true, 0.5);
  d.report(at("consolidate", 0.0, 0));
  c.now = 0.1;
  d.report(at("consolidate", 0.2, 100));  // within the interval: not shown
  c.now = 1.0;
  d.report(at("consolidate", 0.4, 200));
  d.report(at("settle", 0.0, 0));
  d.end_line();
  const auto lines = c.lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].find("\r[consolidate]   0%"), 0u) << lines[0];
  EXPECT_NE(lines[0].find("\r[consolidate]  40%"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("20%"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[1].find("\r[settle]   0%"), 0u) << lines[1];
}

TEST(ProgressDisplay, ClosingLineHasTheKeyNumbersAndTheSummaryPath) {
  const nlohmann::json summary = {{"kind", "simple_shear"}, {"particles", 525},
                                  {"steps", 4000},          {"mu_s_mean", 0.31234},
                                  {"mu_s_sem", 0.00456},    {"mu_e_mean", 0.3}};
  EXPECT_EQ(gransweep::done_line(summary, "out/run/summary.json", 135.0),
            "done: simple_shear, 525 particles, 4000 steps, mu_s 0.3123 +- 0.0046 (sem), "
            "mu_e 0.3000, wall 2m15s; wrote out/run/summary.json");
  EXPECT_EQ(gransweep::format_duration(7300), "2h01m");
}

}  // namespace

// --progress-file, on a fake clock: the phase's measured rate and the seconds its steps
// left take at that rate; rewritten at most once per interval; the last report always.
TEST(ProgressFile, HoldsThePhasesRateAndSecondsLeftAndIsThrottled) {
  const std::string path = ::testing::TempDir() + "progress-file-test.json";
  double now = 100;
  gransweep::ProgressFile file(path, 5.0, [&now] { return now; });
  auto read = [&path] {
    std::FILE* f = std::fopen(path.c_str(), "r");
    std::string text;
    for (int c; f && (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
    if (f) std::fclose(f);
    return nlohmann::json::parse(text);
  };
  file.report(at("consolidate", 0.5, 300));  // the first report of a run is written
  EXPECT_EQ(read()["phase"], "consolidate");
  EXPECT_TRUE(read()["eta_seconds"].is_null());  // its length is not known
  file.report(at("shear", 0.0, 0, 1000));        // a new phase: the rate starts again
  now = 104;
  file.report(at("shear", 0.4, 400, 1000));  // within 5 s of the last write: not written
  EXPECT_EQ(read()["phase"], "consolidate");
  now = 110;
  file.report(at("shear", 0.5, 500, 1000));  // 500 steps in 10 s: 50 steps/s, 10 s left
  EXPECT_EQ(read()["steps_per_second"], 50.0);
  EXPECT_EQ(read()["eta_seconds"], 10.0);
  EXPECT_EQ(read()["total_steps"], 1000.0);
  now = 111;
  file.report(at("shear", 1.0, 1000, 1000));  // the last report, whatever the interval
  EXPECT_EQ(read()["eta_seconds"], 0.0);
  std::remove(path.c_str());
}
