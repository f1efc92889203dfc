#include "gransweep/system.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "gransweep/errors.hpp"
#include "gransweep/parallel.hpp"

namespace gransweep {
namespace {

// Adds the time since the last mark to one phase's total (only while timing is on).
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void mark(double& total) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    total += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

System::System(const Box& box, Particles particles, const ContactParams& contact,
               const SystemConfig& config)
    : System(box, particles, std::vector<std::uint8_t>(particles.size(), 0), contact, config) {}

System::System(const Box& box, Particles particles, std::vector<std::uint8_t> group,
               const ContactParams& contact, const SystemConfig& config)
    : box_(box),
      particles_(std::move(particles)),
      group_(std::move(group)),
      contact_(contact),
      config_(config),
      neighbors_(config.skin_length) {
  for (auto& x : particles_.x) box_.wrap(x);
  select_kernel();
  index_groups();
  rebuild_neighbours();
  // Loads at t = 0: springs do not advance (zero increment), and the energy of contacts
  // that already overlap is the initial stored energy, not work.
  restart_phase();
}

System::System(SystemState state, const ContactParams& contact, const SystemConfig& config)
    : box_(state.box),
      particles_(std::move(state.particles)),
      group_(std::move(state.group)),
      contact_(contact),
      config_(config),
      neighbors_(config.skin_length),
      ledger_(state.ledger),
      step_(state.step) {
  select_kernel();
  index_groups();
  neighbors_.restore(std::move(state.contacts), std::move(state.x_at_build), state.neighbor_builds,
                     particles_.size());
}

SystemState System::export_state() const {
  return copy_of(state_view());
}

SystemState System::release_state() && {
  const std::uint64_t builds = neighbors_.builds();
  return SystemState{box_,
                     std::move(particles_),
                     std::move(group_),
                     neighbors_.release_contacts(),
                     neighbors_.release_x_at_build(),
                     builds,
                     ledger_,
                     step_};
}

SystemStateView System::state_view() const {
  return SystemStateView{box_,
                         particles_,
                         group_,
                         neighbors_.contacts(),
                         neighbors_.x_at_build(),
                         neighbors_.builds(),
                         ledger_,
                         step_};
}

void System::set_virial_tracking(bool on) {
  track_virial_ = on;
  select_kernel();
}

std::size_t System::rebuild_neighbours() {
  try {
    return neighbors_.rebuild(box_, particles_, &group_);
  } catch (const NeighbourOverflow& e) {
    throw NumericalFailure("step " + std::to_string(step_) + ": " + e.what());
  }
}

void System::index_groups() {
  for (auto& m : members_) m.clear();
  for (std::uint32_t p = 0; p < group_.size(); ++p) members_[group_[p]].push_back(p);
}

void System::restart_phase() {
  evaluate_contacts(0.0);
  gather_loads();
  ledger_ = EnergyLedger{};
  measure_kinetic();
  update_ledger(true);
  check_ledger_finite();
}

void System::open_axis_with_platens(int axis, std::vector<std::uint8_t> group) {
  group_ = std::move(group);
  index_groups();
  box_.periodic[axis] = false;
  // Pairs between platen particles, and contacts across the face just cut, leave the
  // list; every other contact keeps its history.
  rebuild_neighbours();
  restart_phase();
}

void System::set_gravity(const Vec3& g) {
  gravity_ = g;
  has_gravity_ = g != Vec3::Zero();
}

void System::set_group_velocity(Group g, const Vec3& v) {
  for (const std::uint32_t p : members_[static_cast<int>(g)]) {
    particles_.v[p] = v;
    particles_.w[p].setZero();
  }
}

Vec3 System::group_force(Group g) const {
  Vec3 f = Vec3::Zero();
  for (const std::uint32_t p : members_[static_cast<int>(g)]) f += particles_.f[p];
  return f;
}

const std::vector<std::uint32_t>& System::group_members(Group g) const {
  return members_[static_cast<int>(g)];
}

void System::scale_axis(int axis, double factor) {
  box_.size[axis] *= factor;
  for (auto& x : particles_.x) x[axis] *= factor;
}

double System::platen_power_sum() const {
  double sum = 0;
  for (int g = 1; g < 3; ++g)
    for (const std::uint32_t p : members_[g]) sum += particles_.f[p].dot(particles_.v[p]);
  return sum;
}

void System::step() {
  const double dt = config_.dt;
  PhaseClock clock(timing_);
  StepPhaseTimes& times = phase_times_;
  const double idle_before = timing_ ? shares_.idle_seconds() : 0.0;
  const bool moved_far = has_gravity_ ? kick_drift<true>(0.5 * dt) : kick_drift<false>(0.5 * dt);
  packed_current_ = true;
  ++step_;
  clock.mark(times.integrate);
  if (moved_far) {
    if (rebuild_neighbours() != 0) {
      std::ostringstream msg;
      msg << "step " << step_ << ": a loaded contact left the neighbour list (skin "
          << neighbors_.skin() << " m too small for this motion)";
      throw NumericalFailure(msg.str());
    }
  }
  // Boundary work: the platens' displacement this step against the contact force on
  // them, trapezoid over the step (platen velocities are constant within a step).
  const double power_old = platen_power_sum();
  clock.mark(times.neighbor);
  evaluate_contacts(dt);
  clock.mark(times.contacts);
  const bool damping = local_damping_ > 0;
  if (has_gravity_) {
    damping ? gather_kick_measure<true, true>(0.5 * dt)
            : gather_kick_measure<true, false>(0.5 * dt);
  } else {
    damping ? gather_kick_measure<false, true>(0.5 * dt)
            : gather_kick_measure<false, false>(0.5 * dt);
  }
  // The platens are not kicked, so their f . v is the same after the pass as before it.
  ledger_.work_in -= 0.5 * dt * (power_old + platen_power_sum());
  clock.mark(times.gather);
  update_ledger(false);
  check_ledger_finite();
  clock.mark(times.ledger);
  if (timing_) times.thread_idle += shares_.idle_seconds() - idle_before;
}

namespace {

// The B-side loads of a particle's contacts, summed in ascending contact order.
template <class Load>
struct BSideSum {
  const std::uint32_t* offset;
  const std::uint32_t* entries;
  const std::uint8_t* touching;
  const Load* b_loads;  // entry 0 is zero
  std::uint32_t n_entries;

  [[gnu::always_inline]] void add(std::int64_t p, Vec3& f, Vec3& t) const {
    constexpr std::uint32_t kAhead = 16;
    for (std::uint32_t e = offset[p]; e < offset[p + 1]; ++e) {
      // Only pairs in contact after this step hold a load; the others read the zero
      // entry 0 (the contact loop writes no load for them). Touching and apart pairs
      // alternate at random, so an index beats a branch here.
      const std::uint32_t c = entries[e];
      // The loads are spread over megabytes in contact order: fetch a few ahead.
      if (e + kAhead < n_entries) {
        const std::uint32_t later = entries[e + kAhead];
        __builtin_prefetch(&b_loads[(1 + later) * touching[later]]);
      }
      const Load& b = b_loads[(1 + c) * touching[c]];
      f += b.force;
      t += b.torque;
    }
  }
};

}  // namespace

void System::gather_loads() {
  const auto n = static_cast<std::int64_t>(particles_.size());
  const BSideSum<BSideLoad> b_side{neighbors_.b_offset().data(), neighbors_.b_contacts().data(),
                                   neighbors_.touching_flags().data(), b_loads_.data(),
                                   neighbors_.b_offset().back()};
  Vec3* const force = particles_.f.data();
  Vec3* const torque = particles_.t.data();
  for (std::int64_t p = 0; p < n; ++p) b_side.add(p, force[p], torque[p]);
}

// What the kicks read and write of the particles, as plain pointers held in registers
// (through Particles' vectors the compiler reloads each address per particle: 20-26 %
// more instructions in the kick loops, callgrind).
struct System::KickArrays {
  Vec3 *x, *v, *w;
  const Vec3 *f, *t;
  const double *r, *m, *inv_m, *inertia, *inv_inertia;
  const std::uint8_t* group;

  KickArrays(Particles& P, const std::vector<std::uint8_t>& g)
      : x(P.x.data()),
        v(P.v.data()),
        w(P.w.data()),
        f(P.f.data()),
        t(P.t.data()),
        r(P.r.data()),
        m(P.m.data()),
        inv_m(P.inv_m.data()),
        inertia(P.inertia.data()),
        inv_inertia(P.inv_inertia.data()),
        group(g.data()) {}
};

template <bool kGravity>
bool System::kick_drift(double half_dt) {
  const double dt = config_.dt;
  const auto n = static_cast<std::int64_t>(particles_.size());
  const Vec3 dv_gravity = half_dt * gravity_;
  if constexpr (kGravity) gravity_work_chunks_.assign(chunk_count(n), 0.0);
  // The Verlet list holds while no particle has moved skin/2 since it was built.
  const auto& x_build = neighbors_.x_at_build();
  const bool listed = x_build.size() == particles_.size();
  const double limit2 = 0.25 * neighbors_.skin() * neighbors_.skin();
  std::atomic<bool> moved_far = !listed;
  const MinImage min_image(box_);
  packed_position_.resize(particles_.size());
  packed_motion_.resize(particles_.size());
  shares_.drift.run(chunk_count(n), n > kParallelMin, [&](std::int64_t first, std::int64_t end) {
    const KickArrays a(particles_, group_);
    PackedPosition* const packed_x = packed_position_.data();
    PackedMotion* const packed_v = packed_motion_.data();
    const Vec3* const x0 = x_build.data();
    const Box box = box_;
    bool moved = false;
    for (std::int64_t ch = first; ch < end; ++ch) {
      double work = 0;  // m g . dx, exact for the constant force over the step
      const std::int64_t stop = std::min(n, (ch + 1) * kParticleChunk);
      for (std::int64_t p = ch * kParticleChunk; p < stop; ++p) {
        if (a.group[p] == 0) {  // platens move as the driver prescribes
          a.v[p] += (half_dt * a.inv_m[p]) * a.f[p];
          if constexpr (kGravity) a.v[p] += dv_gravity;
          a.w[p] += (half_dt * a.inv_inertia[p]) * a.t[p];
        }
        const Vec3 dx = dt * a.v[p];
        if constexpr (kGravity) {
          if (a.group[p] == 0) work += a.m[p] * gravity_.dot(dx);
        }
        a.x[p] += dx;
        box.wrap(a.x[p]);
        if (listed && min_image(a.x[p] - x0[p]).squaredNorm() > limit2) moved = true;
        packed_x[p] = {a.x[p], a.r[p]};
        packed_v[p] = {a.v[p], a.m[p], a.w[p], 0.0};
      }
      if constexpr (kGravity) gravity_work_chunks_[ch] = work;
    }
    if (moved) moved_far.store(true, std::memory_order_relaxed);
  });
  if constexpr (kGravity) {
    for (const double w : gravity_work_chunks_) ledger_.work_gravity += w;
  }
  return moved_far.load();
}

template <bool kGravity, bool kDamping>
void System::gather_kick_measure(double half_dt) {
  const auto n = static_cast<std::int64_t>(particles_.size());
  const Vec3 dv_gravity = half_dt * gravity_;
  const double alpha = local_damping_;
  kinetic_chunks_.assign(chunk_count(n), {0.0, 0.0});
  std::atomic<bool> bad = false;
  shares_.gather.run(chunk_count(n), n > kParallelMin, [&](std::int64_t first, std::int64_t end) {
    const KickArrays a(particles_, group_);
    Vec3* const force = particles_.f.data();
    Vec3* const torque = particles_.t.data();
    const BSideSum<BSideLoad> b_side{neighbors_.b_offset().data(), neighbors_.b_contacts().data(),
                                     neighbors_.touching_flags().data(), b_loads_.data(),
                                     neighbors_.b_offset().back()};
    bool finite = true;
    for (std::int64_t ch = first; ch < end; ++ch) {
      double et = 0, er = 0;
      const std::int64_t stop = std::min(n, (ch + 1) * kParticleChunk);
      for (std::int64_t p = ch * kParticleChunk; p < stop; ++p) {
        Vec3 f = force[p], t = torque[p];
        b_side.add(p, f, t);
        if (a.group[p] == 0) {
          // Cundall's local damping: each component against its velocity component.
          if constexpr (kDamping) {
            for (int k = 0; k < 3; ++k) {
              if (a.v[p][k] != 0) f[k] -= std::copysign(alpha * std::abs(f[k]), a.v[p][k]);
              if (a.w[p][k] != 0) t[k] -= std::copysign(alpha * std::abs(t[k]), a.w[p][k]);
            }
          }
          a.v[p] += (half_dt * a.inv_m[p]) * f;
          if constexpr (kGravity) a.v[p] += dv_gravity;
          a.w[p] += (half_dt * a.inv_inertia[p]) * t;
          et += a.m[p] * a.v[p].squaredNorm();  // platens are boundary, not system
          er += a.inertia[p] * a.w[p].squaredNorm();
        }
        force[p] = f;
        torque[p] = t;
        if (!std::isfinite(a.x[p].sum() + a.v[p].sum() + a.w[p].sum())) finite = false;
      }
      kinetic_chunks_[ch] = {0.5 * et, 0.5 * er};
    }
    if (!finite) bad.store(true, std::memory_order_relaxed);
  });
  if (bad.load()) report_non_finite();
}

void System::measure_kinetic() {
  const auto& P = particles_;
  const auto n = static_cast<std::int64_t>(P.size());
  kinetic_chunks_.assign(chunk_count(n), {0.0, 0.0});
  for (std::int64_t ch = 0; ch < chunk_count(n); ++ch) {
    double et = 0, er = 0;
    for (std::int64_t p = ch * kParticleChunk; p < std::min(n, (ch + 1) * kParticleChunk); ++p) {
      if (group_[p] != 0) continue;
      et += P.m[p] * P.v[p].squaredNorm();
      er += P.inertia[p] * P.w[p].squaredNorm();
    }
    kinetic_chunks_[ch] = {0.5 * et, 0.5 * er};
  }
}

void System::update_ledger(bool initial) {
  ModeEnergies work, stored;
  double damped_n = 0, damped_t = 0, loading_n = 0, limit_t = 0;
  for (const auto& s : chunks_) {
    work += s.work;
    stored += s.stored;
    damped_n += s.damped_normal;
    damped_t += s.damped_tangential;
    loading_n += s.normal_loading_work;
    limit_t += s.tangential_limit_work;
  }
  // Kinetic energy, reduced over fixed particle chunks (summed where it was measured).
  ledger_.kinetic_translational = 0;
  ledger_.kinetic_rotational = 0;
  for (const auto& [trans, rot] : kinetic_chunks_) {
    ledger_.kinetic_translational += trans;
    ledger_.kinetic_rotational += rot;
  }
  ledger_.stored = stored;
  if (initial) {
    ledger_.stored_initial = stored;
    ledger_.kinetic_initial = ledger_.kinetic();
  } else {
    ledger_.contact_work += work;
    ledger_.damped_normal += damped_n;
    ledger_.damped_tangential += damped_t;
    ledger_.normal_loading_work += loading_n;
    ledger_.tangential_limit_work += limit_t;
  }
  ledger_.track_extremes();
}

void System::report_non_finite() const {
  const auto& P = particles_;
  const auto n = static_cast<std::int64_t>(P.size());
  for (std::int64_t p = 0; p < n; ++p) {
    const char* what = !std::isfinite(P.f[p].sum())   ? "non-finite force"
                       : !std::isfinite(P.t[p].sum()) ? "non-finite torque"
                       : !std::isfinite(P.v[p].sum()) ? "non-finite velocity"
                       : !std::isfinite(P.w[p].sum()) ? "non-finite angular velocity"
                       : !std::isfinite(P.x[p].sum()) ? "non-finite position"
                                                      : nullptr;
    if (what == nullptr) continue;
    std::ostringstream msg;
    msg << "step " << step_ << ": particle " << p << " has a " << what
        << " (the integration went unstable: dt too large or a contact produced NaN)";
    throw NumericalFailure(msg.str());
  }
  throw NumericalFailure("step " + std::to_string(step_) + ": a non-finite value (unlocated)");
}

void System::check_ledger_finite() const {
  if (ledger_.finite()) return;
  const auto& P = particles_;
  std::size_t fastest = 0;
  double largest = -1;  // sqrt(2 x kinetic energy), finite where the energy is not
  for (std::size_t p = 0; p < P.size(); ++p) {
    const double root = std::hypot(std::sqrt(P.m[p]) * P.v[p].stableNorm(),
                                   std::sqrt(P.inertia[p]) * P.w[p].stableNorm());
    if (!(root <= largest)) fastest = p, largest = root;
  }
  std::ostringstream msg;
  msg << "step " << step_ << ": the energy ledger overflowed (kinetic " << ledger_.kinetic()
      << " J, boundary work " << ledger_.work_in << " J, gravity work " << ledger_.work_gravity
      << " J); particle " << fastest << " moves at " << P.v[fastest].stableNorm()
      << " m/s and spins at " << P.w[fastest].stableNorm()
      << " rad/s, beyond what double precision can square";
  throw NumericalFailure(msg.str());
}

std::vector<std::pair<int, int>> System::touching_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (const auto& c : neighbors_.contacts()) {
    if (c.state.touching) out.emplace_back(c.i, c.j);
  }
  return out;
}

System::ContactGeometry System::geometry(const Contact& k) const {
  const auto& P = particles_;
  ContactGeometry g;
  g.d = box_.min_image(P.x[k.i] - P.x[k.j]);
  const double dist = g.d.norm();
  g.n = g.d / dist;
  g.delta = P.r[k.i] + P.r[k.j] - dist;
  return g;
}

Eigen::Matrix3d System::contact_virial() const {
  if (virial_in_chunks_) {
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    for (const auto& s : chunks_) sum += s.virial;
    return sum;
  }
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const Contact& k : neighbors_.contacts()) {
    if (!k.state.touching) continue;
    const ContactGeometry g = geometry(k);
    sum += g.d * k.state.force_on_a(g.n).transpose();
  }
  return sum;
}

std::vector<Eigen::Matrix3d> System::particle_stresses() const {
  std::vector<Eigen::Matrix3d> sigma(particles_.size(), Eigen::Matrix3d::Zero());
  const auto& P = particles_;
  for (const Contact& k : neighbors_.contacts()) {
    if (!k.state.touching) continue;
    const ContactGeometry g = geometry(k);
    const Vec3 f = k.state.force_on_a(g.n);
    sigma[k.i] += (-(P.r[k.i] - 0.5 * g.delta) * g.n) * f.transpose();
    sigma[k.j] += ((P.r[k.j] - 0.5 * g.delta) * g.n) * (-f).transpose();
  }
  for (std::size_t p = 0; p < P.size(); ++p) sigma[p] /= 4.0 / 3.0 * M_PI * std::pow(P.r[p], 3);
  return sigma;
}

ContactCounts System::contact_counts() const {
  ContactCounts out;
  double force_sum = 0;
  for (const Contact& k : neighbors_.contacts()) {
    if (!k.state.touching) continue;
    const bool both_free = group_[k.i] == 0 && group_[k.j] == 0;
    (both_free ? out.free_free : out.free_platen) += 1;
    out.sliding += k.state.sliding ? 1 : 0;
    force_sum += k.state.force_on_a(geometry(k).n).norm();
  }
  const std::size_t total = out.free_free + out.free_platen;
  out.mean_force = total > 0 ? force_sum / static_cast<double>(total) : 0.0;
  return out;
}

std::size_t System::group_contact_count(Group g) const {
  const auto id = static_cast<std::uint8_t>(g);
  std::size_t count = 0;
  for (const auto& k : neighbors_.contacts())
    count += (k.state.touching && (group_[k.i] == id || group_[k.j] == id)) ? 1 : 0;
  return count;
}

double System::mean_free_net_force() const {
  double sum = 0;
  for (const std::uint32_t p : members_[0]) sum += particles_.f[p].norm();
  return members_[0].empty() ? 0.0 : sum / static_cast<double>(members_[0].size());
}

std::size_t System::touching_count() const {
  std::size_t count = 0;
  for (const auto& c : neighbors_.contacts()) count += c.state.touching ? 1 : 0;
  return count;
}

}  // namespace gransweep
