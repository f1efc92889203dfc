// Fuzz target: the --where parser of dem-sweep query. Besides "only WhereError", it checks
// what the database relies on: one bound value per '?' and an error position inside the
// text.
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"
#include "where_parser.hpp"

namespace gransweep::fuzz {
namespace {

// As in tests/runner/test_query_where.cpp, with a name that needs quoting.
const std::vector<std::string> kKnown = {
    "campaign_id", "job_hash", "contact.mu_p", "contact.mu_r", "loading.shear_velocity",
    "mu_s_mean",   "regime",   "odd \"name\""};

// '?' outside the double-quoted identifiers (a column name may hold one).
std::size_t placeholders(const std::string& sql) {
  std::size_t n = 0;
  bool quoted = false;
  for (char c : sql) {
    if (c == '"') quoted = !quoted;
    if (c == '?' && !quoted) ++n;
  }
  return n;
}

}  // namespace

int where(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const runner::WhereClause clause = runner::parse_where(text, kKnown);
    if (placeholders(clause.sql) != clause.values.size()) {
      throw std::logic_error("where: " + std::to_string(clause.values.size()) +
                             " values for the placeholders of " + clause.sql);
    }
  } catch (const runner::WhereError& e) {
    if (e.position() > text.size()) {
      throw std::logic_error("WhereError position " + std::to_string(e.position()) +
                             " beyond the text (" + std::to_string(text.size()) + " bytes)");
    }
  }
  return 0;
}

}  // namespace gransweep::fuzz

GRANSWEEP_FUZZ_ENTRY(where)
