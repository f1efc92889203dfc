// The --where filter of dem-sweep query: a tiny boolean language over the known columns,
// parsed by recursive descent into an SQL fragment with quoted identifiers and '?'
// placeholders, plus the values to bind. The user's text is never pasted into SQL.
//
//   expr   := term (OR term)*
//   term   := factor (AND factor)*
//   factor := NOT factor
//           | '(' expr ')'
//           | column op value
//           | column IS [NOT] NULL
//           | column IN '(' value (',' value)* ')'
//   op     := = | == | != | <> | < | <= | > | >=
//   value  := number | 'string' | "string"        (a quote inside is doubled)
//   column := bare identifier [A-Za-z_][A-Za-z0-9_.]*, or "double quoted" (a known column
//             of results_by_params; in a value position "..." is a string)
//
// Keywords (AND, OR, NOT, IS, NULL, IN) are case-insensitive. Anything else (a semicolon,
// a comment, a function call, UNION, an unknown column, ...) is a WhereError naming the
// position and what was expected.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace gransweep::runner {

// Longest filter text; a filter also has at most 1024 tokens, 256 conditions and 64 levels
// of nesting (parentheses, NOT), each refused with its position (where_parser.cpp).
constexpr std::size_t kMaxWhereChars = 8192;

using WhereValue = std::variant<long long, double, std::string>;

struct WhereClause {
  std::string sql;                 // e.g. ("contact.mu_p" >= ? AND "regime" = ?)
  std::vector<WhereValue> values;  // bound to the '?' in order
};

class WhereError : public std::runtime_error {
 public:
  // position: 0-based offset into the filter text; the message says "at character N"
  // with N = position + 1.
  WhereError(std::size_t position, const std::string& message);
  std::size_t position() const { return position_; }

 private:
  std::size_t position_;
};

// Throws WhereError.
WhereClause parse_where(const std::string& text, const std::vector<std::string>& known_columns);

}  // namespace gransweep::runner
