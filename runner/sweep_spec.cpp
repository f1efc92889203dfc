// Expansion order: grid keys in sorted order (the first key varies slowest), then the zip
// tuple, then the repeat index (fastest).
#include "sweep_spec.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_set>

#include "gransweep/embedded_schemas.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/input_file.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/json_schema.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/runner_embedded.hpp"
#include "gransweep/scene_data.hpp"
#include "gransweep/scene_fields.hpp"
#include "gransweep/sha256.hpp"
#include "precision.hpp"
#include "resolved_scene.hpp"

namespace gransweep::runner {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

constexpr std::size_t kMaxErrorLines = 50;

// Collects error lines, each once, at most kMaxErrorLines of them shown.
class Errors {
 public:
  void add(std::string line) {
    if (seen_.insert(line).second) lines_.push_back(std::move(line));
  }
  bool empty() const { return lines_.empty(); }
  bool full() const { return lines_.size() >= kMaxErrorLines; }
  [[noreturn]] void raise() {
    std::vector<std::string> lines = std::move(lines_);
    if (lines.size() > kMaxErrorLines) {
      const std::size_t hidden = lines.size() - kMaxErrorLines;
      lines.resize(kMaxErrorLines);
      lines.push_back("/: " + std::to_string(hidden) + " more errors not shown");
    }
    throw InvalidInput(std::move(lines));
  }
  void raise_if_any() {
    if (!empty()) raise();
  }

 private:
  std::vector<std::string> lines_;
  std::unordered_set<std::string> seen_;
};

std::string untagged(const char* what) {
  std::string s = what;
  if (s.rfind("[json.exception.", 0) == 0) {
    if (auto close = s.find("] "); close != std::string::npos) s.erase(0, close + 2);
  }
  return s;
}

// "/grid" + "/contact/mu_p" -> "/grid/~1contact~1mu_p", as an error line shows it.
std::string spec_pointer(const std::string& section, const std::string& key) {
  return echoed(section + json_pointer({key}));
}

// Shown value: short enough for one error line.
std::string shown(const Json& v) {
  std::string s = v.dump();
  if (s.size() > 60) {
    // Cut between characters, not inside a UTF-8 sequence (as in json_schema.cpp).
    std::size_t cut = 57;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + "...";
  }
  return s;
}

// The "<pointer>" of a "<pointer>: <message>" line from the scene loader.
std::pair<std::string, std::string> split_line(const std::string& line) {
  const auto colon = line.find(": ");
  if (colon == std::string::npos) return {"/", line};
  return {line.substr(0, colon), line.substr(colon + 2)};
}

// Whether pointer a is b or lies inside it ("/" is the root and contains everything).
bool within(const std::string& a, const std::string& b) {
  if (b == "/" || b.empty()) return true;
  return a == b || (a.size() > b.size() && a.compare(0, b.size(), b) == 0 && a[b.size()] == '/');
}

// One swept scene key.
struct Axis {
  std::string pointer;  // into the scene
  std::string spec_at;  // "/grid/~1contact~1mu_p" or "/zip/...", as errors show it
  std::string shown;    // the pointer as errors show it
  std::vector<std::string> tokens;
  const Json* values = nullptr;
};

// Sets scene[tokens] = value, creating missing objects on the way (the scene schema then
// decides whether they may exist). Returns an error message, or nullopt.
std::optional<std::string> set_at(Json& scene, const std::vector<std::string>& tokens,
                                  const Json& value) {
  Json* at = &scene;
  std::vector<std::string> walked;
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    const bool last = i + 1 == tokens.size();
    if (at->is_object()) {
      if (last) {
        (*at)[t] = value;
      } else {
        auto it = at->find(t);
        if (it == at->end()) it = at->emplace(t, Json::object()).first;
        at = &*it;
      }
    } else if (at->is_array()) {
      std::size_t index = 0;
      const bool digits = !t.empty() && t.find_first_not_of("0123456789") == std::string::npos &&
                          (t == "0" || t[0] != '0');
      if (digits) index = std::stoull(t.size() > 18 ? std::string("999999999999999999") : t);
      if (!digits || index >= at->size()) {
        return json_pointer(walked) + " is an array of " + std::to_string(at->size()) +
               " items, which has no item \"" + echoed(t) + "\"";
      }
      if (last) {
        (*at)[index] = value;
      } else {
        at = &(*at)[index];
      }
    } else {
      return json_pointer(walked) + " is " + shown(*at) + ", not an object or array";
    }
    walked.push_back(t);
  }
  return std::nullopt;
}

// A JSON pointer's reference tokens, or nullopt when it is not a valid pointer.
std::optional<std::vector<std::string>> tokens_of(const std::string& pointer) {
  try {
    const Json::json_pointer p(pointer);
    std::vector<std::string> tokens;
    for (Json::json_pointer q = p; !q.empty(); q.pop_back()) tokens.push_back(q.back());
    std::reverse(tokens.begin(), tokens.end());  // not insert at the front: O(n^2)
    return tokens;
  } catch (const Json::exception&) {
    return std::nullopt;
  }
}

Json parse_spec(const std::string& text) {
  try {
    return parse_json_input(text);
  } catch (const Json::exception& e) {
    throw InvalidInput({"/: invalid JSON: " + echoed(untagged(e.what()))});
  }
}

std::string read_file(const fs::path& path, const std::string& at, const char* what) {
  // Not /dev/zero, a FIFO or a 10 GB file: specs and scenes are small regular files.
  try {
    return read_regular_file(path.string(), {kMaxJsonFileBytes});
  } catch (const InputFileError& e) {
    throw InvalidInput(
        {at + ": cannot read " + what + " \"" + echoed(path.string()) + "\": " + e.what()});
  }
}

fs::path absolute_dir(const std::string& dir) {
  std::error_code ec;
  fs::path p = fs::absolute(dir.empty() ? fs::path(".") : fs::path(dir), ec);
  return (ec ? fs::path(dir) : p).lexically_normal();
}

struct Base {
  Json scene;
  std::string source_dir;  // for relative specimen files
};

Base load_base(const Json& spec, const fs::path& spec_dir) {
  const Json& base = spec.at("base");
  if (base.is_object()) return {base, spec_dir.string()};
  // A base file lives beside its spec (every spec here uses "scenes/..."): a spec cannot
  // make dem-sweep read files elsewhere. Scene fields such as specimen.file may point
  // anywhere; they are inputs the user names on purpose.
  const fs::path given = base.get<std::string>();
  const bool climbs =
      std::any_of(given.begin(), given.end(), [](const fs::path& part) { return part == ".."; });
  if (given.is_absolute() || climbs || given.empty()) {
    throw InvalidInput({"/base: \"" + echoed(given.string()) +
                        "\" must be a relative path inside the spec's directory (no leading "
                        "'/', no '..'), or an inline scene object"});
  }
  fs::path path = (spec_dir / given).lexically_normal();
  std::error_code ec;
  const fs::path real = fs::weakly_canonical(path, ec),
                 real_dir = fs::weakly_canonical(spec_dir, ec);
  const auto [dir_end, unused] =
      std::mismatch(real_dir.begin(), real_dir.end(), real.begin(), real.end());
  if (!ec && dir_end != real_dir.end()) {
    throw InvalidInput({"/base: \"" + echoed(given.string()) +
                        "\" leads outside the spec's directory "
                        "(through a symlink, to " +
                        echoed(real.string()) + ")"});
  }
  const std::string text = read_file(path, "/base", "base scene file");
  try {
    Json scene = parse_json_input(
        text, "/base: the base scene file \"" + echoed(path.string()) + "\" is refused at ");
    if (!scene.is_object()) {
      throw InvalidInput({"/base: the base scene file \"" + echoed(path.string()) +
                          "\" does not hold a JSON object"});
    }
    return {std::move(scene), path.parent_path().string()};
  } catch (const Json::exception& e) {
    throw InvalidInput({"/base: the base scene file \"" + echoed(path.string()) +
                        "\" is not valid JSON: " + echoed(untagged(e.what()))});
  }
}

// The swept keys of one section ("/grid" or "/zip"), checked for pointer syntax.
std::vector<Axis> axes_of(const Json& spec, const char* key, Errors& errors) {
  std::vector<Axis> axes;
  auto it = spec.find(key);
  if (it == spec.end()) return axes;
  const std::string section = std::string("/") + key;
  for (const auto& [pointer, values] : it->items()) {
    Axis axis{pointer, spec_pointer(section, pointer), echoed(pointer), {}, &values};
    auto tokens = tokens_of(pointer);
    if (!tokens) {
      errors.add(axis.spec_at + ": not a JSON pointer into the scene (like \"/contact/mu_p\": " +
                 "it starts with \"/\", and \"~\" is written \"~0\")");
    } else if (tokens->empty()) {
      errors.add(axis.spec_at + ": the pointer must name a key of the scene, not the whole scene");
    } else if (tokens->size() > static_cast<std::size_t>(kMaxJsonDepth)) {
      // Setting it would nest the scene that deep (set_at creates the missing objects).
      errors.add(axis.spec_at + ": the pointer has " + std::to_string(tokens->size()) +
                 " reference tokens, more than a scene may nest (" + std::to_string(kMaxJsonDepth) +
                 ")");
    } else {
      axis.tokens = std::move(*tokens);
      axes.push_back(std::move(axis));
    }
  }
  return axes;
}

// One value of one axis, as set into a scene.
struct Setting {
  const Axis* axis;
  std::size_t index;  // into axis->values
};

std::string scene_pointer_list(const std::vector<Setting>& settings,
                               std::optional<std::uint64_t> seed) {
  Json point = Json::object();
  for (const Setting& s : settings) point[s.axis->pointer] = (*s.axis->values)[s.index];
  if (seed) point["/specimen/seed"] = *seed;
  return point.dump();
}

// Reports the loader's error lines for one expanded scene against the spec fields that
// caused them.
void attribute(const std::vector<std::string>& lines, bool schema, const char* seed_at,
               const std::vector<Setting>& settings, std::optional<std::uint64_t> seed,
               const std::function<bool()>& base_valid, Errors& errors) {
  const char* rejected =
      schema ? " is rejected by the scene schema: " : " makes the scene invalid: ";
  for (const std::string& line : lines) {
    const auto [at, message] = split_line(line);
    bool placed = false;
    for (const Setting& s : settings) {
      const std::string& p = s.axis->pointer;
      const Json& value = (*s.axis->values)[s.index];
      if (at != "/" && within(p, at) && at != p) {
        // The error sits on an object the pointer walks through: the key path itself is
        // wrong, whatever the value.
        errors.add(s.axis->spec_at + ": the scene has no key " + s.axis->shown + " (" + line + ")");
        placed = true;
      } else if (at == p && message.rfind("unknown key", 0) == 0) {
        const auto open = message.find(" (allowed");
        errors.add(s.axis->spec_at + ": the scene has no key " + s.axis->shown +
                   (open == std::string::npos ? "" : message.substr(open)));
        placed = true;
      } else if (within(at, p)) {
        errors.add(s.axis->spec_at + "/" + std::to_string(s.index) + ": " + shown(value) +
                   rejected + line);
        placed = true;
      }
    }
    if (!placed && seed && within(at, "/specimen/seed")) {
      errors.add(std::string(seed_at) + ": the repeat seed " + std::to_string(*seed) + rejected +
                 line);
      placed = true;
    }
    if (placed) continue;
    if (!settings.empty() && base_valid()) {
      errors.add("/grid: the point " + scene_pointer_list(settings, seed) +
                 " makes the scene invalid: " + line);
    } else {
      errors.add("/base: " + line);
    }
  }
}

// Why a scene cannot be repeated with other seeds, or nullptr when it can.
const char* unrepeatable(const Json& scene) {
  if (scene.value("kind", "") != to_string(SceneKind::kSimpleShear)) {
    return "only simple_shear scenes have a specimen seed to vary; repeats of this scene "
           "would all be the same job";
  }
  if (scene.contains(Json::json_pointer("/specimen/file"))) {
    return "the scene shears specimen.file, so every repeat would shear the same specimen "
           "(the seed only seeds a preparation)";
  }
  return nullptr;
}

MergedPoint merged_point(const Json& params, const Json& same_as) {
  MergedPoint m{params, same_as, {}};
  for (const auto& [pointer, value] : params.items()) {
    if (!same_as.contains(pointer) || same_as.at(pointer) != value) m.pointers.push_back(pointer);
  }
  return m;
}

std::string product_phrase(const std::vector<Axis>& grid, std::size_t zip_length,
                           long long repeats) {
  std::string out;
  auto add = [&](const std::string& part) { out += (out.empty() ? "" : " x ") + part; };
  for (const Axis& a : grid) add(std::to_string(a.values->size()));
  if (zip_length > 0) add("zip " + std::to_string(zip_length));
  if (repeats > 1) add("repeats " + std::to_string(repeats));
  return out.empty() ? "the base scene alone" : out;
}

}  // namespace

Sweep load_sweep_text(const std::string& text, const std::string& spec_dir_text,
                      const RunPlanCheck& check_run_plan) {
  const fs::path spec_dir = absolute_dir(spec_dir_text);
  Json spec = parse_spec(text);
  Errors errors;
  for (auto& line : validate_against_schema(spec, embedded::kSweepSchema)) errors.add(line);
  errors.raise_if_any();

  std::vector<Axis> grid = axes_of(spec, "grid", errors);
  std::vector<Axis> zip = axes_of(spec, "zip", errors);
  std::size_t zip_length = 0;
  for (const Axis& a : zip) {
    if (zip_length == 0) {
      zip_length = a.values->size();
    } else if (a.values->size() != zip_length) {
      errors.add(a.spec_at + ": " + std::to_string(a.values->size()) + " values, but " +
                 zip.front().spec_at + " has " + std::to_string(zip_length) +
                 " (zipped lists vary together and must have the same length)");
    }
  }
  // No scene key may be swept twice, nor one inside another.
  std::vector<const Axis*> all;
  for (const Axis& a : grid) all.push_back(&a);
  for (const Axis& a : zip) all.push_back(&a);
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (std::size_t j = 0; j < all.size(); ++j) {
      if (i == j) continue;
      if (all[i]->pointer == all[j]->pointer && i < j) {
        errors.add(all[j]->spec_at + ": " + all[j]->shown + " is already swept by " +
                   all[i]->spec_at);
      } else if (all[i]->pointer != all[j]->pointer && within(all[j]->pointer, all[i]->pointer)) {
        errors.add(all[j]->spec_at + ": " + all[j]->shown + " lies inside " + all[i]->shown +
                   ", which " + all[i]->spec_at + " already sets");
      }
    }
  }
  const std::optional<PrecisionTarget> precision = precision_target(spec);
  if (precision && spec.contains("repeats")) {
    errors.add(
        "/precision: give repeats or precision, not both (precision starts every point with "
        "min_repeats repeats)");
  }
  if (precision && precision->min_repeats > precision->max_repeats) {
    errors.add("/precision/max_repeats: " + std::to_string(precision->max_repeats) +
               " is below min_repeats = " + std::to_string(precision->min_repeats));
  }
  const long long repeats = precision ? precision->min_repeats : spec.value("repeats", 1LL);
  const char* const repeats_at = precision ? "/precision" : "/repeats";
  const bool max_given = spec.contains("max_jobs");
  const long long max_jobs = spec.value("max_jobs", kDefaultMaxJobs);
  errors.raise_if_any();

  // The job count, before building anything (saturating: a huge grid must not overflow). A
  // precision campaign counts each point at max_repeats, all it may grow to.
  const long long most_repeats = precision ? precision->max_repeats : repeats;
  long double count = static_cast<long double>(most_repeats) * (zip_length > 0 ? zip_length : 1);
  for (const Axis& a : grid) count *= static_cast<long double>(a.values->size());
  if (count > static_cast<long double>(max_jobs)) {
    std::ostringstream n;
    n.precision(0);
    n << std::fixed << count;
    errors.add(std::string(max_given ? "/max_jobs" : "/grid") + ": the spec expands to " + n.str() +
               " jobs (" + product_phrase(grid, zip_length, most_repeats) +
               "), above max_jobs = " + std::to_string(max_jobs) +
               (max_given ? "" : " (the default; set max_jobs to allow more)"));
    errors.raise();
  }

  const Base base = load_base(spec, spec_dir);
  std::optional<bool> base_ok;
  auto base_valid = [&]() {
    if (!base_ok) {
      try {
        parse_scene_text(base.scene.dump(), base.source_dir);
        base_ok = true;
      } catch (const InvalidInput&) {
        base_ok = false;
      }
    }
    return *base_ok;
  };

  Sweep sweep;
  sweep.name = spec.at("name").get<std::string>();
  if (spec.at("base").is_string()) spec["base"] = base.scene;
  sweep.spec = spec;
  sweep.spec_text = spec.dump();
  sweep.spec_hash = sha256_hex(sweep.spec_text);

  // Odometer over the grid axes and the zip axis; the repeats run innermost.
  std::vector<std::size_t> index(grid.size(), 0);
  std::map<std::string, std::size_t> job_of_hash;  // into sweep.jobs
  // Every point that made a job, for the run plan's errors (checked once all are made).
  struct Point {
    std::size_t job;
    std::vector<Setting> settings;
    std::optional<std::uint64_t> seed;
  };
  std::vector<Point> points;
  std::set<std::uint64_t> last_seeds_checked;  // precision: the highest seeds checked
  const std::size_t zip_count = zip_length > 0 ? zip_length : 1;
  for (bool more = true; more && !errors.full();) {
    for (std::size_t z = 0; z < zip_count && !errors.full(); ++z) {
      std::vector<Setting> settings;
      for (std::size_t g = 0; g < grid.size(); ++g) settings.push_back({&grid[g], index[g]});
      if (zip_length > 0) {
        for (const Axis& a : zip) settings.push_back({&a, z});
      }
      Json scene = base.scene;
      bool set_ok = true;
      for (const Setting& s : settings) {
        if (auto problem = set_at(scene, s.axis->tokens, (*s.axis->values)[s.index])) {
          errors.add(s.axis->spec_at + ": the scene has no key " + s.axis->shown + " (" + *problem +
                     ")");
          set_ok = false;
        }
      }
      if (!set_ok) continue;
      for (long long r = 0; r < repeats; ++r) {
        std::optional<std::uint64_t> seed;
        Json job_scene = scene;
        if (repeats > 1) {
          if (const char* why = unrepeatable(job_scene)) {
            // Errors::add keeps one copy of a line, so every point may report it.
            errors.add(std::string(repeats_at) + ": " + why);
            break;
          }
          std::uint64_t first = SpecimenSpec{}.seed;
          const Json* current = nullptr;
          if (auto sp = job_scene.find("specimen"); sp != job_scene.end() && sp->is_object()) {
            if (auto s = sp->find("seed"); s != sp->end()) current = &*s;
          }
          if (current && current->is_number_unsigned()) first = current->get<std::uint64_t>();
          if (!current || current->is_number_unsigned()) {
            seed = first + static_cast<std::uint64_t>(r);
            job_scene["specimen"]["seed"] = *seed;
          }
          const auto last_seed =
              first + static_cast<std::uint64_t>(precision ? precision->max_repeats - 1 : 0);
          if (precision && seed && r == 0 && last_seeds_checked.insert(last_seed).second) {
            // Repeats added at run time take the seeds after these, up to the point's
            // max_repeats-th: that seed must be one the scene allows too (its schema; the
            // seed's range does not depend on the rest of the scene, so once per seed).
            Json last = job_scene;
            last["specimen"]["seed"] = last_seed;
            for (const std::string& problem :
                 validate_against_schema(last, schemas::kSceneSchema)) {
              if (problem.rfind("/specimen/seed:", 0) != 0) continue;
              errors.add("/precision/max_repeats: " + std::to_string(precision->max_repeats) +
                         " repeats from seed " + std::to_string(first) + " reach seed " +
                         std::to_string(last_seed) + ", which the scene does not allow (" +
                         problem + ")");
            }
          }
        }
        try {
          Json params = Json::object();
          for (const Setting& s : settings) params[s.axis->pointer] = (*s.axis->values)[s.index];
          if (seed) params["/specimen/seed"] = *seed;
          SweepJob job = make_job(job_scene.dump(), base.source_dir, std::move(params));
          ++sweep.points;
          const auto [first, fresh] = job_of_hash.emplace(job.hash, sweep.jobs.size());
          points.push_back({first->second, settings, seed});
          if (fresh) {
            sweep.jobs.push_back(std::move(job));
          } else {
            sweep.merged.push_back(merged_point(job.params, sweep.jobs[first->second].params));
          }
        } catch (const InvalidInput& e) {
          const bool schema = !validate_against_schema(job_scene, schemas::kSceneSchema).empty();
          attribute(e.errors(), schema, repeats_at, settings, seed, base_valid, errors);
        }
      }
    }
    // Next grid point: the last grid key varies fastest.
    more = false;
    for (std::size_t g = grid.size(); g-- > 0;) {
      if (++index[g] < grid[g].values->size()) {
        more = true;
        break;
      }
      index[g] = 0;
    }
  }
  errors.raise_if_any();
  if (check_run_plan) {
    // Once for all the distinct scenes, and the base, to tell a point's problem from the
    // base's own as base_valid does; each point's lines are placed as a parse error's.
    std::vector<std::string> texts;
    for (const SweepJob& job : sweep.jobs) texts.push_back(job.scene_text);
    const bool base_parses = base_valid();
    if (base_parses) {
      texts.push_back(canonical_scene_text(parse_scene_text(base.scene.dump(), base.source_dir)));
    }
    const std::vector<std::vector<std::string>> answers = check_run_plan(texts);
    const bool base_runs = base_parses && answers.back().empty();
    for (const Point& p : points) {
      if (errors.full()) break;
      if (answers[p.job].empty()) continue;
      attribute(
          answers[p.job], /*schema=*/false, repeats_at, p.settings, p.seed,
          [base_runs]() { return base_runs; }, errors);
    }
    errors.raise_if_any();
  }
  return sweep;
}

SweepJob make_job(const std::string& scene_text, const std::string& source_dir, Json params) {
  const Scene resolved = parse_scene_text(scene_text, source_dir);
  SweepJob job;
  job.scene_text = canonical_scene_text(resolved);
  job.hash = sha256_hex(job.scene_text);
  if (const Json prep = preparation_scene_json(resolved); !prep.is_null()) {
    job.specimen_text = prep.dump();
    job.specimen_hash = sha256_hex(job.specimen_text);
  }
  job.params = std::move(params);
  return job;
}

Sweep load_sweep_file(const std::string& path, const RunPlanCheck& check_run_plan) {
  const std::string text = read_file(path, "/", "sweep spec file");
  std::error_code ec;
  fs::path dir = fs::absolute(path, ec).parent_path();
  if (ec) dir = fs::path(path).parent_path();
  return load_sweep_text(text, dir.lexically_normal().string(), check_run_plan);
}

}  // namespace gransweep::runner
