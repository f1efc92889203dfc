// Arithmetic written once for one contact (T = double) and for a pack of contacts side
// by side (T = DoubleLanes, one SIMD register of doubles: 4 with AVX2). The contact law
// is written against this, branch-free: a choice between two branches is a select, so
// every lane of a pack takes the same instructions.
#pragma once

#include <algorithm>
#include <cmath>
#include <experimental/simd>
#include <utility>

namespace gransweep {

namespace stdx = std::experimental;
using DoubleLanes = stdx::native_simd<double>;
constexpr int kLanes = static_cast<int>(DoubleLanes::size());

// The type of a comparison of two T: bool for double, a lane mask for DoubleLanes.
template <class T>
using MaskOf = decltype(std::declval<T>() < std::declval<T>());

// yes ? a : b, lane by lane (both sides are evaluated).
[[gnu::always_inline]] inline double select(bool yes, double a, double b) {
  return yes ? a : b;
}
template <class Abi>
[[gnu::always_inline]] inline stdx::simd<double, Abi> select(
    const stdx::simd_mask<double, Abi>& yes, const stdx::simd<double, Abi>& a,
    const stdx::simd<double, Abi>& b) {
  stdx::simd<double, Abi> out = b;
  stdx::where(yes, out) = a;
  return out;
}
[[gnu::always_inline]] inline double lane_sqrt(double x) {
  return std::sqrt(x);
}
template <class Abi>
[[gnu::always_inline]] inline stdx::simd<double, Abi> lane_sqrt(const stdx::simd<double, Abi>& x) {
  return stdx::sqrt(x);
}
[[gnu::always_inline]] inline double lane_max(double a, double b) {
  return std::max(a, b);
}
template <class Abi>
[[gnu::always_inline]] inline stdx::simd<double, Abi> lane_max(const stdx::simd<double, Abi>& a,
                                                               const stdx::simd<double, Abi>& b) {
  return stdx::max(a, b);
}
[[gnu::always_inline]] inline double lane_min(double a, double b) {
  return std::min(a, b);
}
template <class Abi>
[[gnu::always_inline]] inline stdx::simd<double, Abi> lane_min(const stdx::simd<double, Abi>& a,
                                                               const stdx::simd<double, Abi>& b) {
  return stdx::min(a, b);
}

// Whether any / every lane of a mask is set (a plain bool is one lane).
[[gnu::always_inline]] inline bool any_lane(bool m) {
  return m;
}
[[gnu::always_inline]] inline bool all_lanes(bool m) {
  return m;
}
template <class Abi>
[[gnu::always_inline]] inline bool any_lane(const stdx::simd_mask<double, Abi>& m) {
  return stdx::any_of(m);
}
template <class Abi>
[[gnu::always_inline]] inline bool all_lanes(const stdx::simd_mask<double, Abi>& m) {
  return stdx::all_of(m);
}

// A 3-vector of T.
template <class T>
struct V3 {
  T x, y, z;
  [[gnu::always_inline]] static V3 zero() { return {T(0.0), T(0.0), T(0.0)}; }
  [[gnu::always_inline]] V3& operator+=(const V3& o) {
    x += o.x, y += o.y, z += o.z;
    return *this;
  }
  [[gnu::always_inline]] V3& operator-=(const V3& o) {
    x -= o.x, y -= o.y, z -= o.z;
    return *this;
  }
};

template <class T>
[[gnu::always_inline]] inline V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator-(const V3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator*(const T& s, const V3<T>& a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class T>
[[gnu::always_inline]] inline V3<T> operator*(const V3<T>& a, const T& s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <class T>
[[gnu::always_inline]] inline T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
[[gnu::always_inline]] inline T squared_norm(const V3<T>& a) {
  return dot(a, a);
}
template <class T>
[[gnu::always_inline]] inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T, class M>
[[gnu::always_inline]] inline V3<T> select(const M& yes, const V3<T>& a, const V3<T>& b) {
  return {select(yes, a.x, b.x), select(yes, a.y, b.y), select(yes, a.z, b.z)};
}

}  // namespace gransweep
