// Scene loading in four stages, each reporting every problem it finds at once:
//   1. JSON syntax,
//   2. the JSON Schema (schemas/scene.schema.json, embedded at build time),
//   3. defaults (ktw = kr and mu_tw = mu_r when absent),
//   4. checks a schema cannot express (they need several values together),
// and finally periodic positions are wrapped into [0, L).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "gransweep/embedded_schemas.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/json_schema.hpp"
#include "gransweep/scene.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;

// A scene with every particle wrong would otherwise give millions of lines.
constexpr std::size_t kMaxErrorLines = 50;

[[noreturn]] void fail(std::vector<std::string> lines) {
  if (lines.size() > kMaxErrorLines) {
    const std::size_t hidden = lines.size() - kMaxErrorLines;
    lines.resize(kMaxErrorLines);
    lines.push_back("/: " + std::to_string(hidden) + " more errors not shown");
  }
  throw InvalidInput(std::move(lines));
}

std::string num(double x, int digits = 6) {
  char buf[32];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, digits);
  return ec == std::errc() ? std::string(buf, end) : std::to_string(x);
}

// nlohmann's message without its "[json.exception.parse_error.101] " tag.
std::string untagged(const char* what) {
  std::string s = what;
  if (s.rfind("[json.exception.", 0) == 0) {
    if (auto close = s.find("] "); close != std::string::npos) s.erase(0, close + 2);
  }
  return s;
}

// 1-based line and column of byte offset pos, as "line L, column C".
std::string position(const std::string& text, std::size_t pos) {
  pos = std::min(pos, text.size());
  const auto line = 1 + std::count(text.begin(), text.begin() + pos, '\n');
  const std::size_t line_start = pos == 0 ? 0 : text.rfind('\n', pos - 1) + 1;  // npos+1 == 0
  return "line " + std::to_string(line) + ", column " + std::to_string(pos - line_start + 1);
}

Json parse(const std::string& text) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    // "parse error at line 3, column 5: syntax error while parsing ..."
    const std::string what = untagged(e.what());
    static const std::regex at(R"(at (line \d+, column \d+): (.*))");
    std::smatch m;
    if (std::regex_search(what, m, at))
      fail({"/: invalid JSON at " + m[1].str() + ": " + m[2].str()});
    fail({"/: invalid JSON: " + what});
  } catch (const Json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e400'", which has no position:
    // locate the quoted token ourselves.
    const std::string what = untagged(e.what());
    const auto open = what.find('\''), close = what.rfind('\'');
    if (open != std::string::npos && close > open + 1) {
      const auto pos = text.find(what.substr(open + 1, close - open - 1));
      if (pos != std::string::npos)
        fail({"/: invalid JSON at " + position(text, pos) + ": " + what});
    }
    fail({"/: invalid JSON: " + what});
  }
}

Vec3 vec3(const Json& a) {
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

// Assigns obj[key] to out when present; out keeps its default otherwise.
template <class T>
void read(const Json& obj, const char* key, T& out) {
  if (auto it = obj.find(key); it != obj.end()) out = it->get<T>();
}

void read_vec3(const Json& obj, const char* key, Vec3& out) {
  if (auto it = obj.find(key); it != obj.end()) out = vec3(*it);
}

const Json& section(const Json& doc, const char* key) {
  static const Json empty = Json::object();
  auto it = doc.find(key);
  return it == doc.end() ? empty : *it;
}

// Fills a Scene from a schema-valid document; absent values keep Scene's defaults.
Scene build(const Json& doc) {
  Scene s;
  s.kind = doc.at("kind").get<std::string>();

  const Json& box = section(doc, "box");
  read_vec3(box, "size", s.box.size);
  if (auto p = box.find("periodic"); p != box.end()) {
    for (int k = 0; k < 3; ++k) s.box.periodic[k] = (*p)[k].get<bool>();
  }
  read(doc, "density", s.density);

  const Json& contact = section(doc, "contact");
  ContactParams& c = s.contact;
  read(contact, "kn", c.kn);
  read(contact, "ks", c.ks);
  read(contact, "kr", c.kr);
  read(contact, "er", c.er);
  read(contact, "mu_p", c.mu_p);
  read(contact, "mu_r", c.mu_r);
  read(contact, "damping", c.damping);
  // Twisting follows rolling unless given (also when "contact" is absent altogether).
  c.ktw = c.kr;
  c.mu_tw = c.mu_r;
  read(contact, "ktw", c.ktw);
  read(contact, "mu_tw", c.mu_tw);

  if (auto parts = doc.find("particles"); parts != doc.end()) {
    s.particles.reserve(parts->size());
    for (const Json& p : *parts) {
      ParticleInit init;
      read_vec3(p, "x", init.x);
      read_vec3(p, "v", init.v);
      read_vec3(p, "w", init.w);
      read(p, "r", init.r);
      s.particles.push_back(init);
    }
  }

  const Json& numerics = section(doc, "numerics");
  read(numerics, "skin", s.numerics.skin);
  read(numerics, "max_overlap", s.numerics.max_overlap);

  const Json& time = section(doc, "time");
  read(time, "duration", s.time.duration);
  if (auto dt = time.find("dt"); dt != time.end()) s.time.dt = dt->get<double>();
  read(time, "dt_safety", s.time.dt_safety);

  read(section(doc, "output"), "final_state", s.output.final_state);
  return s;
}

// The checks that involve several values, one line per problem.
std::vector<std::string> check(const Scene& s) {
  std::vector<std::string> errors;
  // JSON text cannot hold inf or nan (an overflowing number is a parse error), so this
  // only guards the invariant that a Scene never carries one.
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    const ParticleInit& p = s.particles[i];
    const std::string at = "/particles/" + std::to_string(i);
    const std::pair<const char*, const Vec3*> vectors[] = {{"x", &p.x}, {"v", &p.v}, {"w", &p.w}};
    for (const auto& [name, v] : vectors) {
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite((*v)[k])) {
          errors.push_back(at + "/" + name + "/" + std::to_string(k) + ": must be finite");
        }
      }
    }
    if (!std::isfinite(p.r)) errors.push_back(at + "/r: must be finite");
  }
  if (s.particles.empty()) return errors;

  // Minimum image is only exact while every neighbour pair (cutoff 2 r_max + skin r_min)
  // has a single periodic image, i.e. L > 2 * cutoff.
  auto [lo, hi] =
      std::minmax_element(s.particles.begin(), s.particles.end(),
                          [](const ParticleInit& a, const ParticleInit& b) { return a.r < b.r; });
  const double r_min = lo->r, r_max = hi->r;
  const double needed = 2 * (2 * r_max + s.numerics.skin * r_min);
  for (int k = 0; k < 3; ++k) {
    if (s.box.periodic[k] && !(s.box.size[k] > needed)) {
      // Enough digits that the two numbers never print alike.
      const int digits = num(s.box.size[k]) == num(needed) ? 17 : 6;
      errors.push_back("/box/size/" + std::to_string(k) + ": periodic length " +
                       num(s.box.size[k], digits) + " must exceed 2*(2*r_max + skin*r_min) = " +
                       num(needed, digits) + " (r_max " + num(r_max) + ", r_min " + num(r_min) +
                       ", skin " + num(s.numerics.skin) + ") so each pair has one periodic image");
    }
  }
  return errors;
}

}  // namespace

Scene load_scene_text(const std::string& json_text) {
  const Json doc = parse(json_text);
  if (auto errors = validate_against_schema(doc, schemas::kSceneSchema); !errors.empty()) {
    fail(std::move(errors));
  }
  Scene scene = build(doc);
  if (auto errors = check(scene); !errors.empty()) fail(std::move(errors));
  for (ParticleInit& p : scene.particles) scene.box.wrap(p.x);
  return scene;
}

Scene load_scene_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    fail({"/: cannot read scene file \"" + path + "\": it is a directory"});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail({"/: cannot open scene file \"" + path + "\": " + std::strerror(errno)});
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) fail({"/: cannot read scene file \"" + path + "\""});
  return load_scene_text(text.str());
}

}  // namespace gransweep
