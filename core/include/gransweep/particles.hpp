// Particle state, stored as one array per quantity (structure of arrays).
#pragma once

#include <cstddef>
#include <numbers>
#include <vector>

#include "gransweep/vec.hpp"

namespace gransweep {

struct Particles {
  std::vector<Vec3> x;          // centre position (m)
  std::vector<Vec3> v;          // velocity (m/s)
  std::vector<Vec3> w;          // angular velocity (rad/s)
  std::vector<Vec3> f;          // force of the current step (N)
  std::vector<Vec3> t;          // torque of the current step (N m)
  std::vector<double> r;        // radius (m)
  std::vector<double> m;        // mass (kg)
  std::vector<double> inv_m;    // 1/m
  std::vector<double> inertia;  // solid sphere 2/5 m r^2 (kg m^2)
  std::vector<double> inv_inertia;

  std::size_t size() const { return x.size(); }

  // f(out.array, in.array) for every per-particle array, so that code transforming all of
  // them (tiling, renumbering) names none by hand and cannot miss a new one.
  template <class F>
  static void for_each_array(Particles& out, const Particles& in, F&& f) {
    f(out.x, in.x);
    f(out.v, in.v);
    f(out.w, in.w);
    f(out.f, in.f);
    f(out.t, in.t);
    f(out.r, in.r);
    f(out.m, in.m);
    f(out.inv_m, in.inv_m);
    f(out.inertia, in.inertia);
    f(out.inv_inertia, in.inv_inertia);
  }

  // inertia_scale multiplies the sphere's moment of inertia (rotational-inertia scaling).
  void add(const Vec3& pos, const Vec3& vel, const Vec3& omega, double radius, double density,
           double inertia_scale = 1.0) {
    const double mass = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    const double moment = inertia_scale * 0.4 * mass * radius * radius;
    x.push_back(pos);
    v.push_back(vel);
    w.push_back(omega);
    f.push_back(Vec3::Zero());
    t.push_back(Vec3::Zero());
    r.push_back(radius);
    m.push_back(mass);
    inv_m.push_back(1.0 / mass);
    inertia.push_back(moment);
    inv_inertia.push_back(1.0 / moment);
  }
};
static_assert(sizeof(Particles) == 10 * sizeof(std::vector<double>),
              "a new per-particle array goes into Particles::for_each_array too");

}  // namespace gransweep
