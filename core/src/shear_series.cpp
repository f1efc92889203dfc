#include "gransweep/shear_series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gransweep/blocking_error.hpp"
#include "gransweep/mser.hpp"

namespace gransweep {
namespace {

struct ColumnDoc {
  std::string name;
  const char* unit;
  std::string description;
};

// The series.h5 layout: one dataset per entry, in this order: these, then the per-mode
// columns of energy_modes.hpp (stored_<mode>, then dissipated_<mode>), then kColumnsAfter.
const ColumnDoc kColumnsBefore[] = {
    {"step", "1", "shear steps at the end of the interval"},
    {"time", "s", "shear time at the end of the interval"},
    {"strain", "1", "shear strain u / h0 of the top platen (signed)"},
    {"travelled_strain", "1", "path length of the top platen / h0"},
    {"height", "m", "platen separation h"},
    {"tau", "Pa", "shear stress -F_x / A on the top platen, averaged over the interval"},
    {"sigma_n", "Pa", "normal stress F_y / A on the top platen (compression positive), averaged"},
    {"mu_s", "1", "slip friction tau / sigma_n"},
    {"mu_s_eff", "1", "tau sign(du) / sigma_n (equals mu_s in monotonic loading)"},
    {"mu_e", "1", "energy friction: (dissipated + damped) increment / (sigma_n A |du|)"},
    {"mu_stored", "1", "(stored + kinetic) increment / (sigma_n A |du|)"},
    {"mu_d", "1", "dilatancy -dh / |du| (negative while dilating)"},
    {"work_in", "J", "boundary work, cumulative"},
    {"kinetic", "J", "kinetic energy of the free particles"},
};
const ColumnDoc kColumnsAfter[] = {
    {"damped_normal", "J", "taken by the normal damper, cumulative"},
    {"damped_tangential", "J", "taken by the tangential damper, cumulative"},
    {"normal_loading_work", "J",
     "normal spring work over the steps in which the overlap grew, cumulative (what the "
     "paper's eq. 20 books as normal dissipation; not part of the balance)"},
    {"tangential_limit_work", "J",
     "the paper's eq. 21 read literally, cumulative: f_limit times the displacement "
     "increment of steps that start at the Coulomb limit, plus the elastic area up to the "
     "limit on steps that reach it (not part of the balance)"},
    {"residual", "J", "energy balance residual"},
    {"coordination", "1", "contacts per free particle (a platen contact counts once)"},
    {"sliding_fraction", "1", "fraction of contacts at their Coulomb limit"},
    {"inertial_number", "1", "I = (v_s / h) d_mean sqrt(rho / sigma_n)"},
    {"solid_fraction", "1",
     "solid fraction of the central half of the layer (|y - mean y of the free particles| <= h/4)"},
    {"coordination_backbone", "1",
     "contacts per free particle of the central half, rattlers excluded (fewer than 4 "
     "contacts without friction, 2 with, removed repeatedly); NaN at a sample where every "
     "particle there is a rattler (no backbone), which the window mean leaves out"},
    {"rattler_fraction", "1", "fraction of the central half's free particles that are rattlers"},
};

// The column of a per-mode series: "stored_" or "dissipated_" + the mode's name.
std::string mode_column(const char* prefix, const EnergyMode& m) {
  return prefix + std::string(m.name);
}

const std::vector<ColumnDoc>& columns_table() {
  static const std::vector<ColumnDoc> table = [] {
    std::vector<ColumnDoc> t(std::begin(kColumnsBefore), std::end(kColumnsBefore));
    for (const EnergyMode& m : kEnergyModes)
      t.push_back(
          {"stored_" + std::string(m.name), "J", "stored " + std::string(m.spring) + " energy"});
    for (const EnergyMode& m : kEnergyModes) {
      t.push_back({"dissipated_" + std::string(m.name), "J",
                   "dissipated by " + std::string(m.dissipation) + ", cumulative"});
    }
    t.insert(t.end(), std::begin(kColumnsAfter), std::end(kColumnsAfter));
    return t;
  }();
  return table;
}

double mean_of(const std::vector<double>& v, std::size_t lo, std::size_t hi) {
  double s = 0;
  for (std::size_t i = lo; i < hi; ++i) s += v[i];
  return hi > lo ? s / static_cast<double>(hi - lo) : 0.0;
}

double mean_of(const std::vector<double>& v) {
  return mean_of(v, 0, v.size());
}

std::string fixed(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// Why a sem is less than a plateau value, for the summary's warnings; empty when blocking
// found its plateau.
std::string sem_warning(const std::string& key, const MeanError& e) {
  if (e.plateau) return {};
  const std::string head = key + kSemWarning;
  if (e.samples < kMinBlocks) {
    return head + "only " + std::to_string(e.samples) + " window samples, fewer than the " +
           std::to_string(kMinBlocks) + " blocks blocking needs: the sem is std/sqrt(n), blind " +
           "to correlation between the samples";
  }
  return head + "no blocking plateau: the samples stay correlated over the longest blocks " +
         "the window allows (" + std::to_string(e.blocks) + " blocks of " +
         std::to_string(e.block) + " of its " + std::to_string(e.samples) +
         " samples), so the sem, read there, likely understates the error of the mean " + "(neff " +
         fixed(e.neff, 1) + "); a longer window would resolve it";
}

}  // namespace

void ShearSeries::append(const ShearSample& s) {
  const EnergyLedger& L = s.ledger;
  const ModeEnergies D = L.dissipated();
  const double before[] = {s.step,      s.time,    s.strain,  s.travelled_strain, s.height,
                           s.tau,       s.sigma_n, s.mu_s,    s.mu_s_eff,         s.mu_e,
                           s.mu_stored, s.mu_d,    L.work_in, L.kinetic()};
  const double after[] = {L.damped_normal,         L.damped_tangential, L.normal_loading_work,
                          L.tangential_limit_work, L.residual(),        s.coordination,
                          s.sliding_fraction,      s.inertial_number,   s.solid_fraction,
                          s.coordination_backbone, s.rattler_fraction};
  static_assert(std::size(before) == std::size(kColumnsBefore));
  static_assert(std::size(after) == std::size(kColumnsAfter));
  const auto& table = columns_table();
  std::size_t c = 0;
  for (double v : before) data_[table[c++].name].push_back(v);
  for (std::size_t k = 0; k < kModeCount; ++k) data_[table[c++].name].push_back(L.stored[k]);
  for (std::size_t k = 0; k < kModeCount; ++k) data_[table[c++].name].push_back(D[k]);
  for (double v : after) data_[table[c++].name].push_back(v);
}

std::vector<SeriesColumn> ShearSeries::columns() const {
  std::vector<SeriesColumn> out;
  for (const auto& c : columns_table()) {
    auto it = data_.find(c.name);
    out.push_back(
        {c.name, c.unit, c.description, it == data_.end() ? std::vector<double>{} : it->second});
  }
  return out;
}

ShearSeries ShearSeries::from_arrays(const std::map<std::string, std::vector<double>>& arrays) {
  ShearSeries s;
  for (const auto& c : columns_table()) {
    auto it = arrays.find(c.name);
    if (it != arrays.end()) s.data_[c.name] = it->second;
  }
  // A series written before these diagnostics existed: they read as zero.
  for (const char* name : {"normal_loading_work", "tangential_limit_work"}) {
    if (!s.data_.count(name) && s.data_.count("step"))
      s.data_[name].assign(s.data_["step"].size(), 0.0);
  }
  // Nor the layer structure (a checkpoint of an older version): unknown for those samples,
  // and the statistics average the samples that have it.
  for (const char* name : {"solid_fraction", "coordination_backbone", "rattler_fraction"}) {
    if (!s.data_.count(name) && s.data_.count("step"))
      s.data_[name].assign(s.data_["step"].size(), std::nan(""));
  }
  return s;
}

nlohmann::json ShearSeries::statistics(const Loading& loading, double h0, double amplitude) const {
  nlohmann::json out;
  const std::size_t n = size();
  if (n == 0) return out;
  const auto& travelled = data_.at("travelled_strain");
  const bool cyclic = loading.mode == LoadingMode::kCyclic;
  const double cycle = 4.0 * amplitude / h0;  // strain path per cycle

  // Window: samples whose interval starts at or after the window start.
  const double from = cyclic ? (loading.cycles > 1 ? cycle : 0.0) : loading.steady_from;
  std::size_t lo = 0;
  while (lo < n && (lo == 0 ? 0.0 : travelled[lo - 1]) < from * (1 - 1e-9)) ++lo;
  if (lo >= n) lo = n - 1;
  const std::size_t hi = n;
  auto window = [&](const char* name) {
    const auto& v = data_.at(name);
    return std::vector<double>(v.begin() + static_cast<long>(lo),
                               v.begin() + static_cast<long>(hi));
  };
  nlohmann::json warnings = nlohmann::json::array();
  auto add_stats = [&](const std::string& key, const std::vector<double>& values) {
    const MeanError e = blocking_mean_error(values);
    out[key + "_mean"] = e.mean;
    out[key + "_std"] = e.sd;
    out[key + "_sem"] = e.sem;
    out[key + "_neff"] = e.neff;
    out[key + "_sem_block"] = e.block;
    out[key + "_sem_plateau"] = e.plateau;
    if (const std::string w = sem_warning(key, e); !w.empty()) warnings.push_back(w);
  };
  add_stats("mu_s", window(cyclic ? "mu_s_eff" : "mu_s"));
  add_stats("mu_e", window("mu_e"));
  add_stats("mu_d", window("mu_d"));
  add_stats("mu_stored", window("mu_stored"));
  {
    const auto me = window("mu_e"), ms = window("mu_stored"), mu = window("mu_s_eff"),
               md = window("mu_d");
    std::vector<double> gap(me.size());
    for (std::size_t k = 0; k < me.size(); ++k) gap[k] = me[k] + ms[k] - (mu[k] + md[k]);
    out["mu_consistency"] = mean_of(gap);
  }
  const double target = loading.normal_stress_kpa * 1e3;
  const auto sigma = window("sigma_n");
  const double sigma_mean = mean_of(sigma);
  out["sigma_n_mean"] = sigma_mean;
  out["sigma_n_rel_error"] = sigma_mean / target - 1.0;
  double worst = 0;
  for (double s : sigma) worst = std::max(worst, std::abs(s / target - 1.0));
  out["sigma_n_max_rel_deviation"] = worst;
  out["inertial_number"] = mean_of(window("inertial_number"));
  out["coordination"] = mean_of(window("coordination"));
  out["sliding_fraction"] = mean_of(window("sliding_fraction"));
  for (const char* name : {"solid_fraction", "coordination_backbone", "rattler_fraction"}) {
    std::vector<double> known;
    for (double v : window(name)) {
      if (std::isfinite(v)) known.push_back(v);
    }
    if (!known.empty()) out[name] = mean_of(known);
  }
  const double window_start = lo == 0 ? 0.0 : travelled[lo - 1];
  out["steady_window"] = {window_start, travelled[hi - 1]};
  out["steady_samples"] = hi - lo;

  // Monotonic runs: where the stress and the volume settle, by MSER-5 over the whole
  // run, the later of the two. A cyclic run is periodic by design: no detection.
  if (!cyclic) {
    const MserTruncation by_stress = mser_truncation(data_.at("mu_s"));
    const MserTruncation by_volume = mser_truncation(data_.at("mu_d"));
    const MserTruncation& later = by_volume.samples > by_stress.samples ? by_volume : by_stress;
    const double detected = later.samples == 0 ? 0.0 : travelled[later.samples - 1];
    out["steady_from_detected"] = detected;
    const bool early = window_start < detected * (1 - 1e-9);
    out["window_before_steady_state"] = early;
    if (early) {
      warnings.push_back(
          std::string(kWindowWarning) + "starts at travelled strain " + fixed(window_start, 4) +
          " (loading.steady_from), before the steady state MSER-5 detects in mu_s and mu_d from " +
          fixed(detected, 4) + " (steady_from_detected)" +
          (later.at_limit ? ", the limit of its search (half the run), so maybe later still" : "") +
          ": the window statistics include part of the transient");
    }
  }

  // Energy split over the window: dissipated + damped per mode, over the total.
  auto increment = [&](const std::string& name) {
    const auto& v = data_.at(name);
    return v[hi - 1] - (lo == 0 ? 0.0 : v[lo - 1]);
  };
  // Each mode's dissipation over the window, plus what its damper took (normal and
  // tangential have one).
  ModeEnergies taken;
  for (std::size_t k = 0; k < kModeCount; ++k) {
    taken[k] = increment(mode_column("dissipated_", kEnergyModes[k]));
    if (const std::string damper = mode_column("damped_", kEnergyModes[k]); data_.count(damper))
      taken[k] += increment(damper);
  }
  const double damped = increment("damped_normal") + increment("damped_tangential");
  // Each mode's share of the total; all zero when nothing was dissipated.
  auto split = [&](const ModeEnergies& e) {
    const double total = e.total();
    nlohmann::json out = nlohmann::json::object();
    for (std::size_t k = 0; k < kModeCount; ++k)
      out[std::string(kEnergyModes[k].name)] = total > 0 ? e[k] / total : 0.0;
    return out;
  };
  out["energy_fraction"] = split(taken);
  const double total = taken.total();
  out["damping_fraction"] = total > 0 ? damped / total : 0.0;
  // The same split with the paper's eq. 20 accounting of the normal mode: every loading
  // increment of the normal spring counted as dissipated (plus the normal damper).
  const double paper_normal = increment("normal_loading_work") + increment("damped_normal");
  ModeEnergies eq20 = taken;
  eq20.normal = paper_normal;
  out["energy_fraction_eq20"] = split(eq20);
  // And with all three of the paper's equations read literally: eq. 21 for the tangential
  // mode (plus its damper), and eq. 22, moment times rotation, for rolling and twisting,
  // which is the whole work on those springs (dissipated + stored increase).
  ModeEnergies eq20_22 = eq20;
  eq20_22.tangential = increment("tangential_limit_work") + increment("damped_tangential");
  eq20_22.rolling = taken.rolling + increment("stored_rolling");
  eq20_22.twisting = taken.twisting + increment("stored_twisting");
  out["energy_fraction_eq20_22"] = split(eq20_22);

  // Peak slip friction over the whole run.
  const auto& mu = data_.at("mu_s_eff");
  const auto peak = std::max_element(mu.begin(), mu.end()) - mu.begin();
  out["mu_s_peak"] = mu[static_cast<std::size_t>(peak)];
  out["mu_s_peak_strain"] = travelled[static_cast<std::size_t>(peak)];

  // Regime, from the dilatancy rate against its noise.
  const double mu_d = out["mu_d_mean"], sem = out["mu_d_sem"];
  out["regime"] = mu_d < -2 * sem ? "dilating" : (mu_d > 2 * sem ? "compacting" : "critical");

  if (cyclic) {
    nlohmann::json cycles = nlohmann::json::array();
    // The sample that closes a cycle is recorded at the first step at or past the cycle's
    // end, up to one step's travel beyond it: it belongs to the cycle it closes.
    const auto& step = data_.at("step");
    const double per_step = step[0] > 0 ? travelled[0] / step[0] : 0.0;
    std::size_t first = 0;
    std::vector<std::string> dissipation;  // every mode's, then the dampers'
    for (const EnergyMode& m : kEnergyModes) dissipation.push_back(mode_column("dissipated_", m));
    for (const char* name : {"damped_normal", "damped_tangential"}) dissipation.push_back(name);
    for (int c = 0; c < loading.cycles && first < n; ++c) {
      std::size_t last = first;
      while (last < n && travelled[last] <= (c + 1) * cycle * (1 + 1e-9) + 1.5 * per_step) ++last;
      if (last == first) break;
      double dissipated = 0;
      for (const std::string& name : dissipation) {
        const auto& v = data_.at(name);
        dissipated += v[last - 1] - (first == 0 ? 0.0 : v[first - 1]);
      }
      cycles.push_back({{"cycle", c + 1},
                        {"mu_s_abs_mean", mean_of(data_.at("mu_s_eff"), first, last)},
                        {"mu_e_mean", mean_of(data_.at("mu_e"), first, last)},
                        {"mu_d_mean", mean_of(data_.at("mu_d"), first, last)},
                        {"dissipated", dissipated},
                        {"residual", data_.at("residual")[last - 1]}});
      first = last;
    }
    out["cycles"] = cycles;
  }
  out["warnings"] = warnings;
  return out;
}

}  // namespace gransweep
