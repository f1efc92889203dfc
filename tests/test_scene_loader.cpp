// Scene loading: values and defaults, and that every kind of bad input is reported as
// "<JSON pointer>: <what was expected>" lines naming the offending place.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "gransweep/errors.hpp"
#include "gransweep/scene.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;

// Smallest valid free scene; tests mutate it.
Json minimal() {
  return Json::parse(R"({
    "kind": "free",
    "box": {"size": [1, 1, 1]},
    "particles": [{"x": [0.5, 0.5, 0.5], "r": 0.1}],
    "time": {"duration": 1}
  })");
}

// The error lines of a scene that must be rejected.
std::vector<std::string> text_errors(const std::string& text) {
  try {
    load_scene_text(text);
  } catch (const InvalidInput& e) {
    return e.errors();
  }
  ADD_FAILURE() << "scene accepted:\n" << text;
  return {};
}
std::vector<std::string> errors_of(const Json& doc) {
  return text_errors(doc.dump());
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

// Asserts that some line starts with `pointer + ": "` and returns it.
std::string line_at(const std::vector<std::string>& lines, const std::string& pointer) {
  for (const auto& l : lines) {
    if (l.rfind(pointer + ": ", 0) == 0) return l;
  }
  ADD_FAILURE() << "no line for " << pointer << " in:" << joined(lines);
  return "";
}

TEST(SceneLoader, CompleteSceneLoadsEveryValue) {
  const Scene s = load_scene_text(R"({
    "kind": "free",
    "box": {"size": [1.0, 2.0, 0.5], "periodic": [true, false, true]},
    "density": 2500,
    "contact": {"kn": 1e4, "ks": 2000, "kr": 0.02, "ktw": 0.03, "er": 3, "mu_p": 0.5,
                "mu_r": 0.1, "mu_tw": 0.2, "damping": 0.05},
    "particles": [{"x": [0.1, 0.2, 0.3], "v": [1, -2, 3], "w": [0.5, 0, -0.5], "r": 0.01},
                  {"x": [0.5, 1.5, 0.25], "r": 0.02}],
    "numerics": {"skin": 0.3, "max_overlap": 0.2},
    "time": {"duration": 0.5, "dt": 1e-6},
    "output": {"final_state": true}
  })");
  EXPECT_EQ(s.kind, "free");
  EXPECT_EQ(s.box.size, Vec3(1.0, 2.0, 0.5));
  EXPECT_EQ(s.box.periodic, (std::array<bool, 3>{true, false, true}));
  EXPECT_DOUBLE_EQ(s.density, 2500);
  EXPECT_DOUBLE_EQ(s.contact.kn, 1e4);
  EXPECT_DOUBLE_EQ(s.contact.ks, 2000);
  EXPECT_DOUBLE_EQ(s.contact.kr, 0.02);
  EXPECT_DOUBLE_EQ(s.contact.ktw, 0.03);
  EXPECT_DOUBLE_EQ(s.contact.er, 3);
  EXPECT_DOUBLE_EQ(s.contact.mu_p, 0.5);
  EXPECT_DOUBLE_EQ(s.contact.mu_r, 0.1);
  EXPECT_DOUBLE_EQ(s.contact.mu_tw, 0.2);
  EXPECT_DOUBLE_EQ(s.contact.damping, 0.05);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[0].x, Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(s.particles[0].v, Vec3(1, -2, 3));
  EXPECT_EQ(s.particles[0].w, Vec3(0.5, 0, -0.5));
  EXPECT_DOUBLE_EQ(s.particles[0].r, 0.01);
  EXPECT_EQ(s.particles[1].x, Vec3(0.5, 1.5, 0.25));
  EXPECT_EQ(s.particles[1].v, Vec3::Zero());
  EXPECT_EQ(s.particles[1].w, Vec3::Zero());
  EXPECT_DOUBLE_EQ(s.particles[1].r, 0.02);
  EXPECT_DOUBLE_EQ(s.numerics.skin, 0.3);
  EXPECT_DOUBLE_EQ(s.numerics.max_overlap, 0.2);
  EXPECT_DOUBLE_EQ(s.time.duration, 0.5);
  ASSERT_TRUE(s.time.dt.has_value());
  EXPECT_DOUBLE_EQ(*s.time.dt, 1e-6);
  EXPECT_TRUE(s.output.final_state);
}

TEST(SceneLoader, MinimalSceneGetsDefaults) {
  const Scene s = load_scene_text(minimal().dump());
  const ContactParams d;
  EXPECT_EQ(s.box.periodic, (std::array<bool, 3>{true, true, true}));
  EXPECT_DOUBLE_EQ(s.density, 2650);
  EXPECT_DOUBLE_EQ(s.contact.kn, d.kn);
  EXPECT_DOUBLE_EQ(s.contact.ks, d.ks);
  EXPECT_DOUBLE_EQ(s.contact.kr, d.kr);
  EXPECT_DOUBLE_EQ(s.contact.ktw, d.kr);
  EXPECT_DOUBLE_EQ(s.contact.er, d.er);
  EXPECT_DOUBLE_EQ(s.contact.mu_p, d.mu_p);
  EXPECT_DOUBLE_EQ(s.contact.mu_r, d.mu_r);
  EXPECT_DOUBLE_EQ(s.contact.mu_tw, d.mu_r);
  EXPECT_DOUBLE_EQ(s.contact.damping, 0.1);
  EXPECT_EQ(s.particles[0].v, Vec3::Zero());
  EXPECT_EQ(s.particles[0].w, Vec3::Zero());
  EXPECT_DOUBLE_EQ(s.numerics.skin, 0.4);
  EXPECT_DOUBLE_EQ(s.numerics.max_overlap, 0.5);
  EXPECT_FALSE(s.time.dt.has_value());
  EXPECT_DOUBLE_EQ(s.time.dt_safety, 0.15);
  EXPECT_FALSE(s.output.final_state);
}

TEST(SceneLoader, TwistingDefaultsFollowRolling) {
  Json doc = minimal();
  doc["contact"] = {{"kr", 0.05}, {"mu_r", 0.3}};
  const Scene s = load_scene_text(doc.dump());
  EXPECT_DOUBLE_EQ(s.contact.ktw, 0.05);
  EXPECT_DOUBLE_EQ(s.contact.mu_tw, 0.3);
}

TEST(SceneLoader, WrongTypeNamesPointerAndType) {
  Json doc = minimal();
  doc["contact"]["mu_p"] = "high";
  EXPECT_EQ(line_at(errors_of(doc), "/contact/mu_p"),
            "/contact/mu_p: expected a number >= 0 and <= 10, got \"high\"");
}

TEST(SceneLoader, OutOfRangeStatesAllowedRange) {
  Json doc = minimal();
  doc["contact"]["er"] = 0.5;
  EXPECT_EQ(errors_of(doc),
            std::vector<std::string>{"/contact/er: expected a number >= 1 and <= 1000, got 0.5"});
}

TEST(SceneLoader, UnknownKeysAtTopLevelAndNested) {
  Json doc = minimal();
  doc["colour"] = "red";
  doc["contact"]["mup"] = 0.5;
  doc["contact"]["a/b~c"] = 1;  // RFC 6901 escaping in the pointer
  const auto lines = errors_of(doc);
  EXPECT_EQ(line_at(lines, "/colour"),
            "/colour: unknown key (allowed: kind, box, density, contact, particles, numerics, "
            "time, output)");
  EXPECT_EQ(line_at(lines, "/contact/mup"),
            "/contact/mup: unknown key (allowed: kn, ks, kr, ktw, er, mu_p, mu_r, mu_tw, "
            "damping)");
  EXPECT_EQ(line_at(lines, "/contact/a~1b~0c").find(": unknown key (allowed: kn,"),
            std::string("/contact/a~1b~0c").size());
  EXPECT_EQ(lines.size(), 3u) << joined(lines);
}

TEST(SceneLoader, MissingRequiredKeys) {
  Json doc = minimal();
  doc.erase("time");
  doc["particles"][0].erase("r");
  doc["box"].erase("size");
  const auto lines = errors_of(doc);
  EXPECT_EQ(line_at(lines, "/time"), "/time: missing required key");
  EXPECT_EQ(line_at(lines, "/particles/0/r"), "/particles/0/r: missing required key");
  EXPECT_EQ(line_at(lines, "/box/size"), "/box/size: missing required key");
  EXPECT_EQ(lines.size(), 3u) << joined(lines);
}

TEST(SceneLoader, DtAndDtSafetyAreExclusive) {
  Json doc = minimal();
  doc["time"]["dt"] = 1e-6;
  doc["time"]["dt_safety"] = 0.1;
  EXPECT_EQ(errors_of(doc),
            std::vector<std::string>{"/time: dt and dt_safety are mutually exclusive"});
}

TEST(SceneLoader, ReportsAllErrorsWithoutValijsonWrappers) {
  Json doc = minimal();
  doc["kind"] = "shear";
  doc["box"]["size"] = {1, -1};
  doc["particles"][0]["x"][1] = "a";
  const auto lines = errors_of(doc);
  EXPECT_EQ(line_at(lines, "/kind"), "/kind: expected \"free\", got \"shear\"");
  EXPECT_EQ(line_at(lines, "/box/size"),
            "/box/size: expected an array of exactly 3 numbers > 0, got an array of 2 items");
  EXPECT_EQ(line_at(lines, "/box/size/1"), "/box/size/1: expected a number > 0, got -1");
  EXPECT_EQ(line_at(lines, "/particles/0/x/1"), "/particles/0/x/1: expected a number, got \"a\"");
  EXPECT_EQ(lines.size(), 4u) << joined(lines);
}

TEST(SceneLoader, RootMustBeAnObject) {
  EXPECT_EQ(text_errors("[]"),
            std::vector<std::string>{"/: expected an object, got an array of 0 items"});
}

TEST(SceneLoader, InvalidJsonNamesLineAndColumn) {
  const auto lines = text_errors("{\n  \"kind\": \"free\",\n  \"box\": }\n");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("/: invalid JSON at line 3, column 10: syntax error", 0), 0u)
      << lines[0];
}

TEST(SceneLoader, NumberOverflowIsInvalidJson) {
  Json doc = minimal();
  std::string text = doc.dump();
  text.replace(text.find("0.1"), 3, "1e400");
  const auto lines = text_errors(text);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].rfind("/: invalid JSON at line 1, column ", 0), 0u) << lines[0];
  EXPECT_NE(lines[0].find("1e400"), std::string::npos) << lines[0];
}

TEST(SceneLoader, PeriodicBoxTooSmall) {
  // r = 0.1, skin 0.4: the box must exceed 2 * (2 * 0.1 + 0.4 * 0.1) = 0.48 per periodic axis.
  Json doc = minimal();
  doc["box"] = {{"size", {1.0, 0.4, 0.4}}, {"periodic", {true, true, false}}};
  doc["particles"][0]["x"] = {0.2, 0.2, 0.2};
  const auto lines = errors_of(doc);
  EXPECT_EQ(line_at(lines, "/box/size/1"),
            "/box/size/1: periodic length 0.4 must exceed 2*(2*r_max + skin*r_min) = 0.48 "
            "(r_max 0.1, r_min 0.1, skin 0.4) so each pair has one periodic image");
  EXPECT_EQ(lines.size(), 1u) << joined(lines);  // axis 2 is open, axis 0 is long enough
}

TEST(SceneLoader, PositionsWrappedOnPeriodicAxesOnly) {
  Json doc = minimal();
  doc["box"] = {{"size", {1.0, 2.0, 1.0}}, {"periodic", {true, true, false}}};
  doc["particles"] = {{{"x", {-0.25, 4.5, -0.5}}, {"r", 0.1}},
                      {{"x", {1.0, 2.0, 3.0}}, {"r", 0.1}}};
  const Scene s = load_scene_text(doc.dump());
  EXPECT_EQ(s.particles[0].x, Vec3(0.75, 0.5, -0.5));
  EXPECT_EQ(s.particles[1].x, Vec3(0.0, 0.0, 3.0));
}

TEST(SceneLoader, LoadsFromFile) {
  const std::string path = ::testing::TempDir() + "/gransweep_scene_loader_test.json";
  std::ofstream(path) << minimal().dump(2);
  EXPECT_EQ(load_scene_file(path).particles.size(), 1u);
}

TEST(SceneLoader, MissingFileNamed) {
  const std::string path = ::testing::TempDir() + "/gransweep_no_such_scene.json";
  const std::vector<std::string> lines = [&] {
    try {
      load_scene_file(path);
    } catch (const InvalidInput& e) {
      return e.errors();
    }
    return std::vector<std::string>{};
  }();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0], "/: cannot open scene file \"" + path + "\": No such file or directory");
}

}  // namespace
}  // namespace gransweep
