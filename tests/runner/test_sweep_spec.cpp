// Sweep specs: expansion (grid, zip, repeats, max_jobs), errors naming the spec field,
// and the canonical job identity.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"
#include "gransweep/scene_fields.hpp"
#include "resolved_scene.hpp"
#include "runner_test_support.hpp"
#include "sweep_spec.hpp"

namespace {

using gransweep::canonical_scene_json;
using gransweep::InvalidInput;
using gransweep::load_scene_text;
using gransweep::runner::load_sweep_file;
using gransweep::runner::load_sweep_text;
using gransweep::runner::scene_hash;
using gransweep::runner::Sweep;
using Json = nlohmann::json;

const char* const kBase = R"({"kind":"simple_shear","specimen":{"scale":0.03}})";

Json spec_with(const std::string& extra) {
  return Json::parse(std::string(R"({"name":"t","base":)") + kBase + extra + "}");
}

Sweep load(const Json& spec) {
  return load_sweep_text(spec.dump(), "/tmp");
}

// The error lines of an invalid spec (fails the test when the spec loads).
std::vector<std::string> errors_of(const std::string& text) {
  try {
    load_sweep_text(text, "/tmp");
  } catch (const InvalidInput& e) {
    return e.errors();
  }
  ADD_FAILURE() << "spec was accepted: " << text;
  return {};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

bool any_starts_with(const std::vector<std::string>& lines, const std::string& prefix) {
  return std::any_of(lines.begin(), lines.end(),
                     [&](const std::string& l) { return l.rfind(prefix, 0) == 0; });
}

}  // namespace

TEST(SweepExpansion, GridIsACartesianProduct) {
  const Sweep s =
      load(spec_with(R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8],"/contact/mu_r":[0,0.4]})"));
  ASSERT_EQ(s.jobs.size(), 6u);
  EXPECT_EQ(s.points, 6u);
  std::set<std::pair<double, double>> seen;
  for (const auto& job : s.jobs) {
    const Json scene = Json::parse(job.scene_text);
    const double mu_p = scene["contact"]["mu_p"], mu_r = scene["contact"]["mu_r"];
    EXPECT_EQ(job.params["/contact/mu_p"].get<double>(), mu_p);
    EXPECT_EQ(job.params["/contact/mu_r"].get<double>(), mu_r);
    // mu_tw follows mu_r when the scene leaves it out.
    EXPECT_EQ(scene["contact"]["mu_tw"].get<double>(), mu_r);
    seen.insert({mu_p, mu_r});
    EXPECT_EQ(job.hash.size(), 64u);
  }
  EXPECT_EQ(seen.size(), 6u);
}

TEST(SweepExpansion, NoGridIsTheBaseAlone) {
  const Sweep s = load(spec_with(""));
  ASSERT_EQ(s.jobs.size(), 1u);
  EXPECT_EQ(s.jobs[0].params, Json::object());
  EXPECT_EQ(s.jobs[0].hash, scene_hash(load_scene_text(kBase)));
}

TEST(SweepExpansion, ZipVariesTogetherAsOneAxis) {
  const Sweep s = load(spec_with(
      R"(,"grid":{"/contact/mu_p":[0.2,0.4]},)"
      R"("zip":{"/loading/shear_velocity":[0.1,0.2,0.3],"/loading/normal_stress_kpa":[100,200,300]})"));
  ASSERT_EQ(s.jobs.size(), 6u);
  for (const auto& job : s.jobs) {
    const Json scene = Json::parse(job.scene_text);
    const double v = scene["loading"]["shear_velocity"], p = scene["loading"]["normal_stress_kpa"];
    EXPECT_DOUBLE_EQ(p, v * 1000) << job.params.dump();
  }
}

TEST(SweepExpansion, RepeatsGetTheirOwnSeeds) {
  const Sweep s = load(spec_with(R"(,"grid":{"/contact/mu_p":[0.2,0.4]},"repeats":3)"));
  ASSERT_EQ(s.jobs.size(), 6u);
  std::multiset<std::uint64_t> seeds;
  for (const auto& job : s.jobs) {
    const auto seed = Json::parse(job.scene_text)["specimen"]["seed"].get<std::uint64_t>();
    EXPECT_EQ(job.params["/specimen/seed"].get<std::uint64_t>(), seed);
    seeds.insert(seed);
  }
  // The default seed is 1: repeats 0, 1, 2 give 1, 2, 3, at each grid point.
  EXPECT_EQ(seeds, (std::multiset<std::uint64_t>{1, 1, 2, 2, 3, 3}));

  // The seed counts from the base's own seed.
  Json spec = spec_with(R"(,"repeats":2)");
  spec["base"]["specimen"]["seed"] = 40;
  const Sweep t = load(spec);
  ASSERT_EQ(t.jobs.size(), 2u);
  EXPECT_EQ(t.jobs[0].params["/specimen/seed"], 40);
  EXPECT_EQ(t.jobs[1].params["/specimen/seed"], 41);
}

TEST(SweepExpansion, RepeatsOfAFreeSceneAreRefused) {
  const std::string free_base =
      gransweep::canonical_scene_json(
          load_scene_text(runner_test::read_file(std::string(GRANSWEEP_SOURCE_DIR) +
                                                 "/sweeps/scenes/free-pair.json")))
          .dump();
  const auto errors = errors_of(R"({"name":"t","base":)" + free_base + R"(,"repeats":2})");
  EXPECT_TRUE(any_starts_with(errors, "/repeats: only simple_shear")) << joined(errors);
}

TEST(SweepExpansion, MaxJobsCapsTheProduct) {
  // 3 x 2 x repeats 2 = 12 > 10.
  auto errors = errors_of(
      spec_with(
          R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8],"/contact/mu_r":[0,0.4]},"repeats":2,"max_jobs":10)")
          .dump());
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0],
            "/max_jobs: the spec expands to 12 jobs (3 x 2 x repeats 2), above max_jobs = 10");
  EXPECT_EQ(load(spec_with(R"(,"grid":{"/contact/mu_p":[0.1,0.4,0.8]},"max_jobs":3)")).jobs.size(),
            3u);

  // The default cap of 10000, counted before anything is built: 101^2 = 10201.
  Json values = Json::array();
  for (int i = 0; i <= 100; ++i) values.push_back(i * 0.01);
  Json spec = spec_with("");
  spec["grid"] = {{"/contact/mu_p", values}, {"/contact/mu_r", values}};
  errors = errors_of(spec.dump());
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(any_starts_with(errors,
                              "/grid: the spec expands to 10201 jobs (101 x 101), above "
                              "max_jobs = 10000 (the default"))
      << joined(errors);
}

TEST(SweepExpansion, IdenticalScenesAreMerged) {
  // 0.4 and 0.40 are the same number; 0.4 is also the default mu_p.
  const Sweep s = load(spec_with(R"(,"grid":{"/contact/mu_p":[0.4,0.40,0.5]})"));
  EXPECT_EQ(s.points, 3u);
  EXPECT_EQ(s.jobs.size(), 2u);
}

TEST(SweepErrors, PointerIntoAMissingFieldNamesIt) {
  auto errors = errors_of(spec_with(R"(,"grid":{"/contact/mup":[0.1,0.2]})").dump());
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(any_starts_with(errors,
                              "/grid/~1contact~1mup: the scene has no key /contact/mup "
                              "(allowed: kn, ks,"))
      << joined(errors);

  // A missing object on the way.
  errors = errors_of(spec_with(R"(,"grid":{"/contac/mu_p":[0.1]})").dump());
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(any_starts_with(errors, "/grid/~1contac~1mu_p: the scene has no key /contac/mu_p"))
      << joined(errors);

  // Through a number.
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear","contact":{"mu_p":0.3}},)"
                     R"("zip":{"/contact/mu_p/x":[1]}})");
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(
      any_starts_with(errors, "/zip/~1contact~1mu_p~1x: the scene has no key /contact/mu_p/x"))
      << joined(errors);

  // Past the end of an array the base has.
  errors = errors_of(
      R"({"name":"t","base":{"kind":"simple_shear","specimen":{"fractions":[{"radius_um":100,"count":10}]}},)"
      R"("grid":{"/specimen/fractions/3/count":[5]}})");
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_TRUE(
      any_starts_with(errors, "/grid/~1specimen~1fractions~13~1count: the scene has no key"))
      << joined(errors);
}

TEST(SweepErrors, OptionalKeysAndObjectsMayBeAdded) {
  // The base has no loading object at all and no contact.mu_p: both are optional.
  const Sweep s =
      load(spec_with(R"(,"grid":{"/loading/shear_velocity":[0.5],"/contact/mu_p":[0.3]})"));
  ASSERT_EQ(s.jobs.size(), 1u);
  const Json scene = Json::parse(s.jobs[0].scene_text);
  EXPECT_EQ(scene["loading"]["shear_velocity"], 0.5);
  EXPECT_EQ(scene["contact"]["mu_p"], 0.3);
}

TEST(SweepErrors, ValueTheSceneSchemaRejectsNamesKeyIndexAndValue) {
  const auto errors = errors_of(
      spec_with(R"(,"grid":{"/contact/mu_p":[0.1,0.4,-0.1],"/contact/mu_r":[0,0.4]})").dump());
  ASSERT_EQ(errors.size(), 1u) << joined(errors);
  EXPECT_EQ(errors[0],
            "/grid/~1contact~1mu_p/2: -0.1 is rejected by the scene schema: /contact/mu_p: "
            "expected a number >= 0 and <= 10, got -0.1");
}

TEST(SweepErrors, SpecSchemaErrorsNameTheField) {
  auto errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},"grdi":{}})");
  EXPECT_TRUE(any_starts_with(errors, "/grdi: unknown key")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},"repeats":"3"})");
  EXPECT_TRUE(any_starts_with(errors, "/repeats: expected an integer")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},"grid":{"/contact/mu_p":[]}})");
  EXPECT_TRUE(any_starts_with(errors, "/grid/~1contact~1mu_p: expected an array of at least 1"))
      << joined(errors);
  errors = errors_of(R"({"base":{"kind":"simple_shear"}})");
  EXPECT_TRUE(any_starts_with(errors, "/name: missing required key")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"})");
  EXPECT_TRUE(any_starts_with(errors, "/: invalid JSON")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},"grid":{"contact/mu_p":[1]}})");
  EXPECT_TRUE(any_starts_with(errors, "/grid/contact~1mu_p: not a JSON pointer")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},)"
                     R"("zip":{"/contact/mu_p":[1,2],"/contact/mu_r":[1]}})");
  EXPECT_TRUE(any_starts_with(errors, "/zip/~1contact~1mu_r: 1 values, but")) << joined(errors);
  errors = errors_of(R"({"name":"t","base":{"kind":"simple_shear"},)"
                     R"("grid":{"/contact/mu_p":[1]},"zip":{"/contact/mu_p":[1]}})");
  EXPECT_TRUE(any_starts_with(errors, "/zip/~1contact~1mu_p: /contact/mu_p is already swept"))
      << joined(errors);
}

TEST(SweepErrors, BaseFileRelativeToTheSpec) {
  runner_test::ScratchDir dir;
  std::filesystem::create_directories(dir / "scenes");
  runner_test::write_file(dir / "scenes" / "base.json", kBase);
  runner_test::write_file(
      dir / "spec.json",
      R"({"name":"f","base":"scenes/base.json","grid":{"/contact/mu_p":[0.1,0.2]}})");
  const Sweep s = load_sweep_file((dir / "spec.json").string());
  EXPECT_EQ(s.jobs.size(), 2u);
  // The stored spec carries the base scene itself.
  EXPECT_EQ(s.spec["base"], Json::parse(kBase));

  runner_test::write_file(dir / "missing.json", R"({"name":"f","base":"nope.json"})");
  try {
    load_sweep_file((dir / "missing.json").string());
    ADD_FAILURE() << "missing base accepted";
  } catch (const InvalidInput& e) {
    EXPECT_TRUE(any_starts_with(e.errors(), "/base: cannot read base scene file")) << e.what();
  }
}

// A base file stays inside the spec's directory: no absolute path, no '..', no symlink
// out; nor a device or FIFO.
TEST(SweepErrors, BaseFileMustStayInsideTheSpecDirectory) {
  runner_test::ScratchDir dir;
  std::filesystem::create_directories(dir / "specs");
  runner_test::write_file(dir / "outside.json", kBase);
  auto first_error = [&](const std::string& base) {
    runner_test::write_file(dir / "specs" / "spec.json",
                            R"({"name":"f","base":")" + base + R"("})");
    try {
      load_sweep_file((dir / "specs" / "spec.json").string());
    } catch (const InvalidInput& e) {
      return e.errors().at(0);
    }
    return std::string("accepted");
  };
  const std::string rule =
      " must be a relative path inside the spec's directory (no leading '/', no '..'), or an "
      "inline scene object";
  EXPECT_EQ(first_error("../outside.json"), "/base: \"../outside.json\"" + rule);
  const std::string abs = (dir / "outside.json").string();
  EXPECT_EQ(first_error(abs), "/base: \"" + abs + "\"" + rule);
  std::filesystem::create_symlink(dir / "outside.json", dir / "specs" / "link.json");
  EXPECT_EQ(first_error("link.json")
                .rfind("/base: \"link.json\" leads outside the spec's "
                       "directory (through a symlink",
                       0),
            0u);
  std::filesystem::create_symlink("/dev/zero", dir / "specs" / "zero.json");
  EXPECT_NE(first_error("zero.json"), "accepted");
}

TEST(SceneIdentity, KeyOrderNumberFormatAndDefaultsDoNotMatter) {
  const std::string a =
      R"({"kind":"simple_shear","specimen":{"scale":0.03},"contact":{"mu_p":0.40}})";
  const std::string b =
      R"({"contact":{"mu_p":4e-1,"kn":12000},"specimen":{"seed":1,"scale":3.0e-2},"kind":"simple_shear"})";
  const std::string c =
      R"({"contact":{"mu_p":0.4,"kn":12000.0,"mu_r":0.4,"mu_tw":0.4},"specimen":{"scale":0.030},)"
      R"("kind":"simple_shear","loading":{"normal_stress_kpa":700},"numerics":{"dt_safety":0.15}})";
  const std::string changed =
      R"({"kind":"simple_shear","specimen":{"scale":0.03},"contact":{"mu_p":0.41}})";
  EXPECT_EQ(scene_hash(load_scene_text(a)), scene_hash(load_scene_text(b)));
  EXPECT_EQ(scene_hash(load_scene_text(a)), scene_hash(load_scene_text(c)));
  EXPECT_NE(scene_hash(load_scene_text(a)), scene_hash(load_scene_text(changed)));
  // Every default is filled in.
  EXPECT_NE(
      scene_hash(load_scene_text(a)),
      scene_hash(load_scene_text(R"({"kind":"simple_shear","specimen":{"scale":0.03,"seed":2}})")));

  // And through specs: reordered, reformatted, defaulted -> the same job.
  const Sweep s1 = load(Json::parse(R"({"name":"x","base":)" + a + "}"));
  const Sweep s2 = load(Json::parse(R"({"name":"x","base":)" + b + "}"));
  ASSERT_EQ(s1.jobs.size(), 1u);
  ASSERT_EQ(s2.jobs.size(), 1u);
  EXPECT_EQ(s1.jobs[0].hash, s2.jobs[0].hash);
  EXPECT_EQ(s1.jobs[0].scene_text, s2.jobs[0].scene_text);
}

// The resolved scene is itself a valid scene that resolves to itself, for every scene
// shipped in sweeps/scenes/ (free and simple_shear).
TEST(SceneIdentity, ResolvedSceneRoundTrips) {
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(GRANSWEEP_SOURCE_DIR) + "/sweeps/scenes")) {
    if (entry.path().extension() != ".json") continue;
    const auto scene = gransweep::load_scene_file(entry.path().string());
    const Json resolved = canonical_scene_json(scene);
    const auto again = load_scene_text(resolved.dump(), scene.source_dir);
    EXPECT_EQ(canonical_scene_json(again), resolved) << entry.path();
  }
  // The specimen file becomes absolute.
  const auto scene =
      load_scene_text(R"({"kind":"simple_shear","specimen":{"file":"spec.h5"}})", "/data/x");
  EXPECT_EQ(canonical_scene_json(scene)["specimen"]["file"], "/data/x/spec.h5");
  // An explicit step replaces dt_safety.
  const Json with_dt =
      canonical_scene_json(load_scene_text(R"({"kind":"simple_shear","numerics":{"dt":1e-9}})"));
  EXPECT_EQ(with_dt["numerics"]["dt"], 1e-9);
  EXPECT_FALSE(with_dt["numerics"].contains("dt_safety"));
}
