// dem-microbench: Google Benchmark micro-benchmarks of the kernel's parts.
//
//   ContactLaw/<effects>     one contact evaluation (items/s = contacts per second) over
//                            a set of loaded contacts, for each composition of effects,
//                            beside ReferenceLaw, a law written without the optional
//                            effects at all: an effect that is off must cost nothing.
//   NeighborRebuild          rebuilding the pair list of a dense random packing
//   StepWithoutContacts      one step of a dilute gas: integration and rebuild checks
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "gransweep/contact_law.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/system.hpp"

namespace gransweep {
namespace {

// Loaded contacts in the range of the sheared paper specimen: overlaps of a few um,
// sliding speeds of mm/s, spins of tens of rad/s.
struct ContactSet {
  std::vector<PairInput> inputs;
  std::vector<ContactState> states;
  explicit ContactSet(std::size_t n) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t k = 0; k < n; ++k) {
      PairInput in;
      in.n = Vec3(u(rng), u(rng), u(rng)).normalized();
      in.delta = 5e-6 * (1.1 + u(rng));
      in.ra = 150e-6 + 50e-6 * u(rng);
      in.rb = 150e-6 + 50e-6 * u(rng);
      in.mstar = 2e-8;
      in.va = 1e-3 * Vec3(u(rng), u(rng), u(rng));
      in.vb = 1e-3 * Vec3(u(rng), u(rng), u(rng));
      in.wa = 20.0 * Vec3(u(rng), u(rng), u(rng));
      in.wb = 20.0 * Vec3(u(rng), u(rng), u(rng));
      inputs.push_back(in);
    }
    states.resize(n);
  }
};

// The law as it would be written if rolling, twisting, damping and the ledger did not
// exist: the normal spring and the objective tangential spring with its Coulomb limit.
inline void reference_law(const ContactLaw& law, const PairInput& in, double dt, ContactState& s,
                          ContactResult& out) {
  if (in.delta <= 0) {
    s = ContactState{};
    return;
  }
  if (!s.touching) {
    s = ContactState{};
    s.touching = true;
  }
  const ContactParams& p = law.p;
  const Vec3& n = in.n;
  const double fn = NormalWaltonBraun::force(p.kn, law.ku, in.delta, s.delta_max);
  const double arm_a_len = in.ra - 0.5 * in.delta, arm_b_len = in.rb - 0.5 * in.delta;
  const Vec3 w_arm = arm_a_len * in.wa + arm_b_len * in.wb;
  const Vec3 v = (in.va - in.vb) - w_arm.cross(n);
  const Vec3 vt = v - v.dot(n) * n;
  rotate_with_contact(s.ft, n, 0.5 * dt * (in.wa + in.wb).dot(n));
  s.sliding = update_spring_with_limit(s.ft, vt * dt, p.ks, p.mu_p * fn);
  const Vec3 n_x_ft = n.cross(s.ft);
  out.force_a = fn * n + s.ft;
  out.torque_a = -arm_a_len * n_x_ft;
  out.torque_b = -arm_b_len * n_x_ft;
  s.delta_prev = in.delta;
  s.fn_prev = fn;
}

constexpr double kDt = 1e-7;

// Evaluates every contact of the set once per iteration with `law`.
template <class Law>
void run_contact_set(benchmark::State& state, Law law_of_one) {
  ContactSet set(4096);
  const ContactLaw law{ContactParams{}};
  double sink = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < set.inputs.size(); ++k) {
      ContactResult out;
      law_of_one(law, set.inputs[k], kDt, set.states[k], out);
      sink += out.force_a[0] + out.work.total();
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * set.inputs.size()));
}

template <class Fx>
void ContactLawBench(benchmark::State& state) {
  run_contact_set(state, [](const ContactLaw& law, const PairInput& in, double dt, ContactState& s,
                            ContactResult& out) { evaluate_contact<Fx>(law, in, dt, s, out); });
}

void ReferenceLaw(benchmark::State& state) {
  run_contact_set(state, reference_law);
}

// Particles at random in a periodic box at solid fraction ~0.55 (overlaps allowed: the
// rebuild only needs positions).
Particles dense_random(std::size_t n, Box& box) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = 100e-6;
  const double side = std::cbrt(n * 4.0 / 3.0 * M_PI * r * r * r / 0.55);
  box.size = Vec3(side, side, side);
  Particles p;
  for (std::size_t k = 0; k < n; ++k)
    p.add(Vec3(u(rng) * side, u(rng) * side, u(rng) * side), Vec3::Zero(), Vec3::Zero(),
          r * (0.5 + u(rng)), 2650.0);
  return p;
}

void NeighborRebuild(benchmark::State& state) {
  Box box;
  const Particles p = dense_random(static_cast<std::size_t>(state.range(0)), box);
  NeighborList list(0.4 * 50e-6);
  for (auto _ : state) benchmark::DoNotOptimize(list.rebuild(box, p));
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_particle"] =
      static_cast<double>(list.contacts().size()) / static_cast<double>(p.size());
}

void StepWithoutContacts(benchmark::State& state) {
  // A simple cubic lattice at four diameters' spacing: no particle touches another.
  const auto n = static_cast<std::size_t>(state.range(0));
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double r = 100e-6, spacing = 8 * r;
  Box box;
  box.size = Vec3::Constant(side * spacing);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1e-3);
  Particles p;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 x((k % side + 0.5) * spacing, ((k / side) % side + 0.5) * spacing,
                 (k / side / side + 0.5) * spacing);
    p.add(x, Vec3(g(rng), g(rng), g(rng)), Vec3::Zero(), r, 2650.0);
  }
  System sys(box, std::move(p), ContactParams{}, SystemConfig{1e-8, 40e-6, 0.5});
  for (auto _ : state) sys.step();
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

using Paper = Effects<true, true, true, true>;
BENCHMARK(ContactLawBench<Paper>)->Name("ContactLaw/paper(rolling,twisting,damping,ledger)");
BENCHMARK(ContactLawBench<Effects<false, true, true, true>>)->Name("ContactLaw/no_rolling");
BENCHMARK(ContactLawBench<Effects<true, false, true, true>>)->Name("ContactLaw/no_twisting");
BENCHMARK(ContactLawBench<Effects<true, true, false, true>>)->Name("ContactLaw/no_damping");
BENCHMARK(ContactLawBench<Effects<true, true, true, false>>)->Name("ContactLaw/no_ledger");
BENCHMARK(ContactLawBench<Effects<false, false, false, false>>)
    ->Name("ContactLaw/normal_and_coulomb_only");
BENCHMARK(ReferenceLaw)->Name("ContactLaw/reference_never_had_effects");
BENCHMARK(NeighborRebuild)->Arg(17500)->Unit(benchmark::kMillisecond);
BENCHMARK(StepWithoutContacts)->Arg(17500)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gransweep

BENCHMARK_MAIN();
