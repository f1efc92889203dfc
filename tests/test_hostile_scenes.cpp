// Hostile scenes (docs/reliability.md, "Hostile inputs"), one test per class: each is
// refused at load with InvalidInput naming the field, or stops with NumericalFailure
// naming the step and the particle, within bounded time and memory.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/errors.hpp"
#include "gransweep/input_file.hpp"
#include "gransweep/neighbor_list.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/system.hpp"
#include "scratch_dir.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

// A periodic cube of side 10 mm with one sphere of radius 0.1 mm at rest.
Json one_sphere() {
  return Json::parse(R"({
    "kind": "free",
    "box": {"size": [0.01, 0.01, 0.01]},
    "particles": [{"x": [0.005, 0.005, 0.005], "r": 1e-4}],
    "time": {"duration": 1e-4}
  })");
}

// The first error line of a refused scene, or a failure if it loads.
std::string refusal(const Json& scene) {
  try {
    load_scene_text(scene.dump());
  } catch (const InvalidInput& e) {
    return e.errors().front();
  }
  ADD_FAILURE() << "accepted: " << scene.dump().substr(0, 300);
  return {};
}

void expect_names(const Json& scene, const std::string& pointer) {
  const std::string line = refusal(scene);
  EXPECT_EQ(line.rfind(pointer + ": ", 0), 0u) << line;
}

// Class 2: scene files that are not regular files are refused before anything blocks.
TEST(HostileScenes, NonRegularSceneFilesAreRefusedWithoutBlocking) {
  const testing::ScratchDir dir("hostile");
  const fs::path fifo = dir.path() / "scene.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::pair<std::string, std::string> cases[] = {
      {"/dev/zero", "it is a character device"},
      {fifo.string(), "it is a FIFO"},
      {dir.path().string(), "it is a directory"},
  };
  for (const auto& [path, why] : cases) {
    try {
      load_scene_file(path);
      ADD_FAILURE() << path << " accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(e.errors().front().find(why), std::string::npos) << e.errors().front();
      EXPECT_EQ(e.errors().front().rfind("/: cannot read scene file", 0), 0u);
    }
  }
  EXPECT_THROW(read_regular_file("/dev/zero", {1 << 20}), InputFileError);
}

// Class 3: energies beyond double precision, from the particle's own speed or spin or from
// gravity over the run, name the field that gives them.
TEST(HostileScenes, SpeedsWhoseEnergyOverflowsAreRefusedNamingTheField) {
  Json v = one_sphere();
  v["particles"][0]["v"] = {1e300, 0, 0};
  expect_names(v, "/particles/0/v");
  Json w = one_sphere();
  w["particles"][0]["w"] = {0, -1e300, 0};
  expect_names(w, "/particles/0/w");
  Json g = one_sphere();
  g["gravity"] = {0, 0, -1e300};
  expect_names(g, "/gravity");
  // Finite energy, but a step that crosses the periodic box many times over.
  Json fast = one_sphere();
  fast["particles"][0]["v"] = {1e9, 0, 0};
  expect_names(fast, "/particles/0/v");
}

// Class 3 at run time: a state the loader never saw (built directly) whose kinetic energy
// overflows stops as a numerical failure naming the particle.
TEST(HostileScenes, LedgerOverflowIsANumericalFailureNamingTheParticle) {
  Particles p;
  p.add(Vec3(0.002, 0.005, 0.005), Vec3::Zero(), Vec3::Zero(), 1e-4, 2650, 1);
  p.add(Vec3(0.007, 0.005, 0.005), Vec3(1e200, 0, 0), Vec3::Zero(), 1e-4, 2650, 1);
  Box box;
  box.size = {0.01, 0.01, 0.01};
  try {
    const System s(box, std::move(p), ContactParams{}, SystemConfig{1e-8, 1e-5, 0.5, true});
    ADD_FAILURE() << "no failure";
  } catch (const NumericalFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("step 0: the energy ledger overflowed"), std::string::npos) << what;
    EXPECT_NE(what.find("particle 1 moves at 1e+200 m/s"), std::string::npos) << what;
  }
}

// Class 4: coincident particles are refused at load through the bounded neighbour build,
// in bounded time (20,000 at one point: about 0.5 s, 40 MB) ...
TEST(HostileScenes, CoincidentParticlesAreRefusedInBoundedTime) {
  Json c = one_sphere();
  c["box"]["size"] = {0.1, 0.1, 0.1};
  c["particles"] = Json::array();
  for (int i = 0; i < 20000; ++i)
    c["particles"].push_back({{"x", {0.05, 0.05, 0.05}}, {"r", 1e-4}});
  const auto t0 = std::chrono::steady_clock::now();
  const std::string line = refusal(c);
  EXPECT_EQ(line.rfind("/particles/", 0), 0u) << line;
  EXPECT_NE(line.find("coincident or deeply overlapping particles"), std::string::npos) << line;
  // Not a timing assertion (the machine is shared): a guard against the quadratic build,
  // which took minutes and gigabytes.
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(60));

  // ... and a few deep overlaps, below the list's bound, by the overlap rule.
  Json two = one_sphere();
  two["particles"].push_back({{"x", {0.00505, 0.005, 0.005}}, {"r", 1e-4}});
  const std::string overlap = refusal(two);
  EXPECT_EQ(overlap.rfind("/particles/1/x: overlaps particle 0 by ", 0), 0u) << overlap;
  EXPECT_NE(overlap.find("numerics.max_overlap"), std::string::npos) << overlap;
}

TEST(HostileScenes, NeighbourBuildStopsAtItsBound) {
  Particles p;
  for (int i = 0; i < 5000; ++i) p.add(Vec3(0.5, 0.5, 0.5), Vec3::Zero(), Vec3::Zero(), 1e-3, 1, 1);
  Box box;
  NeighborList list(1e-4);
  EXPECT_THROW(list.rebuild(box, p), NeighbourOverflow);
  EXPECT_TRUE(list.contacts().empty());  // nothing was kept
}

// Class 5: step counts computed at load, naming the field that makes them.
TEST(HostileScenes, StepCountsBeyondTheCapsAreRefusedAtLoad) {
  Json d = one_sphere();
  d["time"]["duration"] = 1e6;
  expect_names(d, "/time/duration");
  Json dt = one_sphere();
  dt["time"]["dt"] = 1e-30;
  expect_names(dt, "/time/dt");
  const Json shear = {{"kind", "simple_shear"}, {"specimen", {{"scale", 0.03}}}};
  for (double v : {1e-30, 1e30}) {
    Json s = shear;
    s["loading"]["shear_velocity"] = v;
    expect_names(s, "/loading/shear_velocity");
  }
  Json tiny = shear;
  tiny["numerics"]["dt"] = 1e-30;
  expect_names(tiny, "/numerics/dt");
}

// Class 6: the field at fault is named, for either kind's key names.
TEST(HostileScenes, TheFieldAtFaultIsNamed) {
  Json kn = one_sphere();
  kn["contact"]["kn"] = 1e308;  // E_r K_n overflows: a stable step of 0 s
  expect_names(kn, "/contact/kn");
  Json r = one_sphere();
  r["particles"][0]["r"] = 1e-300;  // a mass of 0 kg
  expect_names(r, "/particles/0/r");
  Json shear_dt = {{"kind", "simple_shear"}, {"numerics", {{"dt", 1.0}}}};
  expect_names(shear_dt, "/numerics/dt");
  Json radius = {{"kind", "simple_shear"},
                 {"specimen", {{"fractions", {{{"radius_um", 1e-290}, {"count", 10}}}}}}};
  expect_names(radius, "/specimen/fractions/0/radius_um");
}

}  // namespace
}  // namespace gransweep
