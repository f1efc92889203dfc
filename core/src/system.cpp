#include "gransweep/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "gransweep/contact_law.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/parallel.hpp"

namespace gransweep {
namespace {

constexpr std::size_t kContactChunk = 512;
constexpr std::size_t kParticleChunk = 1024;

}  // namespace

System::System(const Box& box, Particles particles, const ContactParams& contact,
               const SystemConfig& config)
    : box_(box),
      particles_(std::move(particles)),
      contact_(contact),
      config_(config),
      neighbors_(config.skin_length) {
  for (auto& x : particles_.x) box_.wrap(x);
  // Dispatch once to the instantiation holding exactly the effects this scene uses.
  const bool r = contact_.rolling_acts(), t = contact_.twisting_acts(), d = contact_.damping_acts();
  using K = void (System::*)(double);
  const K table[2][2][2] = {{{&System::compute_contacts<Effects<false, false, false>>,
                              &System::compute_contacts<Effects<false, false, true>>},
                             {&System::compute_contacts<Effects<false, true, false>>,
                              &System::compute_contacts<Effects<false, true, true>>}},
                            {{&System::compute_contacts<Effects<true, false, false>>,
                              &System::compute_contacts<Effects<true, false, true>>},
                             {&System::compute_contacts<Effects<true, true, false>>,
                              &System::compute_contacts<Effects<true, true, true>>}}};
  contact_kernel_ = table[r][t][d];

  neighbors_.rebuild(box_, particles_);
  // Loads at t = 0: springs do not advance (zero increment), and the energy of contacts
  // that already overlap is the initial stored energy, not work.
  evaluate_contacts(0.0);
  gather_loads();
  update_ledger(true);
}

void System::step() {
  const double dt = config_.dt;
  kick(0.5 * dt);
  drift();
  ++step_;
  if (neighbors_.needs_rebuild(box_, particles_)) {
    if (neighbors_.rebuild(box_, particles_) != 0) {
      std::ostringstream msg;
      msg << "step " << step_ << ": a loaded contact left the neighbour list (skin "
          << neighbors_.skin() << " m too small for this motion)";
      throw NumericalFailure(msg.str());
    }
  }
  evaluate_contacts(dt);
  gather_loads();
  kick(0.5 * dt);
  check_finite();
  update_ledger(false);
}

void System::evaluate_contacts(double spring_dt) {
  (this->*contact_kernel_)(spring_dt);
}

template <class Fx>
void System::compute_contacts(double spring_dt) {
  auto& contacts = neighbors_.contacts();
  const std::size_t n_contacts = contacts.size();
  results_.resize(n_contacts);
  const std::size_t n_chunks = (n_contacts + kContactChunk - 1) / kContactChunk;
  chunks_.assign(n_chunks, ChunkSums{});
  const auto& P = particles_;

#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t ch = 0; ch < static_cast<std::int64_t>(n_chunks); ++ch) {
    ChunkSums sums;
    const std::size_t end = std::min(n_contacts, (ch + 1) * kContactChunk);
    for (std::size_t c = ch * kContactChunk; c < end; ++c) {
      Contact& k = contacts[c];
      ContactResult& out = results_[c];
      const int i = k.i, j = k.j;
      const Vec3 d = box_.min_image(P.x[i] - P.x[j]);
      const double dist2 = d.squaredNorm();
      const double sum_r = P.r[i] + P.r[j];
      if (dist2 >= sum_r * sum_r && !k.state.touching) {
        out.force_a.setZero();
        out.torque_a.setZero();
        out.torque_b.setZero();
        continue;
      }
      if (dist2 == 0.0) {  // no normal can be defined: report as an unbounded overlap
        if (sums.worst_contact < 0) {
          sums.worst_contact = static_cast<std::int64_t>(c);
          sums.worst_ratio = std::numeric_limits<double>::infinity();
        }
        continue;
      }
      const double dist = std::sqrt(dist2);
      PairInput in{d / dist, sum_r - dist, P.r[i], P.r[j], P.m[i] * P.m[j] / (P.m[i] + P.m[j]),
                   P.v[i],   P.v[j],       P.w[i], P.w[j]};
      evaluate_contact<Fx>(contact_, in, spring_dt, k.state, out);
      sums.work += out.work;
      sums.stored += out.stored;
      sums.damped_normal += out.damped_normal;
      sums.damped_tangential += out.damped_tangential;
      const double ratio = in.delta / std::min(P.r[i], P.r[j]);
      if (ratio > config_.max_overlap && sums.worst_contact < 0) {
        sums.worst_contact = static_cast<std::int64_t>(c);
        sums.worst_ratio = ratio;
      }
    }
    chunks_[ch] = sums;
  }

  for (const auto& s : chunks_) {
    if (s.worst_contact < 0) continue;
    const Contact& k = contacts[s.worst_contact];
    std::ostringstream msg;
    msg << "step " << step_ << ": particles " << k.i << " and " << k.j << " overlap by "
        << s.worst_ratio
        << " of the smaller radius, beyond numerics.max_overlap = " << config_.max_overlap
        << " (an impact too violent for the contact stiffness, or dt too large)";
    throw NumericalFailure(msg.str());
  }
}

void System::gather_loads() {
  const auto& offset = neighbors_.incidence_offset();
  const auto& entries = neighbors_.incidence();
  const auto n = static_cast<std::int64_t>(particles_.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::int64_t p = 0; p < n; ++p) {
    Vec3 f = Vec3::Zero(), t = Vec3::Zero();
    for (std::uint32_t e = offset[p]; e < offset[p + 1]; ++e) {
      const ContactResult& r = results_[entries[e] >> 1];
      if ((entries[e] & 1u) == 0) {
        f += r.force_a;
        t += r.torque_a;
      } else {
        f -= r.force_a;
        t += r.torque_b;
      }
    }
    particles_.f[p] = f;
    particles_.t[p] = t;
  }
}

void System::kick(double half_dt) {
  auto& P = particles_;
  const auto n = static_cast<std::int64_t>(P.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::int64_t p = 0; p < n; ++p) {
    P.v[p] += (half_dt * P.inv_m[p]) * P.f[p];
    P.w[p] += (half_dt * P.inv_inertia[p]) * P.t[p];
  }
}

void System::drift() {
  auto& P = particles_;
  const double dt = config_.dt;
  const auto n = static_cast<std::int64_t>(P.size());
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::int64_t p = 0; p < n; ++p) {
    P.x[p] += dt * P.v[p];
    box_.wrap(P.x[p]);
  }
}

void System::update_ledger(bool initial) {
  ModeEnergies work, stored;
  double damped_n = 0, damped_t = 0;
  for (const auto& s : chunks_) {
    work += s.work;
    stored += s.stored;
    damped_n += s.damped_normal;
    damped_t += s.damped_tangential;
  }
  // Kinetic energy, reduced over fixed particle chunks.
  const auto& P = particles_;
  const std::size_t n = P.size();
  const std::size_t n_chunks = (n + kParticleChunk - 1) / kParticleChunk;
  std::vector<double> trans(n_chunks, 0.0), rot(n_chunks, 0.0);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::int64_t ch = 0; ch < static_cast<std::int64_t>(n_chunks); ++ch) {
    double et = 0, er = 0;
    const std::size_t end = std::min(n, (ch + 1) * kParticleChunk);
    for (std::size_t p = ch * kParticleChunk; p < end; ++p) {
      et += P.m[p] * P.v[p].squaredNorm();
      er += P.inertia[p] * P.w[p].squaredNorm();
    }
    trans[ch] = 0.5 * et;
    rot[ch] = 0.5 * er;
  }
  ledger_.kinetic_translational = 0;
  ledger_.kinetic_rotational = 0;
  for (std::size_t ch = 0; ch < n_chunks; ++ch) {
    ledger_.kinetic_translational += trans[ch];
    ledger_.kinetic_rotational += rot[ch];
  }
  ledger_.stored = stored;
  if (initial) {
    ledger_.stored_initial = stored;
    ledger_.kinetic_initial = ledger_.kinetic();
  } else {
    ledger_.contact_work += work;
    ledger_.damped_normal += damped_n;
    ledger_.damped_tangential += damped_t;
  }
  ledger_.track_extremes();
}

void System::check_finite() const {
  const auto& P = particles_;
  const auto n = static_cast<std::int64_t>(P.size());
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad) if (n > kParallelMin)
  for (std::int64_t p = 0; p < n; ++p) {
    if (!std::isfinite(P.x[p].sum() + P.v[p].sum() + P.w[p].sum())) bad = true;
  }
  if (!bad) return;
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
}

std::vector<std::pair<int, int>> System::touching_pairs() const {
  std::vector<std::pair<int, int>> out;
  for (const auto& c : neighbors_.contacts()) {
    if (c.state.touching) out.emplace_back(c.i, c.j);
  }
  return out;
}

std::size_t System::touching_count() const {
  std::size_t count = 0;
  for (const auto& c : neighbors_.contacts()) count += c.state.touching ? 1 : 0;
  return count;
}

}  // namespace gransweep
