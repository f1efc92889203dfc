// A long cyclic run: 50 triangular cycles (amplitude 0.2 % strain) on a tiny specimen.
// The ledger's residual does not grow from cycle to cycle, the servo holds sigma_n in
// every cycle, and the loop settles into a steady dissipation per cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "stability_support.hpp"

namespace gransweep::testing {
namespace {

double mean_over(const std::vector<double>& v, std::size_t lo, std::size_t hi) {
  return mean_of(
      std::vector<double>(v.begin() + static_cast<long>(lo), v.begin() + static_cast<long>(hi)));
}

// Per cycle, from series.h5: the series samples of each cycle (a sample closes the
// interval ending at its travelled strain; the one at a cycle's end is recorded at the
// first step past it, up to one step's travel, 1.3e-3 of a cycle here, later).
struct Cycles {
  std::vector<std::size_t> last;  // index of each cycle's final sample
  std::vector<double> sigma_mean;
  std::vector<int> samples;
};

Cycles split_cycles(const std::map<std::string, std::vector<double>>& series, int cycles,
                    double cycle_strain) {
  const auto& travelled = series.at("travelled_strain");
  const auto& sigma = series.at("sigma_n");
  Cycles out;
  out.last.assign(cycles, 0);
  out.sigma_mean.assign(cycles, 0.0);
  out.samples.assign(cycles, 0);
  for (std::size_t k = 0; k < travelled.size(); ++k) {
    const auto c = static_cast<std::size_t>(std::floor(travelled[k] / cycle_strain - 0.01));
    if (c >= out.last.size()) continue;
    out.last[c] = k;
    out.sigma_mean[c] += sigma[k];
    out.samples[c] += 1;
  }
  for (int c = 0; c < cycles; ++c) out.sigma_mean[c] /= std::max(1, out.samples[c]);
  return out;
}

double dissipated_at(const std::map<std::string, std::vector<double>>& series, std::size_t k) {
  double d = 0;
  for (const char* name : {"dissipated_normal", "dissipated_tangential", "dissipated_rolling",
                           "dissipated_twisting", "damped_normal", "damped_tangential"})
    d += series.at(name)[k];
  return d;
}

TEST(CyclicLong, FiftyCyclesKeepTheLedgerClosedAndSigmaNHeld) {
  ScratchDir dir;
  const nlohmann::json s = run_shear(dir / "run", long_cyclic_scene());
  ASSERT_TRUE(json_all_finite(s));
  ASSERT_EQ(s["cycles"].size(), static_cast<std::size_t>(kLongCycles));
  const auto series = read_series(dir / "run" / "series.h5");
  EXPECT_EQ(count_non_finite_in_h5(dir / "run" / "series.h5"), 0u);
  const Cycles cyc = split_cycles(series, kLongCycles, kLongCycleStrain);
  const auto& residual = series.at("residual");

  // Per cycle after the first (the first loading from rest): the residual's increment
  // over the cycle, relative to what the cycle dissipated.
  std::vector<double> leak, dissipated;
  for (int c = 1; c < kLongCycles; ++c) {
    EXPECT_EQ(cyc.samples[c], 8) << "cycle " << c + 1;
    const std::size_t a = cyc.last[c - 1], b = cyc.last[c];
    dissipated.push_back(dissipated_at(series, b) - dissipated_at(series, a));
    leak.push_back(std::abs(residual[b] - residual[a]) / dissipated.back());
  }
  const std::size_t n = leak.size();
  const double leak_first = mean_over(leak, 0, 5), leak_last = mean_over(leak, n - 5, n);
  double leak_max = 0;
  for (double l : leak) leak_max = std::max(leak_max, l);
  const double total = dissipated_at(series, residual.size() - 1);
  const double final_residual = s["energy"]["residual"].get<double>();
  const double target = 700e3;
  double worst_cycle_sigma = 0;
  for (double m : cyc.sigma_mean)
    worst_cycle_sigma = std::max(worst_cycle_sigma, std::abs(m / target - 1));
  const double d_early = mean_over(dissipated, 3, 8), d_late = mean_over(dissipated, n - 5, n);

  std::printf(
      "%d steps; per-cycle |residual increment| / dissipated: cycles 2-6 %.2e, 46-50 %.2e, max "
      "%.2e; final residual / total dissipated %.2e; balance error %.2e; worst per-cycle "
      "sigma_n mean %.4f, worst sample %.4f; dissipated per cycle 5-9 %.4e J, 46-50 %.4e J\n",
      s["steps"].get<int>(), leak_first, leak_last, leak_max, std::abs(final_residual) / total,
      s["energy_balance_error"].get<double>(), worst_cycle_sigma,
      max_rel_deviation(series.at("sigma_n"), target), d_early, d_late);

  // The residual grows by a steady, second-order amount per cycle (2.1e-11 J, 6e-5 of
  // the cycle's dissipation; 6.7e-12 J at dt_safety 0.075), never faster.
  EXPECT_LT(leak_last, 1.5 * leak_first);
  EXPECT_LT(leak_max, 3e-4);
  EXPECT_LT(std::abs(final_residual) / total, 2e-4);             // measured 5.6e-5
  EXPECT_LT(s["energy_balance_error"].get<double>(), 5e-5);      // measured 1.9e-5
  EXPECT_LT(std::abs(s["mu_consistency"].get<double>()), 2e-3);  // measured -3.0e-4
  EXPECT_LT(worst_cycle_sigma, 0.02);
  EXPECT_LT(max_rel_deviation(series.at("sigma_n"), target), 0.03);
  // A steady loop: the last cycles dissipate as much as cycles 5-9.
  EXPECT_NEAR(d_late / d_early, 1.0, 0.1);
}

// summary.json's cycles[] cover whole cycles. The sample closing a cycle is recorded at
// the first step whose travel reaches the cycle's end, up to one step's travel past it
// (v dt / h0 = 1.0e-5 strain here); it used to be binned into the next cycle, so cycle 1
// read 2.5923e-6 J dissipated (7/8 of the cycle) instead of 2.6722e-6 J.
TEST(CyclicLong, SummaryCyclesCoverWholeCycles) {
  ScratchDir dir;
  nlohmann::json scene = long_cyclic_scene();
  scene["loading"]["cycles"] = 3;
  const nlohmann::json s = run_shear(dir / "run", scene);
  const auto series = read_series(dir / "run" / "series.h5");
  const Cycles cyc = split_cycles(series, 3, kLongCycleStrain);
  ASSERT_EQ(s["cycles"].size(), 3u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(cyc.samples[c], 8) << "cycle " << c + 1;
    const double from = c == 0 ? 0.0 : dissipated_at(series, cyc.last[c - 1]);
    const double expected = dissipated_at(series, cyc.last[c]) - from;
    EXPECT_NEAR(s["cycles"][c]["dissipated"].get<double>(), expected, 1e-9 * expected)
        << "cycle " << c + 1;
    EXPECT_EQ(s["cycles"][c]["residual"].get<double>(), series.at("residual")[cyc.last[c]])
        << "cycle " << c + 1;
  }
}

}  // namespace
}  // namespace gransweep::testing
