#include "gransweep/specimen.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "gransweep/contact_models/registry.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/free_run.hpp"
#include "gransweep/spatial_order.hpp"

namespace gransweep {

std::vector<SizeFraction> scaled_fractions(const SpecimenSpec& spec) {
  std::vector<SizeFraction> out = spec.fractions;
  for (auto& f : out) f.count = std::max(1, static_cast<int>(std::lround(f.count * spec.scale)));
  return out;
}

Vec3 scaled_box_m(const SpecimenSpec& spec) {
  return spec.box_mm * 1e-3 * std::cbrt(spec.scale);
}

namespace {

// The particles renumbered along a Morton curve through cells of about one large
// diameter (spatial_order.hpp).
Particles in_spatial_order(const Particles& p, double cell) {
  return permuted(p, spatial_order(p.x, cell));
}

}  // namespace

std::pair<Box, Particles> random_loose_packing(const SpecimenSpec& spec, double density,
                                               double rotational_inertia_scale) {
  std::vector<double> radii;
  for (const auto& f : scaled_fractions(spec))
    for (int k = 0; k < f.count; ++k) radii.push_back(f.radius_um * 1e-6);
  std::sort(radii.rbegin(), radii.rend());  // largest first, so they find room
  double solid = 0;
  for (double r : radii) solid += 4.0 / 3.0 * M_PI * r * r * r;

  const Vec3 target = scaled_box_m(spec);
  Box box;
  box.periodic = {true, true, true};
  box.size = Vec3(target[0], solid / (spec.preparation.initial_fraction * target[0] * target[2]),
                  target[2]);

  // Random sequential addition on a cell grid of the largest diameter.
  const double cell = 2.0 * radii.front();
  std::array<int, 3> n;
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(box.size[k] / cell));
  std::vector<std::vector<std::uint32_t>> cells(static_cast<std::size_t>(n[0]) * n[1] * n[2]);
  auto cell_of = [&](const Vec3& x, int k) {
    return std::clamp(static_cast<int>(x[k] / box.size[k] * n[k]), 0, n[k] - 1);
  };
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Particles p;
  for (double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 1000000)
        throw std::runtime_error(
            "specimen: random packing too dense; lower preparation.initial_fraction");
      const Vec3 x(unit(rng) * box.size[0], unit(rng) * box.size[1], unit(rng) * box.size[2]);
      const int cx = cell_of(x, 0), cy = cell_of(x, 1), cz = cell_of(x, 2);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            const int a = (cx + dx + n[0]) % n[0], b = (cy + dy + n[1]) % n[1],
                      c = (cz + dz + n[2]) % n[2];
            for (const std::uint32_t q :
                 cells[(static_cast<std::size_t>(c) * n[1] + b) * n[0] + a]) {
              if (box.min_image(x - p.x[q]).squaredNorm() < std::pow(r + p.r[q], 2)) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      cells[(static_cast<std::size_t>(cz) * n[1] + cy) * n[0] + cx].push_back(
          static_cast<std::uint32_t>(p.size()));
      p.add(x, Vec3::Zero(), Vec3::Zero(), r, density, rotational_inertia_scale);
      break;
    }
  }
  return {box, in_spatial_order(p, cell)};
}

double PlatenServo::velocity(double measured_stress, std::size_t platen_contacts, double dt,
                             double summed_error) const {
  // v dt K_n N_c / A is the stress change one step of platen motion makes on its own
  // contacts; correct the fraction gain_per_step of the error each step, plus the integral
  // part. Compression positive: too much stress lifts the platen.
  const double contacts = static_cast<double>(std::max<std::size_t>(platen_contacts, 1));
  const double error = measured_stress - target_stress + integral_gain * summed_error;
  const double v = gain_per_step * error * area / (stiffness * contacts * dt);
  return std::clamp(v, -max_speed, max_speed);
}

double PlatenServo::accumulate(double summed_error, double measured_stress) const {
  if (integral_gain == 0) return 0;
  const double bound = target_stress / integral_gain;
  return std::clamp(summed_error + (measured_stress - target_stress) * dt_over_contact_time, -bound,
                    bound);
}

// The normal stiffness of a typical contact under the target stress: K_n for
// walton_braun; for a stiffness that grows with the overlap, the tangent stiffness of two
// mean spheres (R* = r_mean / 2) carrying sigma_n d_mean^2.
namespace {
double servo_stiffness(const ContactParams& contact, double target_stress,
                       const Particles& particles) {
  double r_sum = 0;
  for (double r : particles.r) r_sum += r;
  const double r_mean = r_sum / static_cast<double>(particles.size());
  const double force = target_stress * 4 * r_mean * r_mean;
  double k = 0;
  NormalModels::visit(contact.normal_model, [&](auto model) {
    k = decltype(model)::type::servo_stiffness(contact, 0.5 * r_mean, force);
  });
  return k;
}
}  // namespace

PlatenServo make_servo(const ContactParams& contact, double normal_stress_kpa,
                       const Numerics& numerics, const Box& box, const Particles& particles,
                       double dt, double max_speed) {
  double mass = 0;
  for (double m : particles.m) mass += m;
  const double target_stress = normal_stress_kpa * 1e3;
  const double stiffness = servo_stiffness(contact, target_stress, particles);
  const double contact_time = std::sqrt(mass / static_cast<double>(particles.size()) / stiffness);
  PlatenServo s;
  s.target_stress = target_stress;
  s.area = box.size[0] * box.size[2];
  s.dt_over_contact_time = dt / contact_time;
  s.gain_per_step = std::min(0.5, numerics.servo_gain * dt / contact_time);
  s.integral_gain = numerics.servo_integral;
  s.stiffness = stiffness;
  s.max_speed = max_speed;
  return s;
}

namespace {

struct Criteria {
  double stress_error, unbalanced, kinetic_ratio;
  bool met(const Preparation& p) const {
    return std::abs(stress_error) < p.stress_tolerance && unbalanced < p.unbalanced_force_ratio &&
           kinetic_ratio < p.kinetic_ratio;
  }
  // How far towards its limit each criterion has come, on a log scale (1 -> 0, limit -> 1:
  // the ratios fall roughly exponentially); the least advanced one. 1 exactly when met.
  double fraction(const Preparation& p) const {
    auto towards = [](double x, double limit) {
      if (x < limit) return 1.0;
      if (limit >= 1.0) return 0.0;
      return std::clamp(std::log(x) / std::log(limit), 0.0, 1.0);
    };
    return std::min({towards(std::abs(stress_error), p.stress_tolerance),
                     towards(unbalanced, p.unbalanced_force_ratio),
                     towards(kinetic_ratio, p.kinetic_ratio)});
  }
};

void report(const ProgressFn& progress, std::string_view phase, double fraction,
            std::uint64_t steps) {
  if (!progress) return;
  Progress p;
  p.phase = phase;
  p.fraction = fraction;
  p.steps = static_cast<double>(steps);
  progress(p);
}

Criteria measure(const System& s, double stress, double target) {
  const ContactCounts counts = s.contact_counts();
  const double stored = s.ledger().stored.total();
  return {(stress - target) / target,
          counts.mean_force > 0 ? s.mean_free_net_force() / counts.mean_force : 1.0,
          stored > 0 ? s.ledger().kinetic() / stored : 1.0};
}

std::string describe(const Criteria& c) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "stress error %.3g, unbalanced-force ratio %.3g, kinetic/stored %.3g",
                c.stress_error, c.unbalanced, c.kinetic_ratio);
  return buf;
}

// A preparation that does not settle is a property of the scene, not a transient fault:
// a NumericalFailure (dem-run exit 3, not retried by dem-sweep) naming the criteria and
// the keys that control them. Seen with rough preparations (mu_p 0.8): forces balance
// to 1e-12 while force-free particles keep kinetic/stored near 1e-3.
NumericalFailure not_settled(const char* stage, const Preparation& prep, const Criteria& c) {
  char limits[200];
  std::snprintf(limits, sizeof limits, "limits %.3g, %.3g, %.3g", prep.stress_tolerance,
                prep.unbalanced_force_ratio, prep.kinetic_ratio);
  return NumericalFailure("specimen preparation: " + std::string(stage) +
                          " did not reach equilibrium in " + std::to_string(prep.max_steps) +
                          " steps (" + describe(c) + "; " + limits +
                          " from /specimen/preparation/stress_tolerance, "
                          "unbalanced_force_ratio, kinetic_ratio; or raise max_steps)");
}

}  // namespace

PreparedSpecimen prepare_specimen(const SpecimenSpec& spec, const ContactParams& contact,
                                  double density, const Numerics& numerics,
                                  double normal_stress_kpa, double dt, const ProgressFn& progress) {
  const Preparation& prep = spec.preparation;
  const double target = normal_stress_kpa * 1e3;
  auto [box, particles] = random_loose_packing(spec, density, numerics.rotational_inertia_scale);
  const double r_min = *std::min_element(particles.r.begin(), particles.r.end());
  const double r_max = *std::max_element(particles.r.begin(), particles.r.end());
  const SystemConfig config{dt, numerics.skin * r_min, numerics.max_overlap};
  System sys(box, std::move(particles), preparation_contact(contact, prep), config);
  sys.set_local_damping(prep.local_damping);
  sys.set_virial_tracking(true);  // the consolidation servo reads sigma_yy every step
  const std::uint64_t check_every = 100;
  // The layer settles under its real boundary for at least this long, even when the
  // periodic consolidation already left it in equilibrium.
  const std::uint64_t kMinSettleSteps = 1000;

  // Stage 2: periodic consolidation with an affine height servo on sigma_yy.
  std::uint64_t steps = 0;
  Criteria c{-1, 1, 1};
  // For the display only: while the packing is loose the criteria stand still and the
  // compaction moves, from initial_fraction towards a dense random packing's solid
  // fraction (about 0.6); the estimate is half of each.
  const double start_height = sys.box().size[1];
  auto consolidated = [&] {
    const double phi = prep.initial_fraction * start_height / sys.box().size[1];
    const double compaction =
        std::clamp((phi - prep.initial_fraction) / (0.6 - prep.initial_fraction), 0.0, 1.0);
    return 0.5 * compaction + 0.5 * c.fraction(prep);
  };
  for (; steps < prep.max_steps; ++steps) {
    const double sigma_yy = sys.contact_virial()(1, 1) / sys.box().volume();
    const double error = (sigma_yy - target) / target;
    // Full speed while loose, proportional near the target (compression positive).
    const double rate = prep.max_compression_rate * std::clamp(-error, -1.0, 1.0);
    sys.scale_axis(1, 1.0 - rate * dt);
    sys.step();
    if (steps % check_every == 0) {
      c = measure(sys, sigma_yy, target);
      if (c.met(prep)) break;
      report(progress, "consolidate", consolidated(), steps);
    }
  }
  if (!c.met(prep)) throw not_settled("periodic consolidation", prep, c);
  report(progress, "consolidate", 1.0, steps);
  const std::uint64_t consolidation_steps = steps;

  // Stage 3: cut the platens and settle under the top-platen servo.
  const double cut = 2.0 * r_max + config.skin_length;
  const double height = sys.box().size[1];
  std::vector<std::uint8_t> group(sys.particles().size(), 0);
  for (std::size_t p = 0; p < group.size(); ++p) {
    const double y = sys.particles().x[p][1];
    if (y < cut) group[p] = static_cast<std::uint8_t>(Group::kBottomPlaten);
    if (y > height - cut) group[p] = static_cast<std::uint8_t>(Group::kTopPlaten);
  }
  sys.set_virial_tracking(false);
  sys.open_axis_with_platens(1, group);
  // Settling speed cap independent of the shear velocity: preparation must not depend
  // on the shear phase's settings.
  const PlatenServo servo =
      make_servo(contact, normal_stress_kpa, numerics, sys.box(), sys.particles(), dt, 1.0);
  std::size_t platen_contacts = 0;
  for (steps = 0; steps < prep.max_steps; ++steps) {
    const double sigma = sys.group_force(Group::kTopPlaten)[1] / servo.area;
    sys.set_group_velocity(Group::kTopPlaten,
                           Vec3(0, servo.velocity(sigma, platen_contacts, dt), 0));
    sys.set_group_velocity(Group::kBottomPlaten, Vec3::Zero());
    sys.step();
    if (steps % check_every == 0) {
      platen_contacts = sys.group_contact_count(Group::kTopPlaten);
      c = measure(sys, sys.group_force(Group::kTopPlaten)[1] / servo.area, target);
      if (steps >= kMinSettleSteps && c.met(prep)) break;
      report(progress, "settle",
             std::min(c.fraction(prep), static_cast<double>(steps) / kMinSettleSteps), steps);
    }
  }
  if (!c.met(prep)) throw not_settled("settling under the platen", prep, c);
  report(progress, "settle", 1.0, steps);

  // Bring everything to rest: the shear phase starts from a static specimen. The state
  // is moved out of the System, not copied (a copy would double the contact memory).
  SystemState state = std::move(sys).release_state();
  for (auto& v : state.particles.v) v.setZero();
  for (auto& w : state.particles.w) w.setZero();
  double solid = 0;
  for (std::size_t p = 0; p < group.size(); ++p)
    solid += 4.0 / 3.0 * M_PI * std::pow(state.particles.r[p], 3);
  nlohmann::json info = {
      {"particles", group.size()},
      {"preparation_version", kPreparationVersion},
      {"platen_particles",
       std::count_if(group.begin(), group.end(), [](auto g) { return g != 0; })},
      {"box_x", state.box.size[0]},
      {"box_z", state.box.size[2]},
      {"consolidation_steps", consolidation_steps},
      {"settle_steps", steps},
      {"solid_fraction_periodic", solid / (height * state.box.size[0] * state.box.size[2])},
      {"stress_error", c.stress_error},
      {"unbalanced_force_ratio", c.unbalanced},
      {"kinetic_ratio", c.kinetic_ratio}};
  return {std::move(state), info};
}

}  // namespace gransweep
