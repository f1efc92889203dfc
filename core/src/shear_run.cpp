#include "gransweep/shear_run.hpp"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gransweep/errors.hpp"
#include "gransweep/free_run.hpp"
#include "gransweep/input_file.hpp"
#include "gransweep/layer_structure.hpp"
#include "gransweep/run_dir_names.hpp"
#include "gransweep/run_limits.hpp"
#include "gransweep/run_outputs.hpp"
#include "gransweep/series_file.hpp"
#include "gransweep/shear_series.hpp"
#include "gransweep/snapshot_file.hpp"
#include "gransweep/specimen.hpp"
#include "gransweep/state_file.hpp"
#include "gransweep/summary.hpp"
#include "gransweep/system.hpp"

namespace gransweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The run driver's state between steps: all doubles, so a checkpoint keeps them exactly.
struct Driver {
  double step = 0;       // shear steps done
  double h0 = 0;         // platen separation at the start of shear (m)
  double u = 0;          // top platen x displacement (m)
  double y_disp = 0;     // top platen y displacement since the start of shear (m)
  double travelled = 0;  // path length of the platen in x (m)
  double snapshot = 0;   // snapshots written
  double platen_contacts = 0;
  double servo_summed_error = 0;  // the servo's integral state (Pa), PlatenServo::accumulate
  // The open sampling interval.
  double n = 0, sum_tau = 0, sum_tau_eff = 0, sum_sigma = 0;
  double start_travelled = 0, start_h = 0, start_dissipated = 0, start_energy = 0;

  static constexpr int kFields = 16;
  std::vector<double> to_array() const {
    return {step,
            h0,
            u,
            y_disp,
            travelled,
            snapshot,
            platen_contacts,
            n,
            sum_tau,
            sum_tau_eff,
            sum_sigma,
            start_travelled,
            start_h,
            start_dissipated,
            start_energy,
            servo_summed_error};
  }
  static Driver from_array(const std::vector<double>& a) {
    if (a.size() != kFields)
      throw std::runtime_error("checkpoint: driver state has the wrong size");
    Driver d;
    double* f[] = {&d.step,
                   &d.h0,
                   &d.u,
                   &d.y_disp,
                   &d.travelled,
                   &d.snapshot,
                   &d.platen_contacts,
                   &d.n,
                   &d.sum_tau,
                   &d.sum_tau_eff,
                   &d.sum_sigma,
                   &d.start_travelled,
                   &d.start_h,
                   &d.start_dissipated,
                   &d.start_energy,
                   &d.servo_summed_error};
    for (int k = 0; k < kFields; ++k) *f[k] = a[k];
    return d;
  }
};

double dissipated_total(const EnergyLedger& l) {
  return l.dissipated().total() + l.damped();
}
double held_energy(const EnergyLedger& l) {
  return l.stored.total() + l.kinetic();
}

// A specimen file the scene names: anything that keeps it from being read as a specimen
// (not a regular file, not HDF5, truncated, not a specimen) is bad input naming
// /specimen/file (exit 2, not retried), not a transient failure.
Specimen read_specimen_input(const std::string& path) {
  try {
    require_regular_file(path, {kMaxSpecimenFileBytes});
    return read_specimen(path);
  } catch (const std::exception& e) {
    throw InvalidInput({"/specimen/file: cannot read \"" + path + "\" as a specimen: " + e.what()});
  }
}

// The preparation's step depends on the preparation's own contact law only, so that
// scenes differing in the shear phase (mu_p, mu_r, velocity) prepare the very same
// specimen.
double preparation_dt(const ContactParams& contact, const Preparation& preparation,
                      const TimeControl& time, double max_overlap, const Particles& probe) {
  const StableStep s =
      estimate_stable_step(preparation_contact(contact, preparation), probe, max_overlap);
  return time.dt ? std::min(*time.dt, s.dt) : time.dt_safety * s.dt;
}

// The shear phase of a specimen of height d.h0, whose step count check_shear_steps has
// passed. Reads the scene's contact law and numerics (the servo), loading, output and
// density (the inertial number).
class ShearDriver {
 public:
  ShearDriver(const ContactParams& contact, const Loading& loading, const Numerics& numerics,
              const OutputControl& output, double density, const std::string& dir, double dt,
              System& sys, Driver d, ShearSeries series)
      : loading_(loading),
        output_(output),
        density_(density),
        rattler_below_contacts_(contact.tangential_acts() ? 2 : 4),
        dir_(dir),
        dt_(dt),
        sys_(sys),
        d_(d),
        series_(std::move(series)) {
    const Box& box = sys_.box();
    area_ = box.size[0] * box.size[2];
    servo_ = make_servo(contact, loading.normal_stress_kpa, numerics, box, sys_.particles(), dt,
                        std::max(1.0, 10.0 * loading.shear_velocity));
    amplitude_ = loading.strain_amplitude * d_.h0;
    total_travel_ = shear_travel(loading, d_.h0);
    total_steps_ = shear_steps(loading, d_.h0, dt);
    double dsum = 0;
    std::size_t nfree = 0;
    for (std::size_t p = 0; p < sys_.particles().size(); ++p) {
      if (sys_.groups()[p] != 0) continue;
      dsum += 2.0 * sys_.particles().r[p];
      ++nfree;
    }
    mean_diameter_ = dsum / static_cast<double>(nfree);
    free_particles_ = nfree;
    if (series_.size() > 0) last_mu_s_ = series_[mu_s_column()].back();
  }

  double total_steps() const { return total_steps_; }
  const Driver& driver() const { return d_; }
  const ShearSeries& series() const { return series_; }

  // The report of the shear phase so far (steps counted from the start of shear).
  Progress progress() const {
    Progress p;
    const bool cyclic = loading_.mode == LoadingMode::kCyclic;
    p.phase = cyclic ? "cyclic" : "shear";
    p.steps = d_.step;
    p.total_steps = total_steps_;
    p.fraction = total_steps_ > 0 ? d_.step / total_steps_ : 1.0;
    p.strain = d_.u / d_.h0;
    p.mu_s = last_mu_s_;
    if (cyclic) {
      p.cycles = loading_.cycles;
      const double done = std::floor(d_.travelled / (4.0 * amplitude_) * (1 + 1e-12));
      p.cycle = std::min(p.cycles, static_cast<int>(done) + 1);
    }
    return p;
  }

  // Advances one step; returns false when the loading is complete.
  bool advance() {
    if (d_.step >= total_steps_) return false;
    const double v_s = loading_.shear_velocity;
    const double next = std::min(total_travel_, (d_.step + 1) * v_s * dt_);
    const double vx = (target_u(next) - d_.u) / dt_;
    const double sigma_now = sys_.group_force(Group::kTopPlaten)[1] / area_;
    const double vy = servo_.velocity(sigma_now, static_cast<std::size_t>(d_.platen_contacts), dt_,
                                      d_.servo_summed_error);
    d_.servo_summed_error = servo_.accumulate(d_.servo_summed_error, sigma_now);
    sys_.set_group_velocity(Group::kTopPlaten, Vec3(vx, vy, 0));
    sys_.set_group_velocity(Group::kBottomPlaten, Vec3::Zero());
    sys_.step();
    d_.u += vx * dt_;
    d_.y_disp += vy * dt_;
    d_.travelled = next;
    d_.step += 1;
    const Vec3 f = sys_.group_force(Group::kTopPlaten);
    const double tau = -f[0] / area_, sigma = f[1] / area_;
    d_.n += 1;
    d_.sum_tau += tau;
    d_.sum_tau_eff += vx >= 0 ? tau : -tau;
    d_.sum_sigma += sigma;
    if (std::fmod(d_.step, 100.0) == 1.0)
      d_.platen_contacts = static_cast<double>(sys_.group_contact_count(Group::kTopPlaten));
    if (d_.travelled >= next_boundary() * (1 - 1e-12) || d_.step >= total_steps_) record_sample();
    write_due_snapshots();
    return true;
  }

  // Every snapshot whose strain has been reached and that is not written yet. Called
  // before the first step too, so a snapshot at strain 0 shows the sheared specimen
  // at step 0.
  void write_due_snapshots() {
    const auto& snaps = output_.snapshots_at_strain;
    while (d_.snapshot < snaps.size() &&
           d_.travelled >= snaps[static_cast<std::size_t>(d_.snapshot)] * d_.h0 * (1 - 1e-12))
      write_snapshot();
  }

  void write_snapshot_collection() const {
    std::vector<std::string> files;
    for (std::size_t k = 0; k < static_cast<std::size_t>(d_.snapshot); ++k)
      files.push_back(dir_ + "/" + snapshot_name(k));
    if (!files.empty())
      gransweep::write_snapshot_collection(run_dir::in(dir_, run_dir::kSnapshots), files);
  }

  double height() const { return d_.h0 + d_.y_disp; }
  double mean_diameter() const { return mean_diameter_; }
  std::size_t free_particles() const { return free_particles_; }
  double amplitude() const { return amplitude_; }

 private:
  double target_u(double s) const {
    if (loading_.mode != LoadingMode::kCyclic) return s;
    const double a = amplitude_, phase = std::fmod(s, 4.0 * a);
    if (phase < a) return phase;
    if (phase < 3.0 * a) return 2.0 * a - phase;
    return phase - 4.0 * a;
  }

  // Sample boundaries: every every_strain of travel, and every cycle end.
  double next_boundary() const {
    const double every = output_.every_strain * d_.h0;
    double b = (std::floor(d_.start_travelled / every + 1e-9) + 1.0) * every;
    if (loading_.mode == LoadingMode::kCyclic) {
      const double cycle = 4.0 * amplitude_;
      b = std::min(b, (std::floor(d_.start_travelled / cycle + 1e-9) + 1.0) * cycle);
    }
    return std::min(b, total_travel_);
  }

  void record_sample() {
    const EnergyLedger& L = sys_.ledger();
    const double h = height(), du = d_.travelled - d_.start_travelled;
    const double sigma = d_.sum_sigma / d_.n, tau = d_.sum_tau / d_.n;
    const double norm = sigma * area_ * du;
    const ContactCounts c = sys_.contact_counts();
    const std::size_t touching = c.free_free + c.free_platen;
    ShearSample s;
    s.step = d_.step;
    s.time = d_.step * dt_;
    s.strain = d_.u / d_.h0;
    s.travelled_strain = d_.travelled / d_.h0;
    s.height = h;
    s.tau = tau;
    s.sigma_n = sigma;
    s.mu_s = tau / sigma;
    s.mu_s_eff = d_.sum_tau_eff / d_.n / sigma;
    s.mu_e = (dissipated_total(L) - d_.start_dissipated) / norm;
    s.mu_stored = (held_energy(L) - d_.start_energy) / norm;
    s.mu_d = -(h - d_.start_h) / du;
    s.ledger = L;
    s.coordination = (2.0 * c.free_free + c.free_platen) / static_cast<double>(free_particles_);
    s.sliding_fraction = touching > 0 ? static_cast<double>(c.sliding) / touching : 0.0;
    const LayerStructure layer = central_layer_structure(sys_, h, rattler_below_contacts_);
    s.solid_fraction = layer.solid_fraction;
    s.coordination_backbone = layer.coordination_backbone;
    s.rattler_fraction = layer.rattler_fraction;
    s.inertial_number = loading_.shear_velocity / h * mean_diameter_ * std::sqrt(density_ / sigma);
    series_.append(s);
    last_mu_s_ = loading_.mode == LoadingMode::kCyclic ? s.mu_s_eff : s.mu_s;
    d_.n = d_.sum_tau = d_.sum_tau_eff = d_.sum_sigma = 0;
    d_.start_travelled = d_.travelled;
    d_.start_h = h;
    d_.start_dissipated = dissipated_total(L);
    d_.start_energy = held_energy(L);
  }

  // The mu_s progress shows, as the summary's mu_s_mean takes it: cyclic runs in the
  // direction of shear.
  const char* mu_s_column() const {
    return loading_.mode == LoadingMode::kCyclic ? "mu_s_eff" : "mu_s";
  }

  std::string snapshot_name(std::size_t k) const { return run_dir::snapshot(k); }

  void write_snapshot() {
    const auto k = static_cast<std::size_t>(d_.snapshot);
    const Particles& P = sys_.particles();
    Snapshot snap;
    snap.strain = d_.u / d_.h0;
    snap.travelled_strain = d_.travelled / d_.h0;
    snap.time = d_.step * dt_;
    snap.step = static_cast<std::uint64_t>(d_.step);
    snap.box = sys_.box();
    snap.x = P.x;
    snap.v = P.v;
    snap.w = P.w;
    snap.r = P.r;
    snap.group = sys_.groups();
    for (const Eigen::Matrix3d& m : sys_.particle_stresses()) {
      // Eq. 16 is tension positive; stored compression positive, like sigma_n.
      std::array<double, 9> a;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a[3 * i + j] = -m(i, j);
      snap.stress.push_back(a);
      const Eigen::Matrix3d sym = -0.5 * (m + m.transpose());
      snap.sigma_max.push_back(
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(sym, Eigen::EigenvaluesOnly)
              .eigenvalues()
              .maxCoeff());
    }
    gransweep::write_snapshot(dir_ + "/" + snapshot_name(k), snap);
    d_.snapshot += 1;
  }

  const Loading& loading_;
  const OutputControl& output_;
  double density_;
  // Free particles with fewer contacts are rattlers (layer_structure.hpp): 2 with
  // friction, 4 without.
  int rattler_below_contacts_;
  std::string dir_;
  double dt_;
  System& sys_;
  Driver d_;
  ShearSeries series_;
  PlatenServo servo_;
  double area_ = 0, amplitude_ = 0, total_travel_ = 0, total_steps_ = 0, mean_diameter_ = 0;
  std::size_t free_particles_ = 0;
  std::optional<double> last_mu_s_;  // for progress reports only
};

void write_checkpoint_file(const std::string& path, const System& sys, const ShearDriver& drv) {
  std::map<std::string, std::vector<double>> arrays = drv.series().to_arrays();
  arrays["driver"] = drv.driver().to_array();
  write_checkpoint(path, sys.state_view(),
                   {{"format", "gransweep-shear-checkpoint"}, {"step", drv.driver().step}}, arrays);
}

TimeStepProbe probe_of(const Scene& scene) {
  return shear_time_step_probe(scene.specimen.fractions, scene.density,
                               scene.numerics.rotational_inertia_scale);
}

}  // namespace

TimeStep shear_time_step(const Scene& scene) {
  return resolve_time_step(probe_of(scene), scene.contact, scene.time, scene.numerics.max_overlap);
}

nlohmann::json run_shear_scene(const Scene& scene, const std::string& dir, bool resume,
                               const ProgressFn& progress) {
  fs::create_directories(dir);
  const TimeStepProbe probe = probe_of(scene);
  const TimeStep ts =
      resolve_time_step(probe, scene.contact, scene.time, scene.numerics.max_overlap);
  const double dt = ts.dt;
  const double r_min = probe.particles.r[0];
  const SystemConfig config{dt, scene.numerics.skin * r_min, scene.numerics.max_overlap};
  const std::string checkpoint_path = run_dir::in(dir, run_dir::kCheckpoint);

  std::optional<System> sys;
  Driver driver;
  ShearSeries series;
  nlohmann::json specimen_info;
  if (resume && fs::exists(checkpoint_path)) {
    Checkpoint cp = read_checkpoint(checkpoint_path);
    driver = Driver::from_array(cp.arrays.at("driver"));
    series = ShearSeries::from_arrays(cp.arrays);
    sys.emplace(std::move(cp.state), scene.contact, config);
    specimen_info = read_specimen(run_dir::in(dir, run_dir::kSpecimen)).meta;
  } else {
    SystemState state;
    if (!scene.specimen.file.empty()) {
      Specimen sp = read_specimen_input(scene.specimen.file);
      state = std::move(sp.state);
      specimen_info = sp.meta;
      write_specimen(run_dir::in(dir, run_dir::kSpecimen), state, specimen_info);
    } else {
      const double prep_dt = preparation_dt(scene.contact, scene.specimen.preparation, scene.time,
                                            scene.numerics.max_overlap, probe.particles);
      PreparedSpecimen prepared =
          prepare_specimen(scene.specimen, scene.contact, scene.density, scene.numerics,
                           scene.loading.normal_stress_kpa, prep_dt, progress);
      state = std::move(prepared.state);
      specimen_info = prepared.info;
      write_specimen(run_dir::in(dir, run_dir::kSpecimen), state, specimen_info);
    }
    // Shear phase: the scene's own contact law, no preparation effects.
    sys.emplace(std::move(state), scene.contact, config);
    sys->restart_phase();
    double top = 0, bottom = 0;
    const auto& P = sys->particles();
    for (auto p : sys->group_members(Group::kTopPlaten)) top += P.x[p][1];
    for (auto p : sys->group_members(Group::kBottomPlaten)) bottom += P.x[p][1];
    driver.h0 = top / sys->group_members(Group::kTopPlaten).size() -
                bottom / sys->group_members(Group::kBottomPlaten).size();
    driver.start_h = driver.h0;
    driver.start_dissipated = dissipated_total(sys->ledger());
    driver.start_energy = held_energy(sys->ledger());
  }

  if (auto errors = check_shear_steps(scene.loading, scene.time, driver.h0, driver.h0, dt);
      !errors.empty())
    throw InvalidInput(std::move(errors));
  ShearDriver drv(scene.contact, scene.loading, scene.numerics, scene.output, scene.density, dir,
                  dt, *sys, driver, std::move(series));
  const auto start = Clock::now();
  auto last_checkpoint = start;
  const double start_step = drv.driver().step;
  const std::uint64_t every_steps = scene.output.checkpoint_every_steps;
  const double every_seconds = 60.0 * scene.output.checkpoint_every_minutes;
  drv.write_due_snapshots();
  if (progress) progress(drv.progress());
  // The state dem-run --continue starts from: one step before the end, the last state a
  // longer run shares (the final step is shortened to land on the run's total strain).
  const std::string continue_path = run_dir::in(dir, run_dir::kContinue);
  const double continue_step = drv.total_steps() - 1;
  if (drv.driver().step == continue_step) write_checkpoint_file(continue_path, *sys, drv);
  while (drv.advance()) {
    const double step = drv.driver().step;
    if (step == continue_step) write_checkpoint_file(continue_path, *sys, drv);
    const bool by_steps =
        every_steps > 0 && std::fmod(step, static_cast<double>(every_steps)) == 0.0;
    const bool by_time =
        every_seconds > 0 &&
        std::chrono::duration<double>(Clock::now() - last_checkpoint).count() > every_seconds;
    if ((by_steps || by_time) && step < drv.total_steps()) {
      write_checkpoint_file(checkpoint_path, *sys, drv);
      last_checkpoint = Clock::now();
    }
    if (progress && std::fmod(step, kProgressEverySteps) == 0.0 && step < drv.total_steps())
      progress(drv.progress());
  }
  if (progress) progress(drv.progress());
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  drv.write_snapshot_collection();

  const ShearSeries& out = drv.series();
  write_series(run_dir::in(dir, run_dir::kSeries), out.columns(),
               {{"scene_kind", std::string(to_string(SceneKind::kSimpleShear))},
                {"normal_stress_target_pa", scene.loading.normal_stress_kpa * 1e3},
                {"h0_m", drv.driver().h0},
                {"area_m2", sys->box().size[0] * sys->box().size[2]},
                {"dt_s", dt},
                {"energy_modes", energy_mode_names()},
                {"code_version", provenance_json()["code_version"]}});

  nlohmann::json summary = out.statistics(scene.loading, drv.driver().h0, drv.amplitude());
  summary["kind"] = std::string(to_string(SceneKind::kSimpleShear));
  summary["particles"] = sys->particles().size();
  summary["free_particles"] = drv.free_particles();
  summary["steps"] = static_cast<std::uint64_t>(drv.driver().step);
  summary["dt"] = dt;
  summary["time"] = drv.driver().step * dt;
  summary["time_step"] = time_step_json(dt, ts.stable);
  summary["energy"] = energy_json(sys->ledger());
  summary["energy_balance_error"] = sys->ledger().balance_error();
  summary["h0"] = drv.driver().h0;
  summary["mean_diameter"] = drv.mean_diameter();
  summary["specimen"] = specimen_info;
  summary["contacts"] = sys->touching_count();
  summary["neighbor_builds"] = sys->neighbors().builds();
  summary["threads"] = omp_get_max_threads();
  summary["wall_seconds"] = wall;
  summary["particle_steps_per_second"] =
      wall > 0
          ? (drv.driver().step - start_step) * static_cast<double>(sys->particles().size()) / wall
          : 0.0;
  summary["provenance"] = provenance_json();
  if (scene.output.final_state) summary["final_particles"] = particle_state_json(sys->particles());
  summary["outputs"] = output_manifest(dir);
  write_summary(run_dir::in(dir, run_dir::kSummary), summary);
  fs::remove(checkpoint_path);
  return summary;
}

nlohmann::json prepare_specimen_only(const Scene& scene, const std::string& dir,
                                     const ProgressFn& progress) {
  fs::create_directories(dir);
  const TimeStepProbe probe = probe_of(scene);
  // Refuses a shear dt above the stable step, as a run would.
  resolve_time_step(probe, scene.contact, scene.time, scene.numerics.max_overlap);
  const double dt = preparation_dt(scene.contact, scene.specimen.preparation, scene.time,
                                   scene.numerics.max_overlap, probe.particles);
  const auto start = Clock::now();
  PreparedSpecimen prepared =
      prepare_specimen(scene.specimen, scene.contact, scene.density, scene.numerics,
                       scene.loading.normal_stress_kpa, dt, progress);
  write_specimen(run_dir::in(dir, run_dir::kSpecimen), prepared.state, prepared.info);
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  nlohmann::json summary = {{"kind", "specimen"},
                            {"particles", prepared.state.particles.size()},
                            {"dt", dt},
                            {"specimen", prepared.info},
                            {"wall_seconds", wall},
                            {"threads", omp_get_max_threads()},
                            {"provenance", provenance_json()},
                            {"outputs", output_manifest(dir)}};
  write_summary(run_dir::in(dir, run_dir::kSummary), summary);
  return summary;
}

}  // namespace gransweep
