// Incremental spring with a Coulomb-type limit, shared by the tangential force (paper
// eq. 14) and the rolling and twisting moments (eq. 15):
//
//   trial = s - k * increment;   |trial| <= limit ? s = trial : s = limit * trial / |trial|
//
// The cut back to the limit is where the energy goes: dissipation = work - change of
// k-spring energy |s|^2 / (2k), booked by the caller from the same values. Written for
// one contact (T = double) and for a pack of lanes (lanes.hpp).
#pragma once

#include "gransweep/lanes.hpp"

namespace gransweep {

// Where a trial load of squared norm norm2 exceeds the limit (slides), and the factor that
// scales it back onto the limit there (finite, and unused, elsewhere). Shared with the
// coupled rolling-twisting moment, whose norm spans two springs.
template <class T>
[[gnu::always_inline]] inline T scale_to_limit(const T& norm2, const T& limit, MaskOf<T>& slides) {
  slides = norm2 > limit * limit;
  return limit / lane_sqrt(select(slides, norm2, T(1.0)));
}

// Returns where the spring slides (was capped this step).
template <class T>
[[gnu::always_inline]] inline MaskOf<T> update_spring_with_limit(V3<T>& s, const V3<T>& increment,
                                                                 const T& k, const T& limit) {
  s -= k * increment;
  MaskOf<T> slides;
  const T scale = scale_to_limit(squared_norm(s), limit, slides);
  s = select(slides, s * scale, s);
  return slides;
}

// The scalar spring (twisting): capping keeps the sign, so it is a clamp (limit >= 0).
template <class T>
[[gnu::always_inline]] inline MaskOf<T> update_spring_with_limit(T& s, const T& increment,
                                                                 const T& k, const T& limit) {
  s -= k * increment;
  const MaskOf<T> slides = s > limit || s < -limit;
  s = lane_min(lane_max(s, -limit), limit);
  return slides;
}

}  // namespace gransweep
