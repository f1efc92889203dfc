// History of one contact (the part of the pair that must survive neighbour rebuilds).
#pragma once

#include "gransweep/energy_modes.hpp"
#include "gransweep/vec.hpp"

namespace gransweep {

// The flags come first: a pair that is listed but apart is decided on the first cache
// line of its Contact.
struct ContactState {
  bool touching = false;
  bool sliding = false;     // at the Coulomb limit at the last evaluation (derived, for counts)
  double delta_max = 0;     // largest overlap of this contact (m)
  double delta_prev = 0;    // overlap at the previous step (m)
  double fn_prev = 0;       // spring normal force at the previous step (N)
  double fdn_prev = 0;      // normal damping force at the previous step (N)
  double mtw = 0;           // twisting spring moment on A about n (N m)
  Vec3 ft = Vec3::Zero();   // tangential spring force on A (N)
  Vec3 mr = Vec3::Zero();   // rolling spring moment on A (N m)
  Vec3 fdt = Vec3::Zero();  // tangential damping force on A at the previous step (N)

  // The contact force on A at the last evaluation, along the unit normal n it used.
  Vec3 force_on_a(const Vec3& n) const { return (fn_prev + fdn_prev) * n + (ft + fdt); }
};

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
