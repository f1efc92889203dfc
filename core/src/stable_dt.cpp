#include "gransweep/stable_dt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "gransweep/contact_models/registry.hpp"

namespace gransweep {

StableStep estimate_stable_step(const ContactParams& contact, const Particles& particles,
                                double max_overlap) {
  if (particles.size() == 0) throw std::invalid_argument("estimate_stable_step: no particles");
  const double m_min = *std::min_element(particles.m.begin(), particles.m.end());
  const double i_min = *std::min_element(particles.inertia.begin(), particles.inertia.end());
  const double r_min = *std::min_element(particles.r.begin(), particles.r.end());

  StableStep out{std::numeric_limits<double>::infinity(), Spring::kNormal, {}};
  auto consider = [&](Spring mode, double inertia, double stiffness) {
    const double t = std::sqrt(inertia / stiffness);
    out.modes.push_back({mode, t});
    if (t < out.dt) {
      out.dt = t;
      out.limiting_mode = mode;
    }
  };
  double kn = 0, kt = 0;
  NormalModels::visit(contact.normal_model, [&](auto model) {
    kn = decltype(model)::type::stable_stiffness(contact, r_min, max_overlap);
  });
  TangentialModels::visit(contact.tangential_model, [&](auto model) {
    kt = decltype(model)::type::stable_stiffness(contact, r_min, max_overlap);
  });
  consider(Spring::kNormal, m_min, kn);
  if (contact.tangential_acts()) consider(Spring::kTangential, m_min, 3.5 * kt);
  if (contact.rolling_acts() && contact.kr > 0) consider(Spring::kRolling, i_min, contact.kr);
  if (contact.twisting_acts() && contact.ktw > 0) consider(Spring::kTwisting, i_min, contact.ktw);
  return out;
}

}  // namespace gransweep
