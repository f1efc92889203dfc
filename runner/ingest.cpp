#include "ingest.hpp"

#include <sqlite3.h>

#include <vector>

#include "campaign_db.hpp"
#include "gransweep/errors.hpp"
#include "gransweep/message_text.hpp"
#include "result_columns.hpp"
#include "results_view.hpp"

namespace gransweep::runner {
namespace {

std::string string_at(const nlohmann::json& j, const char* a, const char* b) {
  auto o = j.find(a);
  if (o == j.end() || !o->is_object()) return {};
  auto v = o->find(b);
  return v != o->end() && v->is_string() ? v->get<std::string>() : std::string();
}

}  // namespace

void ingest_summary(CampaignDb& db, const std::string& job_hash, const std::string& scene_json,
                    const RunSummary& summary) {
  const nlohmann::json& s = summary.json;
  // The generated columns (result_columns.hpp), which CampaignDb::open has made sure the
  // table holds, after the job and the whole summary.
  const std::vector<ResultColumn>& columns = result_columns();
  std::string cols = "job_hash, summary_json", marks = "?, ?";
  for (const ResultColumn& c : columns) {
    cols += ", " + sql_identifier(c.name);
    marks += ", ?";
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
    insert.bind(1, job_hash).bind(2, summary.text);
    for (std::size_t i = 0; i < columns.size(); ++i)
      bind_result_value(insert, static_cast<int>(i) + 3, columns[i], s);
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
