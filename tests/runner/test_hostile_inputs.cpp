// Hostile inputs to dem-sweep (docs/reliability.md, "Hostile inputs"): each class is
// refused up front with the documented exit code and a bounded, printable message, and
// leaves the database as it was (or uncreated).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <random>
#include <string>
#include <vector>

#include "campaign_db.hpp"
#include "runner_test_support.hpp"
#include "serve_run_dir.hpp"

namespace {

using runner_test::Db;
using runner_test::dem_sweep;
using runner_test::read_file;
using runner_test::ScratchDir;
using runner_test::write_file;
namespace fs = std::filesystem;

const char* const kBase = runner_test::kSmallShearBase;

std::string deep_array(int levels) {
  return std::string(static_cast<std::size_t>(levels), '[') + "1" +
         std::string(static_cast<std::size_t>(levels), ']');
}

struct Submitted {
  runner_test::RunResult r;
  bool db_created;
};

Submitted submit_text(const ScratchDir& dir, const std::string& spec_text) {
  write_file(dir / "spec.json", spec_text);
  fs::remove(dir / "c.db");
  Submitted s;
  s.r = dem_sweep("submit " + runner_test::quoted((dir / "spec.json").string()) + " --db " +
                      runner_test::quoted((dir / "c.db").string()),
                  dir.path());
  s.db_created = fs::exists(dir / "c.db");
  return s;
}

// A campaign of the shear base over mu_p: its exit code (0 expected).
int submit_grid(const ScratchDir& dir, const std::string& mu_p_values) {
  return submit_text(dir, R"({"name":"grid","base":)" + std::string(kBase) +
                              R"(,"grid":{"/contact/mu_p":[)" + mu_p_values + "]}}")
      .r.exit_code;
}

// Every spec input that can nest: a grid value, a zip value, an inline base, a base file.
TEST(HostileInputs, DeepNestingInAnySpecInputExits2NamingThePointer) {
  ScratchDir dir;
  fs::create_directories(dir / "scenes");
  const std::string deep = deep_array(70000);  // 140 kB: crashed submit with SIGSEGV
  write_file(dir / "scenes" / "deep.json", R"({"kind":"simple_shear","x":)" + deep + "}");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"name":"g","base":)" + std::string(kBase) + R"(,"grid":{"/contact/mu_p":)" + deep + "}}",
       "error: /grid/~1contact~1mu_p/0/0/0"},
      {R"({"name":"z","base":)" + std::string(kBase) + R"(,"zip":{"/contact/mu_p":)" + deep + "}}",
       "error: /zip/~1contact~1mu_p/0/0/0"},
      {R"({"name":"i","base":{"kind":"simple_shear","x":)" + deep + "}}", "error: /base/x/0/0/0"},
      {R"({"name":"f","base":"scenes/deep.json"})", "error: /base: the base scene file \"" +
                                                        (dir / "scenes" / "deep.json").string() +
                                                        "\" is refused at /x/0/0/0"},
  };
  for (const auto& [text, start] : cases) {
    const Submitted s = submit_text(dir, text);
    EXPECT_EQ(s.r.exit_code, 2) << start << "\n" << s.r.err.substr(0, 500);
    EXPECT_EQ(s.r.err.rfind(start, 0), 0u) << s.r.err.substr(0, 500);
    EXPECT_NE(s.r.err.find("nested deeper than 64"), std::string::npos) << s.r.err.substr(0, 500);
    EXPECT_LT(s.r.err.size(), 2000u);
    EXPECT_FALSE(s.db_created);
  }
  // A pointer with more tokens than a scene may nest would build such a scene itself.
  std::string long_pointer;
  for (int i = 0; i < 70000; ++i) long_pointer += "/a";
  const Submitted s = submit_text(dir, R"({"name":"p","base":)" + std::string(kBase) +
                                           R"(,"grid":{")" + long_pointer + R"(":[1]}})");
  EXPECT_EQ(s.r.exit_code, 2) << s.r.err.substr(0, 500);
  EXPECT_NE(s.r.err.find("reference tokens, more than a scene may nest (64)"), std::string::npos)
      << s.r.err.substr(0, 500);
  EXPECT_LT(s.r.err.size(), 2000u);
}

TEST(HostileInputs, DuplicateKeysAndNulsExit2NamingThePointer) {
  ScratchDir dir;
  fs::create_directories(dir / "scenes");
  write_file(dir / "scenes" / "dup.json",
             R"({"kind":"simple_shear","contact":{"mu_p":0.1,"mu_p":0.5}})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"name":"a","name":"b","base":)" + std::string(kBase) + "}", "error: /name: the key"},
      {R"({"name":"a","base":{"kind":"simple_shear","contact":{"mu_p":0.1,"mu_p":0.2}}})",
       "error: /base/contact/mu_p: the key \"mu_p\" appears twice"},
      {R"({"name":"a","base":)" + std::string(kBase) +
           R"(,"grid":{"/contact/mu_p":[0.1],"/contact/mu_p":[0.2]}})",
       "error: /grid/~1contact~1mu_p: the key"},
      {R"({"name":"a","base":"scenes/dup.json"})", "error: /base: the base scene file \"" +
                                                       (dir / "scenes" / "dup.json").string() +
                                                       "\" is refused at /contact/mu_p: the key"},
      // A NUL would cut the path short: scenes/dup.json would be read.
      {R"({"name":"a","base":"scenes/dup.json\u0000.txt"})",
       "error: /base: a string holding a NUL character"},
  };
  for (const auto& [text, start] : cases) {
    const Submitted s = submit_text(dir, text);
    EXPECT_EQ(s.r.exit_code, 2) << start << "\n" << s.r.err;
    EXPECT_EQ(s.r.err.rfind(start, 0), 0u) << s.r.err;
    EXPECT_FALSE(s.db_created);
  }
}

// A 1 MB unknown key, or one with control characters, is echoed cut and escaped.
TEST(HostileInputs, EchoedValuesAreBoundedAndPrintable) {
  ScratchDir dir;
  const std::string key(1 << 20, 'k');
  Submitted s =
      submit_text(dir, R"({"name":"a","base":)" + std::string(kBase) + R"(,")" + key + R"(":1})");
  EXPECT_EQ(s.r.exit_code, 2);
  EXPECT_NE(s.r.err.find("unknown key"), std::string::npos) << s.r.err.substr(0, 300);
  EXPECT_LT(s.r.err.size(), 2000u);
  s = submit_text(dir, R"({"name":"a","base":)" + std::string(kBase) +
                           R"(,"grid":{"/contact/\u001b[2J\r":[1]}})");
  EXPECT_EQ(s.r.exit_code, 2);
  EXPECT_EQ(s.r.err.find('\x1b'), std::string::npos) << s.r.err;
  EXPECT_EQ(s.r.err.find('\r'), std::string::npos) << s.r.err;
  EXPECT_NE(s.r.err.find("\\x1b[2J\\r"), std::string::npos) << s.r.err;
}

// A spec's campaign name and swept pointers reach status and query: never raw.
TEST(HostileInputs, StatusAndQueryPrintNoControlCharacters) {
  ScratchDir dir;
  const std::string name = "evil\\u001b]0;title\\u0007\\r\\nfailed 000000000000: exit 2";
  const Submitted s = submit_text(dir, R"({"name":")" + name + R"(","base":)" + std::string(kBase) +
                                           R"(,"grid":{"/contact/mu_p":[0.1,0.2]}})");
  ASSERT_EQ(s.r.exit_code, 0) << s.r.err;
  const std::string db = " --db " + runner_test::quoted((dir / "c.db").string());
  for (const std::string command : {"status", "query", "query --format csv"}) {
    const auto r = dem_sweep(command + db, dir.path());
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    for (const char c : r.out) {
      EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << command << ": " << r.out;
    }
  }
  const auto r = dem_sweep("status" + db, dir.path());
  EXPECT_NE(r.out.find("\"evil\\x1b]0;title\\x07\\r\\nfailed 000000000000: exit 2\""),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("\nfailed"), std::string::npos) << r.out;  // no forged line
}

// SQLite refuses more than 1000 levels of expression and 2000 result columns; the filter
// and the column list are bounded before, with the position (never the generated SQL).
TEST(HostileInputs, QueryLimitsExit2WithThePosition) {
  ScratchDir dir;
  ASSERT_EQ(submit_grid(dir, "0.1,0.2"), 0);
  const std::string db = " --db " + runner_test::quoted((dir / "c.db").string());
  // 1000 flat AND terms (20 kB): refused with a position, never SQLite's "too large".
  std::string terms = "mu_s_mean > 0";
  for (int i = 1; i < 1000; ++i) {
    terms += " AND mu_s_mean > ";
    terms += std::to_string(i);
  }
  auto r = dem_sweep("query" + db + " --where " + runner_test::quoted(terms), dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("--where: at character "), std::string::npos) << r.err.substr(0, 500);
  EXPECT_LT(r.err.size(), 1000u);
  EXPECT_EQ(r.err.find("SELECT"), std::string::npos);
  // Each bound on its own: conditions, tokens, characters.
  const auto refused = [&](const std::string& where, const std::string& why) {
    const auto q = dem_sweep("query" + db + " --where " + runner_test::quoted(where), dir.path());
    EXPECT_EQ(q.exit_code, 2) << why << ": " << q.err.substr(0, 500);
    EXPECT_NE(q.err.find(why), std::string::npos) << q.err.substr(0, 500);
    EXPECT_EQ(q.err.find("SELECT"), std::string::npos);
  };
  std::string conditions = "mu_s_mean>0";
  for (int i = 1; i < 300; ++i) {
    conditions += " OR mu_s_mean>";
    conditions += std::to_string(i);
  }
  refused(conditions, "at character 4243: the filter has more than 256 conditions");
  std::string in = "mu_s_mean IN (0";
  for (int i = 1; i < 600; ++i) {
    in += ",";
    in += std::to_string(i);
  }
  refused(in + ")", "the filter has more than 1024 tokens");
  refused("mu_s_mean > " + std::string(9000, '1'),
          "at character 8193: the filter is 9012 characters long, more than the 8192");
  // At the bounds, SQLite takes them: 256 conditions.
  conditions = "mu_s_mean>0";
  for (int i = 1; i < 256; ++i) {
    conditions += " OR mu_s_mean>";
    conditions += std::to_string(i);
  }
  r = dem_sweep("query" + db + " --where " + runner_test::quoted(conditions), dir.path());
  EXPECT_EQ(r.exit_code, 0) << r.err.substr(0, 500);
  std::string columns = "a";  // 20,000 names (40 kB, one argument)
  for (int i = 1; i < 20000; ++i) columns += ",a";
  r = dem_sweep("query" + db + " --columns " + runner_test::quoted(columns), dir.path());
  EXPECT_EQ(r.exit_code, 2) << r.err.substr(0, 500);
  EXPECT_NE(r.err.find("--columns: more than 500 names (name 501"), std::string::npos)
      << r.err.substr(0, 500);
  EXPECT_EQ(r.err.find("SELECT"), std::string::npos);
}

TEST(HostileInputs, MissingDatabaseExits2ForEverySubcommand) {
  ScratchDir dir;
  const std::string db = " --db " + runner_test::quoted((dir / "none.db").string());
  for (const std::string command :
       {"status", "query", "run --quiet", "retry", "cancel --campaign 1"}) {
    const auto r = dem_sweep(command + db, dir.path());
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("no database at"), std::string::npos) << command << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "none.db")) << command;
  }
}

// status and query only read: no -wal or -shm file appears beside the database.
TEST(HostileInputs, ReadersCreateNoFilesBesideTheDatabase) {
  ScratchDir dir;
  ASSERT_EQ(submit_grid(dir, "0.1,0.2"), 0);
  ASSERT_FALSE(fs::exists(dir / "c.db-wal"));
  const std::string db = " --db " + runner_test::quoted((dir / "c.db").string());
  for (const std::string command : {"status", "query", "query --by-point"}) {
    const auto r = dem_sweep(command + db, dir.path());
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.db-wal")) << command;
    EXPECT_FALSE(fs::exists(dir / "c.db-shm")) << command;
  }
}

std::string bytes_of(const fs::path& p) {
  return read_file(p);
}

// 4 kB of random bytes over a page of the jobs table: every writing command refuses the
// file (exit 1, "damaged") and leaves it byte for byte as it was.
TEST(HostileInputs, DamagedDatabaseIsRefusedByEveryWriterAndLeftUnchanged) {
  ScratchDir dir;
  ASSERT_EQ(submit_grid(dir, "0.1,0.2,0.3,0.4,0.5,0.6"), 0);
  long long page = 0, page_size = 0;
  {
    Db db(dir / "c.db");
    page = db.scalar("SELECT rootpage FROM sqlite_schema WHERE name = 'jobs'");
    page_size = db.scalar("PRAGMA page_size");
  }
  ASSERT_GT(page, 1);
  std::string file = bytes_of(dir / "c.db");
  std::mt19937 rng(20);
  for (long long i = 0;
       i < 4096 && (page - 1) * page_size + i < static_cast<long long>(file.size()); ++i) {
    file[static_cast<std::size_t>((page - 1) * page_size + i)] = static_cast<char>(rng());
  }
  write_file(dir / "c.db", file);
  write_file(dir / "more.json", R"({"name":"m","base":)" + std::string(kBase) + "}");
  const std::string db = " --db " + runner_test::quoted((dir / "c.db").string());
  for (const std::string& command :
       {"submit " + runner_test::quoted((dir / "more.json").string()), std::string("run --quiet"),
        std::string("retry"), std::string("cancel --campaign 1")}) {
    const auto r = dem_sweep(command + db, dir.path());
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find("is damaged (PRAGMA quick_check: "), std::string::npos)
        << command << ": " << r.err;
    EXPECT_EQ(bytes_of(dir / "c.db"), file) << command;
  }
}

// An SQLite file of another program, whatever its user_version, is refused before
// anything is written: still in its journal mode, byte for byte the same.
TEST(HostileInputs, ForeignSqliteFileIsRefusedBeforeAnyChange) {
  ScratchDir dir;
  {
    Db db(dir / "other.db");
    db.exec(
        "CREATE TABLE notes(t TEXT); INSERT INTO notes VALUES ('mine'); "
        "PRAGMA user_version = 2");
  }
  const std::string before = bytes_of(dir / "other.db");
  write_file(dir / "s.json", R"({"name":"s","base":)" + std::string(kBase) + "}");
  const std::string db = " --db " + runner_test::quoted((dir / "other.db").string());
  for (const std::string& command :
       {"submit " + runner_test::quoted((dir / "s.json").string()), std::string("run --quiet"),
        std::string("retry"), std::string("status"), std::string("query")}) {
    const auto r = dem_sweep(command + db, dir.path());
    EXPECT_EQ(r.exit_code, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find("not a campaign database"), std::string::npos) << command << ": " << r.err;
    EXPECT_EQ(bytes_of(dir / "other.db"), before) << command;
    EXPECT_FALSE(fs::exists(dir / "other.db-wal")) << command;
  }
  Db check(dir / "other.db");
  EXPECT_EQ(check.text("PRAGMA journal_mode"), "delete");
}

// Upgrades only add what is missing: a database labelled older than its columns (here a
// current one relabelled 1 and 2) is upgraded, never "duplicate column name".
TEST(HostileInputs, RelabelledDatabaseIsUpgradedIdempotently) {
  for (const int label : {1, 2, 3}) {
    SCOPED_TRACE(label);
    ScratchDir dir;
    ASSERT_EQ(submit_grid(dir, "0.1,0.2"), 0);
    std::string columns;
    {
      Db db(dir / "c.db");
      columns = db.text("SELECT group_concat(name) FROM pragma_table_info('jobs')") + "|" +
                db.text("SELECT group_concat(name) FROM pragma_table_info('results')");
      db.exec("PRAGMA user_version = " + std::to_string(label));
    }
    write_file(dir / "more.json", R"({"name":"m","base":)" + std::string(kBase) +
                                      R"(,"grid":{"/contact/mu_p":[0.3]}})");
    const auto r = dem_sweep("submit " + runner_test::quoted((dir / "more.json").string()) +
                                 " --db " + runner_test::quoted((dir / "c.db").string()),
                             dir.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    Db db(dir / "c.db");
    EXPECT_EQ(db.scalar("PRAGMA user_version"), gransweep::runner::kSchemaVersion);
    EXPECT_EQ(db.text("SELECT group_concat(name) FROM pragma_table_info('jobs')") + "|" +
                  db.text("SELECT group_concat(name) FROM pragma_table_info('results')"),
              columns);
    EXPECT_EQ(db.scalar("SELECT count(*) FROM jobs WHERE role = 'run'"), 3);
  }
}

// dem-sweep serve shows a run directory's files only from <db>.runs/<hash> itself, and
// only its regular files: not a stored run_dir elsewhere, not a symlinked run dir, not a
// symlink, FIFO or directory inside it.
TEST(HostileInputs, ServedRunDirsAreTheRunnersOwnAndHoldOnlyRegularFiles) {
  using namespace gransweep::runner;
  ScratchDir dir;
  const std::string db = (dir / "c.db").string();
  const std::string hash(64, 'a'), other(64, 'b'), third(64, 'c');
  fs::create_directories(dir / "c.db.runs" / hash);
  write_file(dir / "c.db.runs" / hash / "summary.json", "{}");
  write_file(dir / "secret.txt", "secret");
  fs::create_symlink(dir / "secret.txt", dir / "c.db.runs" / hash / "link.txt");
  ASSERT_EQ(::mkfifo((dir / "c.db.runs" / hash / "fifo.log").c_str(), 0600), 0);
  fs::create_directories(dir / "c.db.runs" / hash / "sub");
  fs::create_directories(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", dir / "c.db.runs" / other);

  const auto served = served_run_dir(db, hash, "c.db.runs/" + hash);
  ASSERT_TRUE(served);
  const auto files = servable_files(*served);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].name, "summary.json");
  EXPECT_EQ(files[0].bytes, 2u);
  EXPECT_TRUE(is_servable_file(*served, "summary.json"));
  for (const char* name : {"link.txt", "fifo.log", "sub", "..", ".", "../secret.txt", ""})
    EXPECT_FALSE(is_servable_file(*served, name)) << name;

  EXPECT_FALSE(served_run_dir(db, other, "c.db.runs/" + other));         // a symlink
  EXPECT_FALSE(served_run_dir(db, hash, "c.db.runs/" + hash + "/.."));   // not <hash>
  EXPECT_FALSE(served_run_dir(db, hash, (dir / "elsewhere").string()));  // stored elsewhere
  EXPECT_FALSE(served_run_dir(db, third, "c.db.runs/" + third));         // missing
  EXPECT_FALSE(served_run_dir(db, "../" + hash, "c.db.runs/../" + hash));
}

}  // namespace
