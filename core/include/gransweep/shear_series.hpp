// The time series of a shear run (one sample per every_strain of platen travel) and the
// steady-state statistics the summary reports (docs/statistics.md).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/energy_ledger.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/series_file.hpp"
#include "gransweep/summary_warnings.hpp"  // the warnings it writes

namespace gransweep {

// One sampling interval. tau and sigma_n are time averages over the interval; mu_e,
// mu_stored and mu_d are increments over it divided by sigma_n A |du|.
struct ShearSample {
  double step = 0, time = 0;
  double strain = 0;            // u / h0, signed
  double travelled_strain = 0;  // path length / h0
  double height = 0;
  double tau = 0, sigma_n = 0;
  double mu_s = 0;      // tau / sigma_n
  double mu_s_eff = 0;  // tau sign(du) / sigma_n: the part of mu_s that does work
  double mu_e = 0, mu_stored = 0, mu_d = 0;
  EnergyLedger ledger;  // cumulative, at the end of the interval
  double coordination = 0, sliding_fraction = 0, inertial_number = 0;
  // The central half of the layer (layer_structure.hpp).
  double solid_fraction = 0, coordination_backbone = 0, rattler_fraction = 0;
};

class ShearSeries {
 public:
  void append(const ShearSample& s);
  std::size_t size() const { return data_.empty() ? 0 : data_.begin()->second.size(); }
  const std::vector<double>& operator[](const std::string& name) const { return data_.at(name); }

  std::vector<SeriesColumn> columns() const;  // with units and descriptions, for series.h5
  std::map<std::string, std::vector<double>> to_arrays() const { return data_; }
  static ShearSeries from_arrays(const std::map<std::string, std::vector<double>>& arrays);

  // Flat statistics over the steady window (monotonic: travelled strain >= steady_from;
  // cyclic: every cycle after the first), per-cycle statistics for cyclic runs, the
  // detected start of the steady state (monotonic runs) and the warnings.
  nlohmann::json statistics(const Loading& loading, double h0, double amplitude) const;

 private:
  std::map<std::string, std::vector<double>> data_;
};

}  // namespace gransweep
