// The system's energy ledger (docs/physics.md, section 2).
//
// Work done on each contact mode is summed step by step (trapezoid rule); the stored
// energy is the sum of every contact's spring energy now. A mode's dissipation is its
// work minus the change of its stored energy, so energy a contact still held when it
// opened (or was cut back to its Coulomb limit) is booked as dissipated in that mode
// and never lost. The balance residual
//   r = W_in + W_gravity - (KE - KE_0) - (E_stored - E_stored0) - D_total - D_damped
// is what the integrator and the contact bookkeeping fail to close.
#pragma once

#include <algorithm>
#include <cmath>

#include "gransweep/contact_state.hpp"

namespace gransweep {

struct EnergyLedger {
  double work_in = 0;       // work done by the boundaries (platens), shear and normal
  double work_gravity = 0;  // work done by gravity on the free particles
  double kinetic_initial = 0;
  double kinetic_translational = 0;
  double kinetic_rotational = 0;
  ModeEnergies stored_initial;
  ModeEnergies stored;
  ModeEnergies contact_work;  // cumulative work done on the contact springs, per mode
  double damped_normal = 0;
  double damped_tangential = 0;
  // Diagnostic, not part of the balance: the normal spring's work summed over the steps
  // in which the overlap grew, on either branch. The paper's eq. 20 books this as the
  // normal dissipation, although 1/E_r of virgin loading work (and all reload work) is
  // stored and given back on unloading.
  double normal_loading_work = 0;
  // Diagnostic, not part of the balance: the paper's eq. 21 read literally (contact_law.hpp),
  // f_limit times the displacement increment of steps that start at the Coulomb limit, plus
  // the elastic area up to the limit on the steps that reach it.
  double tangential_limit_work = 0;
  double max_abs_residual = 0;  // over the run
  double max_scale = 0;         // largest energy scale seen over the run

  double kinetic() const { return kinetic_translational + kinetic_rotational; }
  bool finite() const {
    const double sum = work_in + work_gravity + kinetic_initial + kinetic() + stored.total() +
                       stored_initial.total() + contact_work.total() + damped() +
                       normal_loading_work + tangential_limit_work;
    return std::isfinite(sum);  // a sum of finite terms can still overflow: also a failure
  }
  ModeEnergies dissipated() const { return contact_work - (stored - stored_initial); }
  double damped() const { return damped_normal + damped_tangential; }

  double residual() const {
    return work_in + work_gravity - (kinetic() - kinetic_initial) -
           (stored.total() - stored_initial.total()) - dissipated().total() - damped();
  }

  // Energy scale the residual is measured against: the work put in, the initial kinetic
  // energy, or the total energy turned over (kinetic + stored + dissipated + damped).
  double scale() const {
    const double turned_over = kinetic() + stored.total() + dissipated().total() + damped();
    return std::max({std::abs(work_in), std::abs(work_gravity), kinetic_initial, turned_over});
  }

  void track_extremes() {
    max_abs_residual = std::max(max_abs_residual, std::abs(residual()));
    max_scale = std::max(max_scale, scale());
  }

  // max over the run of |residual|, relative to the largest energy scale of the run.
  double balance_error() const { return max_scale > 0 ? max_abs_residual / max_scale : 0.0; }
};

}  // namespace gransweep
