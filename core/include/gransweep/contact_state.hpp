// History of one contact (the part of the pair that must survive neighbour rebuilds).
#pragma once

#include <cstddef>

#include "gransweep/energy_modes.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// The history of a contact after its two flags, in memory order: X(kind, name), kind
// scalar (one double) or vector (three). Written once: ContactState and the lane state
// StateOf<T> (contact_law.hpp) take their members from it, the contact loop moves it
// through SIMD lanes as one run of kHistoryDoubles doubles (no hand-kept offsets: the
// run is checked below), and checkpoints write one dataset per entry, by its name.
// Who reads what: the law core delta_prev and fn_prev (ledger, opening, Mindlin's
// rescaling), walton_braun delta_max, the dampers fdn_prev and fdt, the tangential models
// ft, the rolling and twisting models mr and mtw.
#define GRANSWEEP_CONTACT_HISTORY(X)                                        \
  X(scalar, delta_max)  /* largest overlap of this contact (m) */           \
  X(scalar, delta_prev) /* overlap at the previous step (m) */              \
  X(scalar, fn_prev)    /* spring normal force at the previous step (N) */  \
  X(scalar, fdn_prev)   /* normal damping force at the previous step (N) */ \
  X(scalar, mtw)        /* twisting spring moment on A about n (N m) */     \
  X(vector, ft)         /* tangential spring force on A (N) */              \
  X(vector, mr)         /* rolling spring moment on A (N m) */              \
  X(vector, fdt)        /* tangential damping force on A at the previous step (N) */

constexpr int kHistoryWidth_scalar = 1, kHistoryWidth_vector = 3;

#define GRANSWEEP_HISTORY_WIDTH(kind, name) +kHistoryWidth_##kind
inline constexpr int kHistoryDoubles = 0 GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_HISTORY_WIDTH);
#undef GRANSWEEP_HISTORY_WIDTH

// The flags come first: a pair that is listed but apart is decided on the first cache
// line of its Contact.
struct ContactState {
  bool touching = false;
  bool sliding = false;  // at the Coulomb limit at the last evaluation (derived, for counts)
#define GRANSWEEP_HISTORY_scalar(name) double name = 0;
#define GRANSWEEP_HISTORY_vector(name) Vec3 name = Vec3::Zero();
#define GRANSWEEP_HISTORY_MEMBER(kind, name) GRANSWEEP_HISTORY_##kind(name)
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_HISTORY_MEMBER)
#undef GRANSWEEP_HISTORY_MEMBER
#undef GRANSWEEP_HISTORY_vector
#undef GRANSWEEP_HISTORY_scalar

  // The history as one run of kHistoryDoubles doubles (checked below).
  double* history();
  const double* history() const;

  // The contact force on A at the last evaluation, along the unit normal n it used.
  Vec3 force_on_a(const Vec3& n) const {
    return (fn_prev + fdn_prev) * n + (ft + fdt);
  }
};

// Where the run starts, and that every entry follows the one before it with no gap.
#define GRANSWEEP_HISTORY_FIRST(kind, name) offsetof(ContactState, name),
inline constexpr std::size_t kHistoryOffsets[] = {
    GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_HISTORY_FIRST)};
#undef GRANSWEEP_HISTORY_FIRST
inline double* ContactState::history() {
  return reinterpret_cast<double*>(reinterpret_cast<char*>(this) + kHistoryOffsets[0]);
}
inline const double* ContactState::history() const {
  return reinterpret_cast<const double*>(reinterpret_cast<const char*>(this) + kHistoryOffsets[0]);
}
constexpr bool history_is_one_run() {
  std::size_t expected = kHistoryOffsets[0], k = 0;
  bool ok = sizeof(Vec3) == 3 * sizeof(double);
#define GRANSWEEP_HISTORY_CHECK(kind, name)    \
  ok = ok && kHistoryOffsets[k++] == expected; \
  expected += sizeof(double) * kHistoryWidth_##kind;
  GRANSWEEP_CONTACT_HISTORY(GRANSWEEP_HISTORY_CHECK)
#undef GRANSWEEP_HISTORY_CHECK
  return ok && expected <= sizeof(ContactState);
}
static_assert(history_is_one_run(), "ContactState's history must be one run of doubles");

// What one contact evaluation hands back: loads on both particles and the energy
// increments of this step, from the same lines that computed the forces. It lives in
// registers for the length of one evaluation; nothing of it is stored per contact.
struct ContactResult {
  Vec3 force_a = Vec3::Zero();   // force on A; B receives -force_a
  Vec3 torque_a = Vec3::Zero();  // torque on A about its centre
  Vec3 torque_b = Vec3::Zero();  // torque on B about its centre
  ModeEnergies work;             // work done on the contact's springs this step
  ModeEnergies stored;           // spring energy after this step
  double damped_normal = 0;      // energy taken by the viscous dampers this step
  double damped_tangential = 0;
  double normal_loading_work = 0;    // normal spring work if delta grew this step (paper eq. 20)
  double tangential_limit_work = 0;  // the paper's eq. 21 read literally (contact_law.hpp)
};

}  // namespace gransweep
