// The contact loop of System: every listed pair through the contact law, once per step.
// Included by one generated file per compiled composition of contact models
// (core/CMakeLists.txt, GRANSWEEP_CONTACT_MODELS), which instantiates System::kernels_of.
//
// Per chunk of particle rows it runs in two stages. The geometry stage walks the pair
// list kLanes pairs at a time, finds the pairs that touch or did touch (the rest only
// get a distance test) and queues them; its short loop body lets the processor overlap
// the loads of many partner particles. The law stage then evaluates the queue kLanes
// pairs at a time in SIMD lanes (contact_law<Fx, DoubleLanes>), writes the states and
// B-side loads back, and sums the A-side loads per row in list order. Queue and packs
// depend only on the chunk, so the results are the same for any thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <limits>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <utility>

#include "gransweep/contact_law.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/lane_transpose.hpp"
#include "gransweep/parallel.hpp"
#include "gransweep/system.hpp"

namespace gransweep {
namespace {

using Lanes = DoubleLanes;
using LaneMask = Lanes::mask_type;

// Pairs of one row chunk that touch or did touch, in list order. Past `size`, entries up
// to the next multiple of kLanes repeat the last one, so packs load whole registers.
struct PairQueue {
  static constexpr int kCapacity = 64;
  static_assert(kCapacity % kLanes == 0);
  int size = 0;
  std::array<std::uint32_t, kCapacity> contact, a, b;
  alignas(64) std::array<double, kCapacity> dx, dy, dz, dist2;
  // What the row sums need back from the law.
  alignas(64) std::array<double, kCapacity> fx, fy, fz, tx, ty, tz, delta;

  bool full() const { return size == kCapacity; }
  // Writes a pair at the end without taking it in (size stays): see the geometry stage.
  void write(std::uint32_t c, std::uint32_t i, std::uint32_t j, double x, double y, double z,
             double d2) {
    contact[size] = c, a[size] = i, b[size] = j;
    dx[size] = x, dy[size] = y, dz[size] = z, dist2[size] = d2;
  }
  int padded_size() {
    const int padded = (size + kLanes - 1) / kLanes * kLanes;
    for (int e = size; e < padded; ++e) {
      contact[e] = contact[size - 1], a[e] = a[size - 1], b[e] = b[size - 1];
      dx[e] = dx[size - 1], dy[e] = dy[size - 1], dz[e] = dz[size - 1];
      dist2[e] = dist2[size - 1];
    }
    return padded;
  }
};

[[gnu::always_inline]] inline Lanes load(const std::array<double, PairQueue::kCapacity>& from,
                                         int at) {
  return Lanes(from.data() + at, stdx::element_aligned);
}
[[gnu::always_inline]] inline void store(const Lanes& x,
                                         std::array<double, PairQueue::kCapacity>& to, int at) {
  x.copy_to(to.data() + at, stdx::element_aligned);
}

// Energy sums of one chunk, lane by lane; reduced over the lanes in a fixed order.
struct LaneEnergies {
  ModesOf<Lanes> work, stored;
  Lanes damped_normal = 0.0, damped_tangential = 0.0, normal_loading_work = 0.0;
  Lanes tangential_limit_work = 0.0;

  [[gnu::always_inline]] void add(const ResultOf<Lanes>& r, const LaneMask& used) {
    const Lanes zero(0.0);
    for (std::size_t k = 0; k < kModeCount; ++k) work[k] += select(used, r.work[k], zero);
    for (std::size_t k = 0; k < kModeCount; ++k) stored[k] += select(used, r.stored[k], zero);
    damped_normal += select(used, r.damped_normal, zero);
    damped_tangential += select(used, r.damped_tangential, zero);
    normal_loading_work += select(used, r.normal_loading_work, zero);
    tangential_limit_work += select(used, r.tangential_limit_work, zero);
  }
  template <class Sums>
  void reduce_into(Sums& sums) const {
    for (int l = 0; l < kLanes; ++l) {
      ModeEnergies w, st;
      for (std::size_t k = 0; k < kModeCount; ++k) {
        w[k] = work[k][l];
        st[k] = stored[k][l];
      }
      sums.work += w;
      sums.stored += st;
      sums.damped_normal += damped_normal[l];
      sums.damped_tangential += damped_tangential[l];
      sums.normal_loading_work += normal_loading_work[l];
      sums.tangential_limit_work += tangential_limit_work[l];
    }
  }
};

template <class Get>
[[gnu::always_inline]] inline Lanes gather(Get get) {
  return Lanes([&](auto l) [[gnu::always_inline]] { return get(static_cast<int>(l)); });
}
[[gnu::always_inline]] inline Vec3 lane(const V3<Lanes>& v, int l) {
  return {v.x[l], v.y[l], v.z[l]};
}

// Runs of 4 doubles, lane l's starting at record(l), field by field across the lanes.
template <class Record>
[[gnu::always_inline]] inline std::array<Lanes, 4> load_records4(Record record) {
  const double* rows[kLanes];
  for (int l = 0; l < kLanes; ++l) rows[l] = record(l);
  std::array<Lanes, 4> fields;
  load_transposed4(rows, fields);
  return fields;
}

// The history of a contact is one run of kHistoryDoubles doubles (contact_state.hpp): it
// crosses into lanes in blocks of 4 (and a tail of 2 and 1) and back.
// base[l] points to lane l's run; q[f] = {base[0][f], ..., base[kLanes-1][f]}.
[[gnu::always_inline]] inline void transpose_in(const double* const* base,
                                                std::array<Lanes, kHistoryDoubles>& q) {
  constexpr int kFull = kHistoryDoubles / 4 * 4;
  const double* rows[kLanes];
  for (int f = 0; f < kFull; f += 4) {
    for (int l = 0; l < kLanes; ++l) rows[l] = base[l] + f;
    std::array<Lanes, 4> block;
    load_transposed4(rows, block);
    for (int k = 0; k < 4; ++k) q[f + k] = block[k];
  }
  int f = kFull;
  if constexpr (kHistoryDoubles - kFull >= 2) {
    for (int l = 0; l < kLanes; ++l) rows[l] = base[l] + f;
    std::array<Lanes, 2> pair;
    load_transposed2(rows, pair);
    q[f] = pair[0], q[f + 1] = pair[1];
    f += 2;
  }
  if constexpr ((kHistoryDoubles - kFull) % 2 == 1)
    q[f] = gather([&](int l) { return base[l][f]; });
}

[[gnu::always_inline]] inline StateOf<Lanes> gather_states(ContactState* const* st) {
  StateOf<Lanes> s;
  s.touching = gather([&](int l) { return st[l]->touching ? 1.0 : 0.0; }) > Lanes(0.0);
  s.sliding = gather([&](int l) { return st[l]->sliding ? 1.0 : 0.0; }) > Lanes(0.0);
  const double* base[kLanes];
  for (int l = 0; l < kLanes; ++l) base[l] = st[l]->history();
  std::array<Lanes, kHistoryDoubles> q;
  transpose_in(base, q);
  history_from_run(s, q.data());
  return s;
}

// History value I of the run (0 <= I < kHistoryDoubles), read straight from the state:
// the scatter below stores from registers with no run built in memory first (that cost
// 3 % of the law stage's instructions).
constexpr int kHistoryWidths[] = {
#define GRANSWEEP_WIDTH_OF(kind, name) kHistoryWidth_##kind,
    GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_WIDTH_OF)
#undef GRANSWEEP_WIDTH_OF
};
constexpr std::pair<int, int> field_and_component(int i) {
  int field = 0;
  while (i >= kHistoryWidths[field]) i -= kHistoryWidths[field++];
  return {field, i};
}
[[gnu::always_inline]] inline auto history_fields(const StateOf<Lanes>& s) {
#define GRANSWEEP_TIE(kind, name) std::tie(s.name),
  return std::tuple_cat(GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_TIE) std::tuple<>());
#undef GRANSWEEP_TIE
}
template <int I>
[[gnu::always_inline]] inline const Lanes& history_value(const StateOf<Lanes>& s) {
  constexpr auto at = field_and_component(I);
  const auto& field = std::get<at.first>(history_fields(s));
  if constexpr (std::is_same_v<std::decay_t<decltype(field)>, Lanes>) {
    return field;
  } else {
    return at.second == 0 ? field.x : (at.second == 1 ? field.y : field.z);
  }
}

// The inverse of gather_states for the first `used` lanes.
[[gnu::always_inline]] inline void scatter_states(const StateOf<Lanes>& s, ContactState* const* st,
                                                  int used) {
  for (int l = 0; l < used; ++l) {
    st[l]->touching = s.touching[l];
    st[l]->sliding = s.sliding[l];
  }
  constexpr int kFull = kHistoryDoubles / 4 * 4;
  double* base[kLanes];
  for (int l = 0; l < kLanes; ++l) base[l] = st[l]->history();
  [&]<int... B>(std::integer_sequence<int, B...>) {
    double* rows[kLanes];
    const auto block = [&]<int F>(std::integral_constant<int, F>) {
      for (int l = 0; l < kLanes; ++l) rows[l] = base[l] + F;
      store_transposed4({history_value<F>(s), history_value<F + 1>(s), history_value<F + 2>(s),
                         history_value<F + 3>(s)},
                        rows, used);
    };
    (block(std::integral_constant<int, 4 * B>{}), ...);
  }
  (std::make_integer_sequence<int, kFull / 4>{});
  if constexpr (kHistoryDoubles - kFull >= 2) {
    double* rows[kLanes];
    for (int l = 0; l < kLanes; ++l) rows[l] = base[l] + kFull;
    store_transposed2({history_value<kFull>(s), history_value<kFull + 1>(s)}, rows, used);
  }
  if constexpr ((kHistoryDoubles - kFull) % 2 == 1) {
    constexpr int kLast = kHistoryDoubles - 1;
    for (int l = 0; l < used; ++l) base[l][kLast] = history_value<kLast>(s)[l];
  }
}

}  // namespace

template <class Fx, bool kVirial>
void System::compute_contacts(double spring_dt) {
  auto& contacts = neighbors_.contacts();
  const auto& row = neighbors_.row_offset();
  const auto n = static_cast<std::int64_t>(particles_.size());
  resize_per_pair(b_loads_, 1 + contacts.size());
  b_loads_[0] = {Vec3::Zero(), Vec3::Zero()};
  const std::int64_t n_chunks = chunk_count(n);
  chunks_.assign(n_chunks, ChunkSums{});
  virial_in_chunks_ = kVirial;
  auto& P = particles_;
  // What the loop reads of a particle, in two packed arrays: the distance tests of all
  // listed pairs read only positions and radii (32 of 88 bytes, which stay in
  // cache); the law reads the motion of the pairs that touch.
  // In a step, kick_drift has written them already.
  if (!packed_current_) {
    packed_position_.resize(particles_.size());
    packed_motion_.resize(particles_.size());
    shares_.pack.run(n_chunks, n > kParallelMin, [&](std::int64_t first, std::int64_t end) {
      for (std::int64_t p = first * kParticleChunk; p < std::min(n, end * kParticleChunk); ++p) {
        packed_position_[p] = {P.x[p], P.r[p]};
        packed_motion_[p] = {P.v[p], P.m[p], P.w[p], 0.0};
      }
    });
  }
  packed_current_ = false;
  const PackedPosition* X = packed_position_.data();
  const PackedMotion* V = packed_motion_.data();
  const std::uint32_t* partner = neighbors_.partners().data();
  const std::uint32_t* owner = neighbors_.owners().data();
  std::uint8_t* touching = neighbors_.touching_flags().data();
  const LawOf<typename Fx::Model> law(contact_);  // a local copy: stores cannot alias it
  const MinImage min_image(box_);
  const double max_overlap = config_.max_overlap;
  Contact* const list = contacts.data();
  BSideLoad* const b_loads = b_loads_.data() + 1;  // indexed by contact

  // Rows of particles A in fixed chunks: A's loads are summed here in list order, B's
  // are left in b_loads_ for gather_loads. No two threads write the same particle.
  const bool parallel = contacts.size() > 4 * kParallelMin;
  shares_.contacts.run(n_chunks, parallel, [&](std::int64_t first_chunk, std::int64_t end_chunk) {
    for (std::int64_t ch = first_chunk; ch < end_chunk; ++ch) {
      ChunkSums sums;
      LaneEnergies energies;
      PairQueue queue;
      const auto note_worst = [&](std::uint32_t c, double ratio) {
        if (sums.worst_contact < 0 || c < sums.worst_contact) {
          sums.worst_contact = c;
          sums.worst_ratio = ratio;
        }
      };

      // The law stage: the queued pairs in packs of kLanes, then the A-side row sums.
      const auto evaluate_queue = [&] {
        if (queue.size == 0) return;
        const int padded = queue.padded_size();
        for (int e0 = 0; e0 < padded; e0 += kLanes) {
          ContactState* st[kLanes];
          const PackedMotion* pa[kLanes];
          const PackedMotion* pb[kLanes];
          for (int l = 0; l < kLanes; ++l) {
            st[l] = &list[queue.contact[e0 + l]].state;
            pa[l] = V + queue.a[e0 + l];
            pb[l] = V + queue.b[e0 + l];
          }
          const Lanes dist2 = load(queue.dist2, e0);
          const Lanes inv_dist = Lanes(1.0) / lane_sqrt(dist2);
          PairOf<Lanes> in;
          in.n = {load(queue.dx, e0) * inv_dist, load(queue.dy, e0) * inv_dist,
                  load(queue.dz, e0) * inv_dist};
          in.ra = gather([&](int l) { return X[queue.a[e0 + l]].r; });
          in.rb = gather([&](int l) { return X[queue.b[e0 + l]].r; });
          in.delta = (in.ra + in.rb) - dist2 * inv_dist;
          in.inv_dist = inv_dist;
          // Each particle's motion is two runs of 4 doubles: {v, m} and {w, unused}.
          const auto v_m_a = load_records4([&](int l) { return pa[l]->v.data(); });
          const auto v_m_b = load_records4([&](int l) { return pb[l]->v.data(); });
          const auto w_a = load_records4([&](int l) { return pa[l]->w.data(); });
          const auto w_b = load_records4([&](int l) { return pb[l]->w.data(); });
          in.va = {v_m_a[0], v_m_a[1], v_m_a[2]};
          in.vb = {v_m_b[0], v_m_b[1], v_m_b[2]};
          in.wa = {w_a[0], w_a[1], w_a[2]};
          in.wb = {w_b[0], w_b[1], w_b[2]};
          const Lanes& ma = v_m_a[3];
          const Lanes& mb = v_m_b[3];
          if constexpr (Fx::damping) {
            in.mstar = ma * mb / (ma + mb);
          } else {
            in.mstar = Lanes(0.0);
          }

          StateOf<Lanes> s = gather_states(st);
          ResultOf<Lanes> out;
          contact_law<Fx>(law, in, spring_dt, s, out);

          const int used = std::min(kLanes, queue.size - e0);
          scatter_states(s, st, used);
          for (int l = 0; l < used; ++l) {
            touching[queue.contact[e0 + l]] = s.touching[l] ? 1 : 0;
            b_loads[queue.contact[e0 + l]] = {-lane(out.force_a, l), lane(out.torque_b, l)};
          }
          store(out.force_a.x, queue.fx, e0);
          store(out.force_a.y, queue.fy, e0);
          store(out.force_a.z, queue.fz, e0);
          store(out.torque_a.x, queue.tx, e0);
          store(out.torque_a.y, queue.ty, e0);
          store(out.torque_a.z, queue.tz, e0);
          store(in.delta, queue.delta, e0);
          if constexpr (Fx::ledger) {
            const LaneMask in_use = Lanes([](auto l) { return static_cast<double>(l); }) <
                                    Lanes(static_cast<double>(used));
            energies.add(out, in_use);
          }
        }
        for (int e = 0; e < queue.size; ++e) {
          const std::uint32_t i = queue.a[e];
          const Vec3 f(queue.fx[e], queue.fy[e], queue.fz[e]);
          P.f[i] += f;
          P.t[i] += Vec3(queue.tx[e], queue.ty[e], queue.tz[e]);
          if constexpr (kVirial)
            sums.virial += Vec3(queue.dx[e], queue.dy[e], queue.dz[e]) * f.transpose();
          const double r_small = std::min(X[i].r, X[queue.b[e]].r);
          if (queue.delta[e] > max_overlap * r_small)
            note_worst(queue.contact[e], queue.delta[e] / r_small);
        }
        queue.size = 0;
      };

      // The geometry stage: the chunk's listed pairs, kLanes at a time through the
      // distance test, then one by one into the queue.
      const std::int64_t begin = ch * kParticleChunk,
                         end = std::min<std::int64_t>(n, begin + kParticleChunk);
      for (std::int64_t i = begin; i < end; ++i) {
        P.f[i].setZero();
        P.t[i].setZero();
      }
      const std::uint32_t c_end = row[end];
      for (std::uint32_t c0 = row[begin]; c0 < c_end; c0 += kLanes) {
        // Past the chunk's last pair the lanes repeat it; they are not queued.
        const auto clamped = [&](int l) { return std::min<std::uint32_t>(c0 + l, c_end - 1); };
        const auto xa = load_records4([&](int l) { return X[owner[clamped(l)]].x.data(); });
        const auto xb = load_records4([&](int l) { return X[partner[clamped(l)]].x.data(); });
        alignas(64) double d[3][kLanes], dist2[kLanes], reach2[kLanes];
        Lanes d2(0.0);
        for (int k = 0; k < 3; ++k) {
          const Lanes dk = min_image.along(k, xa[k] - xb[k]);
          d2 += dk * dk;
          dk.copy_to(d[k], stdx::vector_aligned);
        }
        const Lanes sum_r = xa[3] + xb[3];
        d2.copy_to(dist2, stdx::vector_aligned);
        (sum_r * sum_r).copy_to(reach2, stdx::vector_aligned);
        const int valid = static_cast<int>(std::min<std::uint32_t>(kLanes, c_end - c0));
        for (int l = 0; l < valid; ++l) {
          const std::uint32_t c = c0 + l;
          if (dist2[l] == 0.0) [[unlikely]] {  // no normal can be defined: an unbounded overlap
            note_worst(c, std::numeric_limits<double>::infinity());
            continue;
          }
          // Touching and apart pairs alternate at random along a row, so the queue is
          // appended to without a branch: every pair is written at the end, and only the
          // ones that touch or did touch advance it. Apart pairs write no load at all
          // (gather_loads reads the zero entry for them).
          const std::uint32_t queued =
              static_cast<std::uint32_t>(dist2[l] < reach2[l]) | touching[c];
          const std::uint32_t j = partner[c];
          queue.write(c, owner[c], j, d[0][l], d[1][l], d[2][l], dist2[l]);
          queue.size += static_cast<int>(queued);
          // The law stage reads the whole record and B's motion a few dozen pairs later.
          // (Apart pairs prefetch record 0 and particle 0, which stay in cache: no branch.)
          const char* record = reinterpret_cast<const char*>(list + c * queued);
          __builtin_prefetch(record);
          __builtin_prefetch(record + 64);
          __builtin_prefetch(V + j * queued);
          if (queue.full()) evaluate_queue();
        }
      }
      evaluate_queue();
      if constexpr (Fx::ledger) energies.reduce_into(sums);
      chunks_[ch] = sums;
    }
  });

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

// The kernels of one composition, indexed by the effect bits of select_kernel: 16
// rolling, 8 twisting, 4 damping, 2 ledger, 1 virial. A one-spring moment model has
// rolling and twisting together, so its twisting bit picks the same kernel.
template <class Model>
System::KernelTable System::kernels_of() {
  return []<std::size_t... I>(std::index_sequence<I...>) {
    constexpr bool one_spring = Model::Twisting::one_spring;
    return KernelTable{&System::compute_contacts<
        Effects<((I >> 4) & 1) != 0, one_spring ? ((I >> 4) & 1) != 0 : ((I >> 3) & 1) != 0,
                ((I >> 2) & 1) != 0, ((I >> 1) & 1) != 0, Model>,
        (I & 1) != 0>...};
  }
  (std::make_index_sequence<kKernelVariants>{});
}

}  // namespace gransweep
