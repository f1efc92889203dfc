#include "gransweep/stable_dt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gransweep {

StableStep estimate_stable_step(const ContactParams& contact, const Particles& particles) {
  if (particles.size() == 0) throw std::invalid_argument("estimate_stable_step: no particles");
  const double m_min = *std::min_element(particles.m.begin(), particles.m.end());
  const double i_min = *std::min_element(particles.inertia.begin(), particles.inertia.end());

  StableStep out{std::numeric_limits<double>::infinity(), "", {}};
  auto consider = [&](const char* mode, double inertia, double stiffness) {
    const double t = std::sqrt(inertia / stiffness);
    out.modes.push_back({mode, t});
    if (t < out.dt) {
      out.dt = t;
      out.limiting_mode = mode;
    }
  };
  consider("normal", m_min, contact.ku());
  if (contact.tangential_acts()) consider("tangential", m_min, 3.5 * contact.ks);
  if (contact.rolling_acts()) consider("rolling", i_min, contact.kr);
  if (contact.twisting_acts()) consider("twisting", i_min, contact.ktw);
  return out;
}

}  // namespace gransweep
