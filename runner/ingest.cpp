#include "ingest.hpp"

#include <sqlite3.h>

#include <vector>

#include "campaign_db.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/message_text.hpp"
#include "gransweep/run_outputs.hpp"
#include "results_view.hpp"
#include "run_dir_file.hpp"

namespace gransweep::runner {
namespace {

// The summary value a results column holds: the flat key of that name or, for
// "<object>_<key>" (energy_fraction_normal), summary[object][key].
const nlohmann::json* summary_value(const nlohmann::json& s, const std::string& column) {
  if (auto it = s.find(column); it != s.end()) return &*it;
  for (std::size_t cut = column.find('_'); cut != std::string::npos;
       cut = column.find('_', cut + 1)) {
    auto obj = s.find(column.substr(0, cut));
    if (obj == s.end() || !obj->is_object()) continue;
    auto it = obj->find(column.substr(cut + 1));
    if (it != obj->end()) return &*it;
  }
  return nullptr;
}

std::vector<std::string> result_columns(CampaignDb& db) {
  std::vector<std::string> out;
  Statement info(db.handle(), "SELECT name FROM pragma_table_info('results') ORDER BY cid");
  while (info.step()) out.push_back(info.column_text(0));
  return out;
}

std::string string_at(const nlohmann::json& j, const char* a, const char* b) {
  auto o = j.find(a);
  if (o == j.end() || !o->is_object()) return {};
  auto v = o->find(b);
  return v != o->end() && v->is_string() ? v->get<std::string>() : std::string();
}

}  // namespace

RunSummary read_summary(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / "summary.json";
  const std::string prefix = "summary.json missing or unreadable: ";
  RunSummary out;
  try {
    out.text = read_run_dir_file(path, kMaxSummaryBytes);
    out.json = parse_json_input(out.text);
  } catch (const RunDirFileError& e) {
    throw SummaryError(prefix + e.what());
  } catch (const InvalidInput& e) {  // nested too deep, a key twice, a NUL
    throw SummaryError(prefix + echoed(path.string()) + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw SummaryError(prefix + echoed(path.string()) + ": " + echoed(e.what()));
  }
  if (!out.json.is_object()) throw SummaryError(prefix + path.string() + ": not a JSON object");
  for (const char* key : {"kind", "particles", "wall_seconds", "provenance"}) {
    if (!out.json.contains(key)) {
      throw SummaryError(prefix + path.string() + ": no \"" + key + "\" (not a run summary)");
    }
  }
  // The files the run wrote must be there as it wrote them (a disk fault, a truncating
  // copy, a stray write would otherwise be ingested as a good result).
  if (const auto outputs = out.json.find("outputs"); outputs != out.json.end()) {
    const std::string problem = check_outputs(run_dir.string(), *outputs);
    if (!problem.empty()) throw SummaryError(problem + " (in " + run_dir.string() + ")");
  }
  return out;
}

void ingest_summary(CampaignDb& db, const std::string& job_hash, const std::string& scene_json,
                    const RunSummary& summary) {
  const nlohmann::json& s = summary.json;
  std::string cols, marks;
  const std::vector<std::string> columns = result_columns(db);
  for (const std::string& c : columns) {
    cols += (cols.empty() ? "" : ", ") + sql_identifier(c);  // names from the file's schema
    marks += marks.empty() ? "?" : ", ?";
  }
  // The job's scene from the database (strictly parsed by run_scene when the job was
  // planned); only specimen.seed is read, and nothing here recurses into it.
  nlohmann::json scene = nlohmann::json::parse(scene_json, nullptr, /*allow_exceptions=*/false);
  const nlohmann::json* seed = nullptr;
  if (scene.is_object() && scene.contains("specimen") && scene["specimen"].is_object() &&
      scene["specimen"].contains("seed")) {
    seed = &scene["specimen"]["seed"];
  }
  const std::string version = string_at(s, "provenance", "code_version");

  // A specimen job (dem-run --prepare-only) has no results row: it only becomes done.
  const bool specimen_job = s.value("kind", "") == "specimen";

  Transaction t(db);
  if (!specimen_job) {
    const std::string sql = "INSERT OR REPLACE INTO results(" + cols + ") VALUES (" + marks + ")";
    Statement insert(db.handle(), sql.c_str());
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const int pos = static_cast<int>(i) + 1;
      const std::string& c = columns[i];
      if (c == "job_hash") {
        insert.bind(pos, job_hash);
      } else if (c == "summary_json") {
        insert.bind(pos, summary.text);
      } else {
        const nlohmann::json* v = summary_value(s, c);
        if (v == nullptr || v->is_null() || v->is_object() || v->is_array()) {
          insert.bind_null(pos);
        } else if (v->is_string()) {
          insert.bind(pos, v->get<std::string>());
        } else if (v->is_boolean()) {
          insert.bind(pos, static_cast<long long>(v->get<bool>()));
        } else if (v->is_number_float()) {
          insert.bind_double(pos, v->get<double>());
        } else {
          insert.bind(pos, v->get<long long>());
        }
      }
    }
    insert.run();
  }
  {
    Statement prov(db.handle(),
                   "INSERT OR REPLACE INTO provenance(job_hash, code_version, compiler, host, "
                   "seed, wall_seconds) VALUES (?, ?, ?, ?, ?, ?)");
    prov.bind(1, job_hash);
    prov.bind(2, version);
    prov.bind(3, string_at(s, "provenance", "compiler"));
    prov.bind(4, string_at(s, "provenance", "host"));
    if (seed && seed->is_number_integer()) {
      prov.bind(5, seed->get<long long>());
    } else {
      prov.bind_null(5);
    }
    const auto wall = s.find("wall_seconds");
    if (wall != s.end() && wall->is_number()) {
      prov.bind_double(6, wall->get<double>());
    } else {
      prov.bind_null(6);
    }
    prov.run();
  }
  {
    Statement done(db.handle(),
                   "UPDATE jobs SET state = 'done', exit_code = 0, error = NULL, "
                   "finished = strftime('%Y-%m-%dT%H:%M:%SZ', 'now'), code_version = ? "
                   "WHERE hash = ?");
    done.bind(1, version).bind(2, job_hash);
    done.run();
  }
  t.commit();
}

}  // namespace gransweep::runner
