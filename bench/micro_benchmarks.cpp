// dem-microbench: Google Benchmark micro-benchmarks of the kernel's parts.
//
//   ContactLaw/<effects>     contact evaluations (items/s = contacts per second), in
//                            packs of SIMD lanes, over a set of loaded contacts, for each
//                            composition of effects,
//                            beside ReferenceLaw, a law written without the optional
//                            effects at all: an effect that is off must cost nothing.
//   NeighborRebuild          rebuilding the pair list of a dense random packing
//   StepWithoutContacts      one step of a dilute gas: integration and rebuild checks
//   JsonParse/<parser>       a free scene of N particles parsed by nlohmann::json::parse
//                            and by parse_json_input (the strict input parser): what its
//                            checks cost (bytes/s)
//   CoreClock                a chain of dependent integer adds, one per cycle on any
//                            x86-64 core: adds/s is the clock the core runs at, which
//                            this VM does not report (it gives the nominal 2.1 GHz); it
//                            turns callgrind's instruction counts into instructions per
//                            cycle (docs/performance.md, "What limits it")
//   MemoryLatency/<KiB>      one dependent load after another through a random cycle
//                            over a working set of that size: ns per load shows where
//                            the caches end on this machine
//   StreamRead/<MiB>         a sum over an array of doubles: the read bandwidth one core
//                            gets (bytes/s) from the caches or from memory
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "gransweep/contact_law.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/system.hpp"

namespace gransweep {
namespace {

// Loaded contacts in the range of the sheared paper specimen: overlaps of a few um,
// sliding speeds of mm/s, spins of tens of rad/s; in packs of kLanes, as the contact
// loop hands them to the law (the loop's gathers and scatters are not timed here).
struct ContactSet {
  std::vector<PairOf<DoubleLanes>> inputs;
  std::vector<StateOf<DoubleLanes>> states;
  explicit ContactSet(std::size_t n) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto lanes = [&](auto value) { return DoubleLanes([&](auto) { return value(); }); };
    const auto vec = [&](double scale) {
      return V3<DoubleLanes>{lanes([&] { return scale * u(rng); }),
                             lanes([&] { return scale * u(rng); }),
                             lanes([&] { return scale * u(rng); })};
    };
    for (std::size_t k = 0; k < n / kLanes; ++k) {
      PairOf<DoubleLanes> in;
      in.n = vec(1.0);
      const DoubleLanes len = lane_sqrt(squared_norm(in.n));
      in.n = {in.n.x / len, in.n.y / len, in.n.z / len};
      in.delta = lanes([&] { return 5e-6 * (1.1 + u(rng)); });
      in.ra = lanes([&] { return 150e-6 + 50e-6 * u(rng); });
      in.rb = lanes([&] { return 150e-6 + 50e-6 * u(rng); });
      in.inv_dist = DoubleLanes(1.0) / (in.ra + in.rb - in.delta);
      in.mstar = DoubleLanes(2e-8);
      in.va = vec(1e-3);
      in.vb = vec(1e-3);
      in.wa = vec(20.0);
      in.wb = vec(20.0);
      inputs.push_back(in);
      StateOf<DoubleLanes> s;
      const DoubleLanes zero(0.0);
      s.touching = s.sliding = zero > zero;
      s.delta_max = s.delta_prev = s.fn_prev = s.fdn_prev = s.mtw = zero;
      s.ft = s.mr = s.fdt = V3<DoubleLanes>::zero();
      states.push_back(s);
    }
  }
};

// The law as it would be written if rolling, twisting, damping and the ledger did not
// exist: the normal spring and the objective tangential spring with its Coulomb limit.
template <class T>
[[gnu::always_inline]] inline void reference_law(const ContactLaw& law, const PairOf<T>& in,
                                                 double dt_value, StateOf<T>& s, ResultOf<T>& out) {
  const ContactParams& p = law.p;
  const T zero(0.0), half(0.5), dt(dt_value);
  const V3<T>& n = in.n;
  const MaskOf<T> in_contact = in.delta > zero;
  const MaskOf<T> fresh = !s.touching;
  if (any_lane(fresh)) {
    s.delta_max = select(fresh, zero, s.delta_max);
    s.delta_prev = select(fresh, zero, s.delta_prev);
    s.ft = select(fresh, V3<T>::zero(), s.ft);
  }
  const T fn = NormalWaltonBraun::force(T(p.kn), T(law.normal.ku), in.delta, s.delta_max);
  const T arm_a_len = in.ra - half * in.delta, arm_b_len = in.rb - half * in.delta;
  const V3<T> w_arm = arm_a_len * in.wa + arm_b_len * in.wb;
  const V3<T> v = (in.va - in.vb) - cross(w_arm, n);
  const V3<T> vt = v - dot(v, n) * n;
  rotate_with_contact(s.ft, n, half * dt * dot(in.wa + in.wb, n));
  s.sliding = update_spring_with_limit(s.ft, vt * dt, T(p.ks), T(p.mu_p) * fn);
  const V3<T> n_x_ft = cross(n, s.ft);
  out.force_a = fn * n + s.ft;
  out.torque_a = -arm_a_len * n_x_ft;
  out.torque_b = -arm_b_len * n_x_ft;
  s.delta_prev = in.delta;
  s.fn_prev = fn;
  s.touching = in_contact;
  if (all_lanes(in_contact)) return;
  const V3<T> none = V3<T>::zero();
  out.force_a = select(in_contact, out.force_a, none);
  out.torque_a = select(in_contact, out.torque_a, none);
  out.torque_b = select(in_contact, out.torque_b, none);
  s.sliding = s.sliding && in_contact;
  s.delta_max = select(in_contact, s.delta_max, zero);
  s.delta_prev = select(in_contact, s.delta_prev, zero);
  s.fn_prev = select(in_contact, s.fn_prev, zero);
  s.ft = select(in_contact, s.ft, none);
}

constexpr double kDt = 1e-7;

// Evaluates every contact of the set once per iteration with `law`.
template <class Law>
void run_contact_set(benchmark::State& state, Law law_of_pack) {
  ContactSet set(4096);
  const ContactLaw law{ContactParams{}};
  DoubleLanes sink(0.0);
  for (auto _ : state) {
    for (std::size_t k = 0; k < set.inputs.size(); ++k) {
      ResultOf<DoubleLanes> out{};
      law_of_pack(law, set.inputs[k], kDt, set.states[k], out);
      sink += out.force_a.x + out.work.normal;
    }
    benchmark::DoNotOptimize(sink);
  }
  state.SetItemsProcessed(
      static_cast<std::int64_t>(state.iterations() * set.inputs.size() * kLanes));
}

template <class Fx>
void ContactLawBench(benchmark::State& state) {
  run_contact_set(state, [](const ContactLaw& law, const PairOf<DoubleLanes>& in, double dt,
                            StateOf<DoubleLanes>& s,
                            ResultOf<DoubleLanes>& out) { contact_law<Fx>(law, in, dt, s, out); });
}

void ReferenceLaw(benchmark::State& state) {
  run_contact_set(state, [](const ContactLaw& law, const PairOf<DoubleLanes>& in, double dt,
                            StateOf<DoubleLanes>& s,
                            ResultOf<DoubleLanes>& out) { reference_law(law, in, dt, s, out); });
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

void CoreClock(benchmark::State& state) {
  constexpr int kAdds = 10000;
  std::uint64_t x = 0;
  for (auto _ : state) {
    // Each add waits for the one before: the chain runs at one add per cycle, and the
    // loop counter beside it takes none of the chain's time.
    for (int k = 0; k < kAdds; ++k) asm volatile("add $1, %0" : "+r"(x));
  }
  benchmark::DoNotOptimize(x);
  state.counters["adds_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kAdds, benchmark::Counter::kIsRate);
}

void MemoryLatency(benchmark::State& state) {
  // One 64-byte line per entry, linked in one random cycle (Sattolo's shuffle), so
  // neither the prefetcher nor a second load in flight can help.
  const std::size_t lines = static_cast<std::size_t>(state.range(0)) * 1024 / 64;
  std::vector<std::size_t> order(lines);
  for (std::size_t k = 0; k < lines; ++k) order[k] = k;
  std::mt19937_64 rng(9);
  for (std::size_t k = lines - 1; k > 0; --k)
    std::swap(order[k], order[std::uniform_int_distribution<std::size_t>(0, k - 1)(rng)]);
  struct alignas(64) Line {
    std::size_t next;
  };
  std::vector<Line> ring(lines);
  for (std::size_t k = 0; k < lines; ++k) ring[order[k]].next = order[(k + 1) % lines];
  constexpr std::size_t kLoads = 1 << 20;
  std::size_t at = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < kLoads; ++k) at = ring[at].next;
    benchmark::DoNotOptimize(at);
  }
  state.counters["ns_per_load"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kLoads,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void StreamRead(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0)) * (1 << 20) / sizeof(double);
  std::vector<double> a(n / 16 * 16, 1.0);
  for (auto _ : state) {
    // Sixteen independent sums (four AVX2 registers), so the adds keep up with memory.
    double sum[16] = {};
    for (std::size_t k = 0; k + 16 <= n; k += 16)
      for (int l = 0; l < 16; ++l) sum[l] += a[k + l];
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * n * sizeof(double)));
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
// The text of a free scene of n particles at random places.
std::string free_scene_text(std::size_t n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  nlohmann::json particles = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    particles.push_back({{"x", {u(rng), u(rng), u(rng)}},
                         {"v", {0.0, 0.0, 0.0}},
                         {"w", {0.0, 0.0, 0.0}},
                         {"r", 1e-4}});
  }
  return nlohmann::json{{"kind", "free"}, {"particles", std::move(particles)}}.dump();
}

template <bool kStrict>
void JsonParse(benchmark::State& state) {
  const std::string text = free_scene_text(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    nlohmann::json doc = kStrict ? parse_json_input(text) : nlohmann::json::parse(text);
    benchmark::DoNotOptimize(doc);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
}

BENCHMARK(ContactLawBench<Paper>)->Name("ContactLaw/paper(rolling,twisting,damping,ledger)");
BENCHMARK(ContactLawBench<Effects<false, true, true, true>>)->Name("ContactLaw/no_rolling");
BENCHMARK(ContactLawBench<Effects<true, false, true, true>>)->Name("ContactLaw/no_twisting");
BENCHMARK(ContactLawBench<Effects<true, true, false, true>>)->Name("ContactLaw/no_damping");
BENCHMARK(ContactLawBench<Effects<true, true, true, false>>)->Name("ContactLaw/no_ledger");
BENCHMARK(ContactLawBench<Effects<false, false, false, false>>)
    ->Name("ContactLaw/normal_and_coulomb_only");
BENCHMARK(ReferenceLaw)->Name("ContactLaw/reference_never_had_effects");
BENCHMARK(CoreClock);
BENCHMARK(MemoryLatency)
    ->RangeMultiplier(2)
    ->Range(64, 1 << 20)
    ->Arg(24 << 10)
    ->Arg(48 << 10)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(StreamRead)->Arg(4)->Arg(16)->Arg(64)->Arg(1024)->Unit(benchmark::kMillisecond);
BENCHMARK(NeighborRebuild)->Arg(17500)->Unit(benchmark::kMillisecond);
BENCHMARK(StepWithoutContacts)->Arg(17500)->Unit(benchmark::kMicrosecond);
BENCHMARK(JsonParse<false>)->Name("JsonParse/nlohmann")->Arg(200000)->Unit(benchmark::kMillisecond);
BENCHMARK(JsonParse<true>)->Name("JsonParse/strict")->Arg(200000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gransweep

BENCHMARK_MAIN();
