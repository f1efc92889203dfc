// The results columns generated from summary.schema.json (runner/result_columns.hpp): every
// scalar of a summary is a column by its dotted path, ingest fills them, and a database
// that lacks a column (an older schema, or a statistic new to the summary) gets it appended
// and filled from each stored summary_json, exactly.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "campaign_db.hpp"
#include "ingest.hpp"
#include "result_columns.hpp"
#include "runner_test_support.hpp"

namespace {

using gransweep::runner::CampaignDb;
using gransweep::runner::result_columns;
using runner_test::Db;
using runner_test::ScratchDir;

const gransweep::runner::ResultColumn* column(const std::string& name) {
  for (const auto& c : result_columns())
    if (c.name == name) return &c;
  return nullptr;
}

// A summary with values that a double round trip would show: 0.1 + 0.2 is not 0.3.
nlohmann::json summary() {
  return {{"kind", "simple_shear"},
          {"particles", 525},
          {"wall_seconds", 1.5},
          {"provenance", {{"code_version", "v"}, {"compiler", "c"}, {"host", "h"}}},
          {"mu_stored_sem", 0.1 + 0.2},
          {"sigma_n_max_rel_deviation", 1.0 / 3.0},
          {"mu_s_sem_plateau", true},
          {"energy", {{"dissipated", {{"normal", 2.0 / 7.0}}}}},
          {"energy_fraction", {{"normal", 0.7129}}}};
}

TEST(ResultColumns, EveryScalarOfTheSummarySchemaIsAColumnByItsDottedPath) {
  for (const char* name :
       {"mu_s_mean", "mu_stored_sem", "sigma_n_max_rel_deviation", "energy.dissipated.normal",
        "energy_fraction.rolling", "energy_fraction_eq20.twisting", "regime", "particles"})
    EXPECT_NE(column(name), nullptr) << name;
  EXPECT_EQ(column("particles")->sql_type, "INTEGER");
  EXPECT_EQ(column("mu_s_sem_plateau")->sql_type, "INTEGER");  // a boolean
  EXPECT_EQ(column("regime")->sql_type, "TEXT");
  EXPECT_EQ(column("energy.dissipated.normal")->sql_type, "REAL");
  for (const auto& c : result_columns()) {
    EXPECT_NE(c.path.front(), "provenance") << c.name;  // its own table
    EXPECT_NE(c.path.front(), "outputs") << c.name;
  }
  // Arrays and open maps stay in summary_json.
  for (const char* name : {"cycles", "warnings", "steady_window", "final_particles"})
    EXPECT_EQ(column(name), nullptr) << name;
}

TEST(ResultColumns, IngestFillsThemAndAnOlderDatabaseGetsThemFromItsSummaries) {
  ScratchDir dir;
  const std::string path = (dir / "c.db").string();
  const nlohmann::json s = summary();
  {
    CampaignDb db = CampaignDb::open(path);
    db.exec("INSERT INTO jobs(hash, scene_json) VALUES ('h', '{}')");
    gransweep::runner::ingest_summary(db, "h", "{}", {s, s.dump()});
  }
  {
    Db db(dir / "c.db");
    EXPECT_EQ(db.real("SELECT mu_stored_sem FROM results"), 0.1 + 0.2);
    EXPECT_EQ(db.real("SELECT \"energy.dissipated.normal\" FROM results"), 2.0 / 7.0);
    EXPECT_EQ(db.scalar("SELECT mu_s_sem_plateau FROM results"), 1);
    EXPECT_EQ(db.scalar("SELECT mu_s_mean IS NULL FROM results"), 1);  // not in this summary
    // Make it a schema-4 file: the old name of a renamed column, and two statistics it
    // did not have yet.
    db.exec("DROP VIEW IF EXISTS results_by_params");
    db.exec("DROP VIEW IF EXISTS results_by_point");
    db.exec(
        "ALTER TABLE results RENAME COLUMN \"energy_fraction.normal\" TO energy_fraction_normal");
    db.exec("ALTER TABLE results DROP COLUMN \"energy.dissipated.normal\"");
    db.exec("ALTER TABLE results DROP COLUMN sigma_n_max_rel_deviation");
    db.exec("PRAGMA user_version = 4");
  }
  {
    Db db(dir / "c.db");  // a reader does not upgrade
    EXPECT_EQ(db.scalar("SELECT count(*) FROM pragma_table_info('results') WHERE name = "
                        "'sigma_n_max_rel_deviation'"),
              0);
  }
  CampaignDb::open(path);  // the first writer upgrades
  Db db(dir / "c.db");
  EXPECT_EQ(db.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
  EXPECT_EQ(db.real("SELECT \"energy.dissipated.normal\" FROM results"), 2.0 / 7.0);
  EXPECT_EQ(db.real("SELECT sigma_n_max_rel_deviation FROM results"), 1.0 / 3.0);
  EXPECT_EQ(db.real("SELECT \"energy_fraction.normal\" FROM results"), 0.7129);
  EXPECT_EQ(db.scalar("SELECT count(*) FROM pragma_table_info('results') WHERE name = "
                      "'energy_fraction_normal'"),
            0);
  std::set<std::string> have;
  for (const auto& row : db.rows("SELECT name FROM pragma_table_info('results')"))
    have.insert(row.at(0));
  for (const auto& c : result_columns()) EXPECT_TRUE(have.count(c.name)) << c.name;
  CampaignDb::open(path);  // idempotent
  EXPECT_EQ(db.real("SELECT sigma_n_max_rel_deviation FROM results"), 1.0 / 3.0);
}

}  // namespace
