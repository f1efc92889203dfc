// The campaign database's numbered migrations (runner/migrations/, migration.hpp): a
// database of schema 1 as dem-sweep first made it is taken through all of them to the
// tables a new database has, keeping its values; each is recorded; and reapplying them
// all to the upgraded database changes nothing.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign_db.hpp"
#include "runner_test_support.hpp"

namespace {

using gransweep::runner::CampaignDb;
using gransweep::runner::kSchemaVersion;
using runner_test::Db;
using runner_test::ScratchDir;
namespace fs = std::filesystem;

// Every table's columns (name and type, sorted by name: upgrades append in their own
// order) and indexes, and every row of every table but the migrations' record.
std::string tables_and_rows(Db& db) {
  std::string out;
  for (const auto& table : db.rows("SELECT name FROM sqlite_schema WHERE type = 'table' AND "
                                   "name <> 'schema_migrations' ORDER BY name")) {
    const std::string& name = table[0];
    out += "table " + name + ":";
    for (const auto& c : db.rows("SELECT name, type, \"notnull\", dflt_value FROM "
                                 "pragma_table_info('" +
                                 name + "') ORDER BY name"))
      out += " " + c[0] + " " + c[1] + " " + c[2] + " " + c[3] + ";";
    out += "\n";
    for (const auto& row : db.rows("SELECT * FROM \"" + name + "\" ORDER BY 1"))
      for (const std::string& value : row) out += "  " + value + "\n";
  }
  for (const auto& index : db.rows("SELECT name FROM sqlite_schema WHERE type = 'index' AND "
                                   "sql IS NOT NULL ORDER BY name"))
    out += "index " + index[0] + "\n";
  return out;
}

// Only the tables' columns, for comparing with a new database (whose rows differ).
std::string columns_only(Db& db) {
  std::string out;
  for (const auto& table : db.rows("SELECT name FROM sqlite_schema WHERE type = 'table' ORDER "
                                   "BY name"))
    for (const auto& c :
         db.rows("SELECT name, type FROM pragma_table_info('" + table[0] + "') ORDER BY name"))
      out += table[0] + "." + c[0] + " " + c[1] + "\n";
  return out;
}

TEST(MigrationsTest, SchemaOneUpgradesThroughAllOfThemAndReapplyingChangesNothing) {
  ScratchDir dir;
  const fs::path path = dir / "old.db";
  const nlohmann::json summary = {{"kind", "simple_shear"},
                                  {"mu_s_mean", 0.1 + 0.2},
                                  {"mu_stored_sem", 1.0 / 3.0},
                                  {"energy_fraction", {{"normal", 0.25}}},
                                  {"energy", {{"dissipated", {{"normal", 2.0 / 7.0}}}}}};
  {
    Db db(path);
    db.exec(runner_test::read_file(std::string(GRANSWEEP_SOURCE_DIR) +
                                   "/tests/runner/fixtures/campaign_schema_1.sql"));
    db.exec("INSERT INTO campaigns VALUES (1, 'old', '{}', 'spec', '2026-01-01T00:00:00Z', 'v0')");
    db.exec("INSERT INTO jobs(hash, scene_json, state, run_dir) VALUES ('h', '{}', 'done', '" +
            (dir / "old.db.runs" / "h").string() + "')");
    db.exec("INSERT INTO campaign_jobs VALUES (1, 'h', '{}')");
    // Schema 1's fixed columns, one of them under its old name.
    db.exec(
        "INSERT INTO results(job_hash, mu_s_mean, energy_fraction_normal, summary_json) "
        "VALUES ('h', 0.5, 0.75, '" +
        summary.dump() + "')");
    ASSERT_EQ(db.scalar("PRAGMA user_version"), 1);
  }
  CampaignDb::open(path.string());  // a writing open upgrades

  Db db(path);
  EXPECT_EQ(db.scalar("PRAGMA user_version"), kSchemaVersion);
  // Each migration recorded once, in order.
  const auto records = db.rows("SELECT number, name FROM schema_migrations ORDER BY number");
  ASSERT_EQ(records.size(), static_cast<std::size_t>(kSchemaVersion - 1));
  for (std::size_t i = 0; i < records.size(); ++i) EXPECT_EQ(records[i][0], std::to_string(i + 2));
  EXPECT_EQ(records.front()[1], "0002_jobs_slurm_job");
  EXPECT_EQ(records.back()[1], "0006_relative_run_dirs");
  // Schema 2: the jobs columns, with the shared-specimen defaults for the old row.
  EXPECT_EQ(db.text("SELECT role || ' ' || coalesce(depends_on, 'null') || ' ' || "
                    "coalesce(slurm_job, 'null') FROM jobs"),
            "run null null");
  // Schema 5: the old column's own value under its new name; a new column from the summary.
  EXPECT_EQ(db.real("SELECT \"energy_fraction.normal\" FROM results"), 0.75);
  EXPECT_EQ(db.real("SELECT mu_s_mean FROM results"), 0.5);  // kept, not refilled
  EXPECT_EQ(db.real("SELECT mu_stored_sem FROM results"), 1.0 / 3.0);
  EXPECT_EQ(db.real("SELECT \"energy.dissipated.normal\" FROM results"), 2.0 / 7.0);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM pragma_table_info('results') WHERE name = "
                      "'energy_fraction_normal'"),
            0);
  // Schema 6: the run dir inside the database's directory is stored relative to it.
  EXPECT_EQ(db.text("SELECT run_dir FROM jobs"), "old.db.runs/h");
  EXPECT_EQ(db.text("PRAGMA integrity_check"), "ok");

  // The same columns as a new database, whatever order the upgrade appended them in.
  {
    CampaignDb::open((dir / "new.db").string());
    Db fresh(dir / "new.db");
    EXPECT_EQ(columns_only(db), columns_only(fresh));
    EXPECT_EQ(fresh.scalar("PRAGMA user_version"), kSchemaVersion);
    EXPECT_EQ(fresh.scalar("SELECT count(*) FROM schema_migrations"), kSchemaVersion - 1);
  }

  // Reapplied from schema 1, every migration runs again and changes nothing.
  const std::string upgraded = tables_and_rows(db);
  db.exec("PRAGMA user_version = 1");
  CampaignDb::open(path.string());
  EXPECT_EQ(db.scalar("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(tables_and_rows(db), upgraded);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM schema_migrations"), kSchemaVersion - 1);
}

}  // namespace
