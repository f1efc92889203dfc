// results_by_params and dem-sweep query, end to end: campaigns stored by the real
// `dem-sweep submit`, jobs completed by SQL (playing the part of the runner).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "campaign_db.hpp"
#include "query.hpp"
#include "result_columns.hpp"
#include "results_view.hpp"
#include "runner_test_support.hpp"

namespace {

using runner_test::dem_sweep;
using runner_test::quoted;
using runner_test::read_file;
using runner_test::ScratchDir;
using runner_test::write_file;
namespace fs = std::filesystem;
namespace rn = gransweep::runner;

const char* const kGrid =
    R"({"name":"grid","base":{"kind":"simple_shear","specimen":{"scale":0.03}},)"
    R"("grid":{"/contact/mu_p":[0.1,0.4,0.8],"/contact/mu_r":[0,0.4]}})";

class Db {
 public:
  explicit Db(const fs::path& path) {
    EXPECT_EQ(sqlite3_open(path.string().c_str(), &db_), SQLITE_OK);
    sqlite3_busy_timeout(db_, 5000);
  }
  ~Db() { sqlite3_close(db_); }
  sqlite3* handle() const { return db_; }
  std::string text(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK)
        << sql << ": " << sqlite3_errmsg(db_);
    std::string v;
    if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0)) {
      v = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    }
    sqlite3_finalize(s);
    return v;
  }
  // Every row, each column as text ("NULL" for NULL), joined by '|'.
  std::vector<std::string> rows(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK)
        << sql << ": " << sqlite3_errmsg(db_);
    std::vector<std::string> out;
    while (s && sqlite3_step(s) == SQLITE_ROW) {
      std::string row;
      for (int i = 0; i < sqlite3_column_count(s); ++i) {
        const auto* t = sqlite3_column_text(s, i);
        if (i) row += '|';
        row += t ? reinterpret_cast<const char*>(t) : "NULL";
      }
      out.push_back(row);
    }
    sqlite3_finalize(s);
    return out;
  }
  void exec(const std::string& sql) {
    char* message = nullptr;
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message), SQLITE_OK)
        << sql << ": " << (message ? message : "");
    sqlite3_free(message);
  }

  // The job of campaign 1 with these swept values.
  std::string job(const std::string& mu_p, const std::string& mu_r) {
    return text(
        "SELECT job_hash FROM campaign_jobs WHERE campaign_id = 1 AND "
        "json_extract(params_json, '$.\"/contact/mu_p\"') = " +
        mu_p + " AND json_extract(params_json, '$.\"/contact/mu_r\"') = " + mu_r);
  }
  // Marks a job done with a results row (columns and SQL values as written).
  void complete(const std::string& hash, const std::string& columns, const std::string& values) {
    ASSERT_EQ(hash.size(), 64u);
    exec("UPDATE jobs SET state = 'done', code_version = '" + std::string(rn::code_version()) +
         "' WHERE hash = '" + hash + "'");
    exec("INSERT INTO results(job_hash, " + columns + ") VALUES ('" + hash + "', " + values + ")");
  }

 private:
  sqlite3* db_ = nullptr;
};

class QueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    write_file(dir_ / "grid.json", kGrid);
    const auto r = dem_sweep(submit_args("grid.json"), dir_.path());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  std::string submit_args(const std::string& spec) {
    return "submit " + quoted((dir_ / spec).string()) + " --db " + db_arg();
  }
  std::string db_arg() { return quoted(db_path().string()); }
  fs::path db_path() { return dir_ / "c.db"; }
  runner_test::RunResult query(const std::string& args) {
    return dem_sweep("query --db " + db_arg() + " " + args, dir_.path());
  }
  // The two-row case: (0.1, 0) and (0.4, 0.4) done.
  void complete_two() {
    Db db(db_path());
    db.complete(db.job("0.1", "0"), "mu_s_mean, mu_e_mean, regime", "0.25, 0.125, 'steady'");
    db.complete(db.job("0.4", "0.4"), "mu_s_mean, mu_e_mean, regime", "0.3125, NULL, 'a, \"b\"'");
  }
  // All six done: mu_s_mean = mu_p + mu_r / 10, regime NULL where mu_r = 0.4.
  void complete_all() {
    Db db(db_path());
    for (const char* p : {"0.1", "0.4", "0.8"}) {
      for (const char* r : {"0", "0.4"}) {
        const std::string regime = std::string(r) == "0" ? "'steady'" : "NULL";
        db.complete(db.job(p, r), "mu_s_mean, regime",
                    std::string(p) + " + " + r + " / 10.0, " + regime);
      }
    }
  }
  // The (mu_p, mu_r) pairs a --where selects, in output order, as "mu_p/mu_r".
  std::vector<std::string> selected(const std::string& where) {
    const auto r =
        query("--format csv --columns contact.mu_p,contact.mu_r --where " + quoted(where));
    EXPECT_EQ(r.exit_code, 0) << where << ": " << r.err;
    std::vector<std::string> out;
    std::istringstream lines(r.out);
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) {
      line[line.find(',')] = '/';
      out.push_back(line);
    }
    return out;
  }

  ScratchDir dir_;
};

using Rows = std::vector<std::string>;

}  // namespace

TEST_F(QueryTest, ViewHasParameterColumnsAndOneRowPerDoneJob) {
  Db db(db_path());
  // Generated at submit, with no row yet (no job is done).
  EXPECT_EQ(db.rows("SELECT count(*) FROM results_by_params"), Rows{"0"});
  std::vector<std::string> names;
  for (const std::string& row :
       db.rows("SELECT name FROM pragma_table_info('results_by_params')")) {
    names.push_back(row);
  }
  ASSERT_GE(names.size(), 5u);
  EXPECT_EQ(names[0], "campaign_id");
  EXPECT_EQ(names[1], "job_hash");
  EXPECT_EQ(names[2], "contact.mu_p");
  EXPECT_EQ(names[3], "contact.mu_r");
  // Every generated results column follows, in the summary schema's order.
  Rows generated;
  for (const auto& c : gransweep::runner::result_columns()) generated.push_back(c.name);
  EXPECT_EQ(Rows(names.begin() + 4, names.end()), generated);

  complete_all();
  db.exec("UPDATE jobs SET state = 'failed' WHERE hash = '" + db.job("0.8", "0.4") + "'");
  EXPECT_EQ(db.rows("SELECT campaign_id, \"contact.mu_p\", \"contact.mu_r\", mu_s_mean, regime, "
                    "job_hash = (SELECT hash FROM jobs WHERE hash = job_hash) "
                    "FROM results_by_params ORDER BY 2, 3"),
            (Rows{"1|0.1|0|0.1|steady|1", "1|0.1|0.4|0.14|NULL|1", "1|0.4|0|0.4|steady|1",
                  "1|0.4|0.4|0.44|NULL|1", "1|0.8|0|0.8|steady|1"}));
  // Per job: the parameters are the job's own.
  EXPECT_EQ(db.text("SELECT job_hash FROM results_by_params WHERE \"contact.mu_p\" = 0.4 AND "
                    "\"contact.mu_r\" = 0"),
            db.job("0.4", "0"));
}

TEST_F(QueryTest, ViewGrowsWithNewParametersAndCampaigns) {
  complete_two();
  write_file(dir_ / "more.json",
             R"({"name":"more","base":{"kind":"simple_shear","specimen":{"scale":0.03}},)"
             R"("grid":{"/contact/mu_p":[0.1],"/loading/shear_velocity":[0.05]},"repeats":2})");
  auto r = dem_sweep(submit_args("more.json"), dir_.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Db db(db_path());
  const Rows names = db.rows("SELECT name FROM pragma_table_info('results_by_params') LIMIT 6");
  EXPECT_EQ(names, (Rows{"campaign_id", "job_hash", "contact.mu_p", "contact.mu_r",
                         "loading.shear_velocity", "specimen.seed"}));
  for (const std::string& hash :
       db.rows("SELECT job_hash FROM campaign_jobs WHERE campaign_id = 2")) {
    db.complete(hash, "mu_s_mean", "0.5");
  }
  EXPECT_EQ(db.rows("SELECT campaign_id, \"contact.mu_p\", \"contact.mu_r\", "
                    "\"loading.shear_velocity\", \"specimen.seed\", mu_s_mean "
                    "FROM results_by_params ORDER BY 1, 2, 3, 5"),
            // A campaign that does not sweep a parameter shows its runs' own value (the
            // defaults: shear_velocity 0.1, seed 1, mu_r 0.4), never NULL.
            (Rows{"1|0.1|0|0.1|1|0.25", "1|0.4|0.4|0.1|1|0.3125", "2|0.1|0.4|0.05|1|0.5",
                  "2|0.1|0.4|0.05|2|0.5"}));
  // --campaign narrows to one campaign.
  r = query("--campaign 2 --format csv --columns campaign_id,specimen.seed,mu_s_mean");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "campaign_id,specimen.seed,mu_s_mean\n2,1,0.5\n2,2,0.5\n");
  r = query("--campaign 7");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no campaign 7"), std::string::npos) << r.err;
}

TEST_F(QueryTest, TableCsvJsonExactOutput) {
  complete_two();
  const std::string columns =
      "--columns campaign_id,contact.mu_p,contact.mu_r,mu_s_mean,mu_e_mean,regime";
  auto r = query(columns);  // table is the default
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "campaign_id  contact.mu_p  contact.mu_r  mu_s_mean  mu_e_mean  regime\n"
            "-----------  ------------  ------------  ---------  ---------  ------\n"
            "          1           0.1             0       0.25      0.125  steady\n"
            "          1           0.4           0.4     0.3125             a, \"b\"\n");
  r = query(columns + " --format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "campaign_id,contact.mu_p,contact.mu_r,mu_s_mean,mu_e_mean,regime\n"
            "1,0.1,0,0.25,0.125,steady\n"
            "1,0.4,0.4,0.3125,,\"a, \"\"b\"\"\"\n");
  r = query(columns + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "[\n"
            "  {\"campaign_id\":1,\"contact.mu_p\":0.1,\"contact.mu_r\":0,\"mu_s_mean\":0.25,"
            "\"mu_e_mean\":0.125,\"regime\":\"steady\"},\n"
            "  {\"campaign_id\":1,\"contact.mu_p\":0.4,\"contact.mu_r\":0.4,\"mu_s_mean\":0.3125,"
            "\"mu_e_mean\":null,\"regime\":\"a, \\\"b\\\"\"}\n"
            "]\n");
  const auto parsed = nlohmann::json::parse(r.out);
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_TRUE(parsed[1]["mu_e_mean"].is_null());
  EXPECT_TRUE(parsed[0]["contact.mu_r"].is_number_integer());

  // No rows: the header alone, or an empty array.
  r = query(columns + " --where 'mu_s_mean > 1'");
  EXPECT_EQ(r.out,
            "campaign_id  contact.mu_p  contact.mu_r  mu_s_mean  mu_e_mean  regime\n"
            "-----------  ------------  ------------  ---------  ---------  ------\n");
  r = query(columns + " --where 'mu_s_mean > 1' --format json");
  EXPECT_EQ(r.out, "[]\n");
  r = query("--format xml");
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(QueryTest, DefaultColumnsAreTheWholeView) {
  complete_two();
  auto r = query("--format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::ordered_json::parse(r.out);
  ASSERT_EQ(rows.size(), 2u);
  Db db(db_path());
  const Rows names = db.rows("SELECT name FROM pragma_table_info('results_by_params')");
  std::vector<std::string> keys;
  for (const auto& item : rows[0].items()) keys.push_back(item.key());
  EXPECT_EQ(keys, names);
  EXPECT_EQ(rows[0]["job_hash"], db.job("0.1", "0"));
  EXPECT_EQ(rows[1]["job_hash"], db.job("0.4", "0.4"));
  EXPECT_FALSE(rows[0].contains("summary_json"));

  r = query("--format csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string header;
  for (const std::string& n : names) header += (header.empty() ? "" : ",") + n;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), header);

  r = query("");  // table
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, 13), "campaign_id  ");
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);
}

TEST_F(QueryTest, WhereFilters) {
  complete_all();
  EXPECT_EQ(selected("contact.mu_p >= 0.4 and contact.mu_r < 0.1"), (Rows{"0.4/0", "0.8/0"}));
  EXPECT_EQ(selected("contact.mu_p = 0.1 OR contact.mu_r = 0.4 AND contact.mu_p = 0.8"),
            (Rows{"0.1/0", "0.1/0.4", "0.8/0.4"}));
  EXPECT_EQ(selected("(contact.mu_p = 0.1 OR contact.mu_r = 0.4) AND contact.mu_p = 0.8"),
            (Rows{"0.8/0.4"}));
  EXPECT_EQ(selected("NOT contact.mu_p IN (0.1, 0.8)"), (Rows{"0.4/0", "0.4/0.4"}));
  EXPECT_EQ(selected("not (contact.mu_p in (0.1) or contact.mu_r == 0)"),
            (Rows{"0.4/0.4", "0.8/0.4"}));
  EXPECT_EQ(selected("regime IS NULL"), (Rows{"0.1/0.4", "0.4/0.4", "0.8/0.4"}));
  EXPECT_EQ(selected("regime is not null and mu_s_mean > 0.35"), (Rows{"0.4/0", "0.8/0"}));
  EXPECT_EQ(selected("\"contact.mu_p\" <> 0.4 AND regime = \"steady\""), (Rows{"0.1/0", "0.8/0"}));
  EXPECT_EQ(selected("mu_s_mean >= 0.44 and mu_s_mean <= 0.8"), (Rows{"0.4/0.4", "0.8/0"}));
  EXPECT_EQ(selected("regime in ('steady', 'other') and contact.mu_p != 0.1"),
            (Rows{"0.4/0", "0.8/0"}));
  EXPECT_EQ(selected("campaign_id = 1 AND contact.mu_p = 0.1"), (Rows{"0.1/0", "0.1/0.4"}));
}

TEST_F(QueryTest, SqlInWhereIsRejectedAndTheDatabaseUnchanged) {
  complete_two();
  const std::string before = read_file(db_path());
  for (const std::string& where :
       {std::string("1=1; DROP TABLE jobs"), std::string("mu_s_mean > 0; DROP TABLE jobs"),
        std::string("mu_s_mean > 0 union select hash, 1 from jobs"),
        std::string("mu_s_mean > 0) OR (1 = 1"), std::string("mu_s_mean > 0 -- x"),
        std::string("contact.mu_p = 0.1' OR '1'='1"), std::string("abs(mu_s_mean) > 0"),
        std::string("mu_s_mean > (SELECT count(*) FROM jobs)"),
        std::string("\"x\"; DELETE FROM jobs; --\" = 1")}) {
    const auto r = query("--where " + quoted(where));
    EXPECT_EQ(r.exit_code, 2) << where;
    EXPECT_EQ(r.out, "") << where;
    EXPECT_NE(r.err.find("error: --where: at character "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("expected"), std::string::npos) << r.err;  // what was expected
  }
  // The message shows the filter with a caret under the position.
  const auto r = query("--where " + quoted("mu_s_mean > 0; DROP TABLE jobs"));
  EXPECT_EQ(r.err,
            "error: --where: at character 14: a semicolon is not allowed: the filter is a single "
            "condition (expected a column, a number, a quoted string, an operator, a "
            "parenthesis, a comma, AND, OR, NOT, IS, NULL or IN)\n"
            "  mu_s_mean > 0; DROP TABLE jobs\n"
            "               ^\n");
  EXPECT_EQ(read_file(db_path()), before);
  Db db(db_path());
  EXPECT_EQ(db.rows("SELECT count(*) FROM jobs WHERE role = 'run'"), Rows{"6"});
  EXPECT_EQ(db.rows("SELECT count(*) FROM results_by_params"), Rows{"2"});
  EXPECT_EQ(db.rows("PRAGMA integrity_check"), Rows{"ok"});
}

TEST_F(QueryTest, UnknownColumnsAndColumnSubset) {
  complete_two();
  auto r = query("--columns mu_s_mean,nope");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("error: --columns: unknown column \"nope\" (known columns: campaign_id, "
                       "job_hash, contact.mu_p, contact.mu_r, kind, particles, "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("summary_json"), std::string::npos);
  r = query("--columns summary_json");
  EXPECT_EQ(r.exit_code, 2);
  r = query("--columns 'mu_s_mean,,regime'");
  EXPECT_EQ(r.exit_code, 2);
  r = query("--where 'mu_p > 0'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(
      r.err.find("at character 1: unknown column \"mu_p\" (expected a known column: campaign_id, "),
      std::string::npos)
      << r.err;

  r = query("--format csv --columns ' regime , contact.mu_p,regime'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(
      r.out,
      "regime,contact.mu_p,regime\nsteady,0.1,steady\n\"a, \"\"b\"\"\",0.4,\"a, \"\"b\"\"\"\n");
}

TEST_F(QueryTest, ReadOnlyDatabase) {
  complete_two();
  const std::string before = read_file(db_path());
  fs::permissions(db_path(),
                  fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  auto r = query("--format csv --columns contact.mu_p,mu_s_mean");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "contact.mu_p,mu_s_mean\n0.1,0.25\n0.4,0.3125\n");
  if (::geteuid() != 0) {
    // The file mode is enforced: no writer could open it.
    sqlite3* raw = nullptr;
    sqlite3_open_v2(db_path().string().c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
    EXPECT_NE(sqlite3_exec(raw, "CREATE TABLE t(x)", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(raw);
  }
  // Whoever runs it (root ignores file modes), query's connection is read-only itself.
  {
    rn::CampaignDb db = rn::open_query_db(db_path().string());
    EXPECT_EQ(sqlite3_db_readonly(db.handle(), "main"), 1);
    EXPECT_THROW(db.exec("CREATE TABLE t(x)"), rn::DbError);
    EXPECT_THROW(db.exec("DELETE FROM jobs"), rn::DbError);
    EXPECT_THROW(rn::refresh_results_view(db.handle()), rn::DbError);
    rn::QueryOptions o;
    o.columns = {"mu_s_mean"};
    EXPECT_EQ(rn::run_query(db.handle(), o).rows.size(), 2u);
  }
  fs::permissions(db_path(), fs::perms::owner_write, fs::perm_options::add);
  EXPECT_EQ(read_file(db_path()), before);
  Db db(db_path());
  EXPECT_EQ(db.rows("SELECT count(*) FROM jobs WHERE role = 'run'"), Rows{"6"});
}

TEST_F(QueryTest, DatabaseWithoutTheViewIsStillQueried) {
  complete_two();
  {
    Db db(db_path());
    db.exec("DROP VIEW results_by_params");
  }
  auto r = query(
      "--format csv --columns contact.mu_p,contact.mu_r,mu_s_mean --where 'contact.mu_r > 0'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "contact.mu_p,contact.mu_r,mu_s_mean\n0.4,0.4,0.3125\n");
  {
    Db db(db_path());
    EXPECT_EQ(db.rows("SELECT count(*) FROM sqlite_schema WHERE name = 'results_by_params'"),
              Rows{"0"});  // the read-only query did not create it
    rn::refresh_results_view(db.handle());
    EXPECT_EQ(db.rows("SELECT count(*) FROM results_by_params"), Rows{"2"});
  }
}

TEST(ResultsView, ParamColumnNames) {
  EXPECT_EQ(rn::param_column_name("/contact/mu_p"), "contact.mu_p");
  EXPECT_EQ(rn::param_column_name("/loading/shear_velocity"), "loading.shear_velocity");
  EXPECT_EQ(rn::param_column_name("/specimen/fractions/0/count"), "specimen.fractions.0.count");
  EXPECT_EQ(rn::param_column_name("/a~1b/c~0d/~01"), "a/b.c~d.~1");
  EXPECT_EQ(rn::sql_identifier("a\"b"), "\"a\"\"b\"");
  EXPECT_EQ(rn::sql_literal("it's"), "'it''s'");
}
