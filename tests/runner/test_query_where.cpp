// The --where parser of dem-sweep query, unit-tested: fragment text, bound values, and
// the position and wording of every rejection.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "where_parser.hpp"

namespace {

using gransweep::runner::parse_where;
using gransweep::runner::WhereClause;
using gransweep::runner::WhereError;
using gransweep::runner::WhereValue;

const std::vector<std::string> kKnown = {
    "campaign_id", "job_hash", "contact.mu_p", "contact.mu_r", "loading.shear_velocity",
    "mu_s_mean",   "regime",   "odd \"name\""};

WhereClause parse(const std::string& text) {
  return parse_where(text, kKnown);
}

// The 0-based position and the message of the rejection of text.
std::pair<std::size_t, std::string> rejection(const std::string& text) {
  try {
    parse(text);
  } catch (const WhereError& e) {
    return {e.position(), e.what()};
  }
  ADD_FAILURE() << "accepted: " << text;
  return {0, ""};
}

}  // namespace

TEST(WhereParser, ComparisonsAndBoundValues) {
  const WhereClause w = parse("contact.mu_p >= 0.4 and loading.shear_velocity < 1");
  EXPECT_EQ(w.sql, "\"contact.mu_p\" >= ? AND \"loading.shear_velocity\" < ?");
  ASSERT_EQ(w.values.size(), 2u);
  EXPECT_EQ(w.values[0], WhereValue(0.4));
  EXPECT_EQ(w.values[1], WhereValue(1LL));
}

TEST(WhereParser, EveryOperatorNormalised) {
  const WhereClause w = parse(
      "mu_s_mean = 1 AND mu_s_mean == 2 AND mu_s_mean != 3 AND mu_s_mean <> 4 AND "
      "mu_s_mean < 5 AND mu_s_mean <= 6 AND mu_s_mean > 7 AND mu_s_mean>=8");
  EXPECT_EQ(w.sql,
            "\"mu_s_mean\" = ? AND \"mu_s_mean\" = ? AND \"mu_s_mean\" != ? AND "
            "\"mu_s_mean\" != ? AND \"mu_s_mean\" < ? AND \"mu_s_mean\" <= ? AND "
            "\"mu_s_mean\" > ? AND \"mu_s_mean\" >= ?");
  ASSERT_EQ(w.values.size(), 8u);
  for (long long i = 0; i < 8; ++i) EXPECT_EQ(w.values[i], WhereValue(i + 1));
}

TEST(WhereParser, PrecedenceNotParenthesesInIsNull) {
  WhereClause w = parse("contact.mu_p = 0.1 or contact.mu_r = 0.4 AND NOT regime IS NULL");
  EXPECT_EQ(w.sql, "\"contact.mu_p\" = ? OR \"contact.mu_r\" = ? AND NOT \"regime\" IS NULL");

  w = parse("(contact.mu_p = 0.1 OR contact.mu_r = 0.4) and not (regime is not null)");
  EXPECT_EQ(w.sql,
            "(\"contact.mu_p\" = ? OR \"contact.mu_r\" = ?) AND NOT (\"regime\" IS NOT NULL)");
  ASSERT_EQ(w.values.size(), 2u);
  EXPECT_EQ(w.values[0], WhereValue(0.1));
  EXPECT_EQ(w.values[1], WhereValue(0.4));

  w = parse("contact.mu_p IN (0.1, 0.8,-2) OR regime in ('steady')");
  EXPECT_EQ(w.sql, "\"contact.mu_p\" IN (?, ?, ?) OR \"regime\" IN (?)");
  ASSERT_EQ(w.values.size(), 4u);
  EXPECT_EQ(w.values[0], WhereValue(0.1));
  EXPECT_EQ(w.values[1], WhereValue(0.8));
  EXPECT_EQ(w.values[2], WhereValue(-2LL));
  EXPECT_EQ(w.values[3], WhereValue(std::string("steady")));

  w = parse("NOT NOT ((mu_s_mean > 0))");
  EXPECT_EQ(w.sql, "NOT NOT ((\"mu_s_mean\" > ?))");
}

TEST(WhereParser, QuotedColumnsAndStrings) {
  // "..." names a column where a column is expected and is a string where a value is.
  const WhereClause w =
      parse(R"("contact.mu_p" > .5 AND regime = "it's" AND regime != 'say ''hi''' AND )"
            R"("odd ""name""" IS NULL)");
  EXPECT_EQ(w.sql,
            "\"contact.mu_p\" > ? AND \"regime\" = ? AND \"regime\" != ? AND "
            "\"odd \"\"name\"\"\" IS NULL");
  ASSERT_EQ(w.values.size(), 3u);
  EXPECT_EQ(w.values[0], WhereValue(0.5));
  EXPECT_EQ(w.values[1], WhereValue(std::string("it's")));
  EXPECT_EQ(w.values[2], WhereValue(std::string("say 'hi'")));
}

TEST(WhereParser, Numbers) {
  const WhereClause w = parse(
      "mu_s_mean > -1.5e-3 AND mu_s_mean < +2E2 AND campaign_id = 99999999999999999999 AND "
      "campaign_id = -7");
  ASSERT_EQ(w.values.size(), 4u);
  EXPECT_EQ(w.values[0], WhereValue(-1.5e-3));
  EXPECT_EQ(w.values[1], WhereValue(200.0));
  EXPECT_EQ(w.values[2], WhereValue(1e20));  // beyond int64: a double
  EXPECT_EQ(w.values[3], WhereValue(-7LL));
}

TEST(WhereParser, KeywordsAreCaseInsensitive) {
  EXPECT_EQ(parse("regime iS nOt NuLl oR mu_s_mean In (1) aNd NoT mu_s_mean = 2").sql,
            "\"regime\" IS NOT NULL OR \"mu_s_mean\" IN (?) AND NOT \"mu_s_mean\" = ?");
}

TEST(WhereParser, RejectsSqlInjection) {
  // The first problem in reading order is the one reported.
  auto r = rejection("1=1; DROP TABLE jobs");
  EXPECT_EQ(r.first, 0u);
  EXPECT_EQ(r.second, "at character 1: expected NOT, '(' or a column, found the number 1");

  r = rejection("mu_s_mean > 0; DROP TABLE jobs");
  EXPECT_EQ(r.first, 13u);
  EXPECT_NE(r.second.find("at character 14: a semicolon is not allowed"), std::string::npos)
      << r.second;

  r = rejection("mu_s_mean > 0 union select * from jobs");
  EXPECT_EQ(r.first, 14u);
  EXPECT_EQ(r.second,
            "at character 15: expected AND, OR or the end of the filter, found \"union\"");

  r = rejection("contact.mu_p = 0.1' OR '1'='1");
  EXPECT_EQ(r.first, 18u);
  EXPECT_NE(r.second.find("expected AND, OR or the end of the filter, found the string ' OR '"),
            std::string::npos)
      << r.second;

  r = rejection("mu_s_mean > 0 -- and the rest");
  EXPECT_EQ(r.first, 14u);
  EXPECT_NE(r.second.find("comments are not allowed"), std::string::npos);

  r = rejection("mu_s_mean > 0 /* x */");
  EXPECT_EQ(r.first, 14u);
  EXPECT_NE(r.second.find("comments are not allowed"), std::string::npos);

  r = rejection("abs(mu_s_mean) > 0");
  EXPECT_EQ(r.first, 0u);
  EXPECT_NE(r.second.find("function calls are not allowed"), std::string::npos);

  r = rejection("mu_s_mean > (SELECT 1)");
  EXPECT_EQ(r.first, 12u);
  EXPECT_NE(r.second.find("expected a value (a number or a quoted string), found \"(\""),
            std::string::npos)
      << r.second;

  r = rejection("1 = 1");
  EXPECT_EQ(r.first, 0u);
  EXPECT_NE(r.second.find("expected NOT, '(' or a column, found the number 1"), std::string::npos)
      << r.second;

  r = rejection("mu_s_mean > 0 OR sqlite_schema.name IS NULL");
  EXPECT_EQ(r.first, 17u);
  EXPECT_NE(r.second.find("unknown column \"sqlite_schema.name\""), std::string::npos);

  r = rejection("mu_s_mean || 'x' = 'x'");
  EXPECT_EQ(r.first, 10u);
  EXPECT_NE(r.second.find("unexpected character '|'"), std::string::npos);
}

TEST(WhereParser, RejectsMalformedFilters) {
  auto r = rejection("nope > 1");
  EXPECT_EQ(r.first, 0u);
  EXPECT_NE(
      r.second.find("unknown column \"nope\" (expected a known column: campaign_id, job_hash, "
                    "contact.mu_p, contact.mu_r, loading.shear_velocity, mu_s_mean, "
                    "regime, odd \"name\")"),
      std::string::npos)
      << r.second;

  r = rejection("");
  EXPECT_EQ(r.second, "at character 1: expected a condition, found the end of the filter");

  r = rejection("mu_s_mean >");
  EXPECT_EQ(r.first, 11u);
  EXPECT_NE(r.second.find("expected a value"), std::string::npos);

  r = rejection("mu_s_mean 3");
  EXPECT_EQ(r.first, 10u);
  EXPECT_NE(r.second.find("expected a comparison operator (=, ==, !=, <>, <, <=, >, >=), IS or "
                          "IN after the column \"mu_s_mean\", found the number 3"),
            std::string::npos)
      << r.second;

  r = rejection("mu_s_mean = NULL");
  EXPECT_EQ(r.first, 12u);
  EXPECT_NE(r.second.find("use IS NULL or IS NOT NULL"), std::string::npos);

  r = rejection("regime IS 'x'");
  EXPECT_EQ(r.first, 10u);
  EXPECT_NE(r.second.find("expected NULL or NOT NULL after IS"), std::string::npos);

  r = rejection("(mu_s_mean > 0");
  EXPECT_EQ(r.first, 14u);
  EXPECT_NE(r.second.find("expected AND, OR or ')' to close the '(' at character 1"),
            std::string::npos)
      << r.second;

  r = rejection("mu_s_mean > 0)");
  EXPECT_EQ(r.first, 13u);

  r = rejection("mu_s_mean IN ()");
  EXPECT_EQ(r.first, 14u);

  r = rejection("mu_s_mean IN (1 2)");
  EXPECT_NE(r.second.find("expected ',' or ')' in the IN list"), std::string::npos);

  r = rejection("mu_s_mean IN 1");
  EXPECT_NE(r.second.find("expected '(' after IN"), std::string::npos);

  r = rejection("regime = 'open");
  EXPECT_EQ(r.first, 9u);
  EXPECT_NE(r.second.find("unterminated string"), std::string::npos);

  r = rejection("mu_s_mean > 1e999");
  EXPECT_NE(r.second.find("out of range"), std::string::npos);

  r = rejection("mu_s_mean > 12abc");
  EXPECT_EQ(r.first, 14u);

  r = rejection("mu_s_mean > 0 AND");
  EXPECT_EQ(r.first, 17u);

  r = rejection("AND mu_s_mean > 0");
  EXPECT_NE(r.second.find("found the keyword AND"), std::string::npos);

  // Deep nesting is an error, not a stack overflow.
  r = rejection(std::string(1000, '(') + "mu_s_mean > 0" + std::string(1000, ')'));
  EXPECT_NE(r.second.find("nested too deeply"), std::string::npos);
  r = rejection(std::string(5000, 'N') + "x");  // one long unknown identifier, echoed cut
  EXPECT_NE(r.second.find("unknown column"), std::string::npos);
  EXPECT_LT(r.second.size(), 600u);
  // Longer texts are refused before any of that, at the limit.
  r = rejection(std::string(100000, '(') + "mu_s_mean > 0" + std::string(100000, ')'));
  EXPECT_EQ(r.first, 8192u);
  EXPECT_NE(r.second.find("characters long"), std::string::npos);
}
