#include "where_parser.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <deque>
#include <system_error>

#include "gransweep/message_text.hpp"

namespace gransweep::runner {
namespace {

constexpr int kMaxDepth = 64;
// The size of a filter, bounded in three ways: SQLite refuses an expression deeper than
// 1000 (a flat chain of ANDs nests one level per term), and each token and condition
// costs parsing and binding.
constexpr std::size_t kMaxChars = kMaxWhereChars;
constexpr std::size_t kMaxTokens = 1024;
constexpr std::size_t kMaxConditions = 256;
constexpr const char* kExpectedToken =
    "expected a column, a number, a quoted string, an operator, a parenthesis, a comma, AND, "
    "OR, NOT, IS, NULL or IN";

enum class Kind {
  kIdent,
  kDoubleQuoted,
  kSingleQuoted,
  kNumber,
  kOp,
  kLParen,
  kRParen,
  kComma,
  kEnd
};

struct Token {
  Kind kind = Kind::kEnd;
  std::string text;   // as written
  std::string value;  // a quoted token unquoted; an operator normalised
  std::size_t pos = 0;
};

bool ident_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.';
}
bool digit(char c) {
  return c >= '0' && c <= '9';
}

std::string show_char(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "'";
  static const char* const hex = "0123456789abcdef";
  return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

// Reads one token at a time, so the first problem in reading order is the one reported.
class Lexer {
 public:
  explicit Lexer(const std::string& text) : s(text) {}
  Token next();

 private:
  const std::string& s;
  std::size_t i = 0;
};

Token Lexer::next() {
  const std::size_t n = s.size();
  {
    while (i < n && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    Token t;
    t.pos = i;
    if (i == n) return t;
    const char c = s[i];
    const char next = i + 1 < n ? s[i + 1] : '\0';
    if (ident_start(c)) {
      std::size_t j = i + 1;
      while (j < n && ident_char(s[j])) ++j;
      t.kind = Kind::kIdent;
      t.text = t.value = s.substr(i, j - i);
      i = j;
    } else if (digit(c) || (c == '.' && digit(next)) ||
               ((c == '-' || c == '+') &&
                (digit(next) || (next == '.' && i + 2 < n && digit(s[i + 2]))))) {
      std::size_t j = i;
      if (s[j] == '-' || s[j] == '+') ++j;
      while (j < n && digit(s[j])) ++j;
      if (j < n && s[j] == '.') {
        ++j;
        while (j < n && digit(s[j])) ++j;
      }
      if (j < n && (s[j] == 'e' || s[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < n && (s[k] == '+' || s[k] == '-')) ++k;
        if (k < n && digit(s[k])) {
          while (k < n && digit(s[k])) ++k;
          j = k;
        } else {
          throw WhereError(j, "expected the digits of an exponent after \"" +
                                  echoed(s.substr(i, j + 1 - i), 60) + "\"");
        }
      }
      if (j < n && (ident_char(s[j]))) {
        throw WhereError(
            j, "expected a number, found \"" + echoed(s.substr(i, j + 1 - i), 60) + "...\"");
      }
      t.kind = Kind::kNumber;
      t.text = t.value = s.substr(i, j - i);
      i = j;
    } else if (c == '\'' || c == '"') {
      std::size_t j = i + 1;
      std::string value;
      while (true) {
        if (j >= n) {
          throw WhereError(i, std::string("unterminated string: no closing ") + c);
        }
        if (s[j] == c) {
          if (j + 1 < n && s[j + 1] == c) {
            value += c;
            j += 2;
            continue;
          }
          ++j;
          break;
        }
        value += s[j++];
      }
      t.kind = c == '"' ? Kind::kDoubleQuoted : Kind::kSingleQuoted;
      t.text = s.substr(i, j - i);
      t.value = std::move(value);
      i = j;
    } else if (c == '(' || c == ')' || c == ',') {
      t.kind = c == '(' ? Kind::kLParen : c == ')' ? Kind::kRParen : Kind::kComma;
      t.text = t.value = std::string(1, c);
      ++i;
    } else if (c == '=' || c == '<' || c == '>' || (c == '!' && next == '=')) {
      std::string op(1, c);
      if ((c == '=' && next == '=') || (c == '!' && next == '=') || (c == '<' && next == '=') ||
          (c == '>' && next == '=') || (c == '<' && next == '>')) {
        op += next;
      }
      t.kind = Kind::kOp;
      t.text = op;
      t.value = op == "==" ? "=" : op == "<>" ? "!=" : op;
      i += op.size();
    } else if (c == ';') {
      throw WhereError(i, "a semicolon is not allowed: the filter is a single condition (" +
                              std::string(kExpectedToken) + ")");
    } else if ((c == '-' && next == '-') || (c == '/' && next == '*')) {
      throw WhereError(i, "comments are not allowed (" + std::string(kExpectedToken) + ")");
    } else {
      throw WhereError(
          i, "unexpected character " + show_char(c) + " (" + std::string(kExpectedToken) + ")");
    }
    return t;
  }
}

bool is_keyword(const Token& t, const char* word) {
  if (t.kind != Kind::kIdent) return false;
  const std::string& v = t.value;
  std::size_t k = 0;
  for (; word[k] != '\0'; ++k) {
    if (k >= v.size() || std::toupper(static_cast<unsigned char>(v[k])) != word[k]) return false;
  }
  return k == v.size();
}

bool any_keyword(const Token& t) {
  for (const char* w : {"AND", "OR", "NOT", "IS", "NULL", "IN"}) {
    if (is_keyword(t, w)) return true;
  }
  return false;
}

std::string describe(const Token& t) {
  switch (t.kind) {
    case Kind::kEnd:
      return "the end of the filter";
    case Kind::kSingleQuoted:
    case Kind::kDoubleQuoted:
      return "the string " + echoed(t.text, 60);
    case Kind::kNumber:
      return "the number " + echoed(t.text, 60);
    default:
      return any_keyword(t) ? "the keyword " + t.text : "\"" + echoed(t.text, 60) + "\"";
  }
}

std::string quoted_identifier(const std::string& name) {
  std::string out = "\"";
  for (char c : name) {
    out += c;
    if (c == '"') out += '"';
  }
  return out + "\"";
}

class Parser {
 public:
  Parser(const std::string& text, const std::vector<std::string>& known)
      : lexer_(text), known_(known) {}

  WhereClause parse() {
    if (peek().kind == Kind::kEnd) {
      throw WhereError(peek().pos, "expected a condition, found " + describe(peek()));
    }
    clause_.sql = expr(0);
    if (peek().kind != Kind::kEnd) {
      throw WhereError(peek().pos,
                       "expected AND, OR or the end of the filter, found " + describe(peek()));
    }
    return std::move(clause_);
  }

 private:
  // The k-th token ahead (the end token repeats past the end).
  const Token& peek(std::size_t k = 0) {
    while (ahead_.size() <= k) {
      if (!ahead_.empty() && ahead_.back().kind == Kind::kEnd) {
        ahead_.push_back(ahead_.back());
      } else {
        ahead_.push_back(lexer_.next());
      }
    }
    return ahead_[k];
  }
  Token take() {
    peek();
    if (++taken_ > kMaxTokens) {
      throw WhereError(ahead_.front().pos, "the filter has more than " +
                                               std::to_string(kMaxTokens) +
                                               " tokens, the most a filter may have");
    }
    Token t = std::move(ahead_.front());
    ahead_.pop_front();
    return t;
  }

  std::string expr(int depth) {
    if (depth > kMaxDepth) throw WhereError(peek().pos, "the filter is nested too deeply");
    std::string sql = term(depth);
    while (is_keyword(peek(), "OR")) {
      take();
      sql += " OR " + term(depth);
    }
    return sql;
  }

  std::string term(int depth) {
    std::string sql = factor(depth);
    while (is_keyword(peek(), "AND")) {
      take();
      sql += " AND " + factor(depth);
    }
    return sql;
  }

  std::string factor(int depth) {
    if (depth > kMaxDepth) throw WhereError(peek().pos, "the filter is nested too deeply");
    if (is_keyword(peek(), "NOT")) {
      take();
      return "NOT " + factor(depth + 1);
    }
    if (peek().kind == Kind::kLParen) {
      const Token open = take();
      std::string inner = expr(depth + 1);
      if (peek().kind != Kind::kRParen) {
        throw WhereError(peek().pos, "expected AND, OR or ')' to close the '(' at character " +
                                         std::to_string(open.pos + 1) + ", found " +
                                         describe(peek()));
      }
      take();
      return "(" + inner + ")";
    }
    if (++conditions_ > kMaxConditions) {
      throw WhereError(peek().pos, "the filter has more than " + std::to_string(kMaxConditions) +
                                       " conditions, the most a filter may have");
    }
    const std::string col = column();
    const Token& t = peek();
    if (t.kind == Kind::kOp) {
      const std::string op = take().value;
      value();
      return col + " " + op + " ?";
    }
    if (is_keyword(t, "IS")) {
      take();
      bool negated = false;
      if (is_keyword(peek(), "NOT")) {
        take();
        negated = true;
      }
      if (!is_keyword(peek(), "NULL")) {
        throw WhereError(peek().pos, std::string("expected ") +
                                         (negated ? "NULL" : "NULL or NOT NULL") +
                                         " after IS, found " + describe(peek()));
      }
      take();
      return col + (negated ? " IS NOT NULL" : " IS NULL");
    }
    if (is_keyword(t, "IN")) {
      take();
      if (peek().kind != Kind::kLParen) {
        throw WhereError(peek().pos, "expected '(' after IN, found " + describe(peek()));
      }
      take();
      std::string list;
      while (true) {
        value();
        list += list.empty() ? "?" : ", ?";
        if (peek().kind == Kind::kComma) {
          take();
          continue;
        }
        if (peek().kind == Kind::kRParen) {
          take();
          break;
        }
        throw WhereError(peek().pos,
                         "expected ',' or ')' in the IN list, found " + describe(peek()));
      }
      return col + " IN (" + list + ")";
    }
    throw WhereError(t.pos,
                     "expected a comparison operator (=, ==, !=, <>, <, <=, >, >=), IS or IN "
                     "after the column " +
                         col + ", found " + describe(t));
  }

  // A known column, as a quoted identifier.
  std::string column() {
    const Token& t = peek();
    if (t.kind == Kind::kIdent && !any_keyword(t)) {
      if (peek(1).kind == Kind::kLParen) {
        throw WhereError(t.pos, "function calls are not allowed (\"" + echoed(t.text, 60) +
                                    "(\"): expected a column");
      }
    } else if (t.kind != Kind::kDoubleQuoted) {
      throw WhereError(t.pos, "expected NOT, '(' or a column, found " + describe(t));
    }
    for (const std::string& k : known_) {
      if (k == t.value) {
        take();
        return quoted_identifier(k);
      }
    }
    std::string list;
    for (const std::string& k : known_) list += (list.empty() ? "" : ", ") + k;
    throw WhereError(t.pos, "unknown column \"" + echoed(t.value, 60) +
                                "\" (expected a known column: " + list + ")");
  }

  void value() {
    const Token& t = peek();
    if (t.kind == Kind::kNumber) {
      clause_.values.push_back(number(t));
    } else if (t.kind == Kind::kSingleQuoted || t.kind == Kind::kDoubleQuoted) {
      clause_.values.emplace_back(t.value);
    } else if (is_keyword(t, "NULL")) {
      throw WhereError(t.pos, "NULL is not a value to compare with: use IS NULL or IS NOT NULL");
    } else {
      throw WhereError(t.pos,
                       "expected a value (a number or a quoted string), found " + describe(t));
    }
    take();
  }

  static WhereValue number(const Token& t) {
    std::string text = t.text;
    if (!text.empty() && text[0] == '+') text.erase(0, 1);
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (text.find_first_of(".eE") == std::string::npos) {
      long long v = 0;
      const auto r = std::from_chars(first, last, v);
      if (r.ec == std::errc() && r.ptr == last) return v;
    }
    double d = 0;
    const auto r = std::from_chars(first, last, d);
    if (r.ec != std::errc() || r.ptr != last || !std::isfinite(d)) {
      throw WhereError(t.pos, "the number " + echoed(t.text, 60) + " is out of range");
    }
    return d;
  }

  Lexer lexer_;
  std::deque<Token> ahead_;
  std::size_t taken_ = 0, conditions_ = 0;
  const std::vector<std::string>& known_;
  WhereClause clause_;
};

}  // namespace

WhereError::WhereError(std::size_t position, const std::string& message)
    : std::runtime_error("at character " + std::to_string(position + 1) + ": " + message),
      position_(position) {}

WhereClause parse_where(const std::string& text, const std::vector<std::string>& known_columns) {
  if (text.size() > kMaxChars) {
    throw WhereError(kMaxChars, "the filter is " + std::to_string(text.size()) +
                                    " characters long, more than the " + std::to_string(kMaxChars) +
                                    " a filter may have");
  }
  return Parser(text, known_columns).parse();
}

}  // namespace gransweep::runner
