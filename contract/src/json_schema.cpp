// JSON Schema validation with plain-worded, pointer-addressed messages.
//
// valijson reports each failure followed by one generic "Failed to validate ..." wrapper
// per enclosing schema level, and its leaf messages do not say what was expected (e.g.
// "Value type not permitted by 'type' constraint."). So we
//   1. turn each error's context ({"<root>", "[contact]", "[mu_p]"}) into a JSON pointer,
//   2. drop wrappers whose pointer encloses or equals the pointer of a specific error,
//   3. reword specific errors from the schema itself: collect the subschemas that apply
//      at the error's pointer (following $ref, allOf/anyOf/oneOf and if/then/else) and
//      describe what they accept.
// GCC 12 at -O2/-O3 reports a bogus -Wrestrict inside std::string code inlined from
// valijson (GCC PR 105651), which -Werror would turn into a build failure.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif

#include "gransweep/json_schema.hpp"

#include <algorithm>
#include <charconv>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string_view>
#include <unordered_set>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "gransweep/message_text.hpp"

namespace gransweep {
namespace {

using Json = nlohmann::json;
using OJson = nlohmann::ordered_json;  // keeps the schema's key order for "allowed:" lists
using Tokens = std::vector<std::string>;
using SchemaSet = std::vector<const OJson*>;

// ---- schema cache -------------------------------------------------------------------

struct CompiledSchema {
  OJson tree;  // for rewording messages
  valijson::Schema schema;
};

void populate(const Json& tree, valijson::Schema& schema) {
  valijson::SchemaParser parser;  // draft 7
  valijson::adapters::NlohmannJsonAdapter adapter(tree);
  parser.populateSchema(adapter, schema);
}

// Cached by content, not by address: a caller may pass a temporary string's c_str(), and
// that address may later hold another schema. Comparing the text (a few kB) per call costs
// nothing next to validation. Entries are never erased, so references stay valid.
const CompiledSchema& compiled(const char* text) {
  if (text == nullptr) throw std::invalid_argument("null JSON schema text");
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<const CompiledSchema>, std::less<>> cache;
  const std::string_view key(text);
  std::lock_guard lock(mutex);
  if (auto it = cache.find(key); it != cache.end()) return *it->second;
  auto fresh = std::make_unique<CompiledSchema>();
  try {
    fresh->tree = OJson::parse(key);
    populate(Json::parse(key), fresh->schema);
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("unusable JSON schema: ") + e.what());
  }
  return *cache.emplace(std::string(key), std::move(fresh)).first->second;
}

// ---- pointers and document navigation ------------------------------------------------

std::string escape_token(const std::string& token) {
  std::string out;
  for (char ch : token) {
    if (ch == '~') {
      out += "~0";
    } else if (ch == '/') {
      out += "~1";
    } else {
      out += ch;
    }
  }
  return out;
}

// valijson context entries are "<root>", then "[key]" or "[index]" per level.
Tokens tokens_of(const std::vector<std::string>& context) {
  Tokens tokens;
  for (const auto& entry : context) {
    if (entry.size() >= 2 && entry.front() == '[' && entry.back() == ']') {
      tokens.push_back(entry.substr(1, entry.size() - 2));
    }
  }
  return tokens;
}

// A pointer as an error line shows it: a 1 MB key is cut, control characters escaped.
std::string shown(const std::string& pointer) {
  return pointer.empty() ? "/" : echoed(pointer);
}

std::optional<std::size_t> index_of(const std::string& token) {
  std::size_t i = 0;
  const char* end = token.data() + token.size();
  auto [ptr, ec] = std::from_chars(token.data(), end, i);
  if (token.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return i;
}

const Json* child_value(const Json* v, const std::string& token) {
  if (v == nullptr) return nullptr;
  if (v->is_object()) {
    auto it = v->find(token);
    return it == v->end() ? nullptr : &*it;
  }
  if (v->is_array()) {
    auto i = index_of(token);
    return i && *i < v->size() ? &(*v)[*i] : nullptr;
  }
  return nullptr;
}

const Json* value_at(const Json& doc, const Tokens& tokens) {
  const Json* v = &doc;
  for (const auto& t : tokens) v = child_value(v, t);
  return v;
}

// ---- which subschemas apply where -----------------------------------------------------

class Resolver {
 public:
  explicit Resolver(const OJson& root) : root_(root) {}

  // The subschemas that apply to the value at `tokens` of `doc`, outermost first.
  SchemaSet at(const Json& doc, const Tokens& tokens) const {
    SchemaSet set;
    const Json* v = &doc;
    expand(root_, v, set, 0);
    for (const auto& t : tokens) {
      const Json* child = child_value(v, t);
      SchemaSet next;
      for (const OJson* s : set) descend(*s, v, t, child, next);
      set = std::move(next);
      v = child;
    }
    return set;
  }

  // The subschemas that apply to every item of an array described by `set`.
  SchemaSet items_of(const SchemaSet& set) const {
    SchemaSet out;
    for (const OJson* s : set) {
      auto it = s->find("items");
      if (it != s->end() && it->is_object()) expand(*it, nullptr, out, 0);
    }
    return out;
  }

 private:
  // Adds s and the subschemas it applies to the same value v (v may be unknown: null).
  void expand(const OJson& s, const Json* v, SchemaSet& out, int depth) const {
    if (!s.is_object() || depth > 16) return;  // boolean schemas describe nothing
    out.push_back(&s);
    if (auto ref = s.find("$ref"); ref != s.end() && ref->is_string()) {
      if (const OJson* target = resolve_ref(ref->get<std::string>())) {
        expand(*target, v, out, depth + 1);
      }
    }
    for (const char* key : {"allOf", "anyOf", "oneOf"}) {
      auto list = s.find(key);
      if (list == s.end() || !list->is_array()) continue;
      for (const auto& sub : *list) expand(sub, v, out, depth + 1);
    }
    if (auto cond = s.find("if"); cond != s.end()) {
      const int match = v ? matches(*cond, *v) : -1;  // -1: unknown, take both branches
      if (auto then = s.find("then"); match != 0 && then != s.end()) {
        expand(*then, v, out, depth + 1);
      }
      if (auto other = s.find("else"); match != 1 && other != s.end()) {
        expand(*other, v, out, depth + 1);
      }
    }
  }

  void descend(const OJson& s, const Json* parent, const std::string& token, const Json* child,
               SchemaSet& out) const {
    if (parent == nullptr || parent->is_object()) {
      bool matched = false;
      if (auto props = s.find("properties"); props != s.end() && props->is_object()) {
        if (auto it = props->find(token); it != props->end()) {
          expand(*it, child, out, 0);
          matched = true;
        }
      }
      if (auto pats = s.find("patternProperties"); pats != s.end() && pats->is_object()) {
        for (const auto& [pattern, sub] : pats->items()) {
          try {
            if (!std::regex_search(token, std::regex(pattern))) continue;
          } catch (const std::regex_error&) {
            continue;
          }
          expand(sub, child, out, 0);
          matched = true;
        }
      }
      auto extra = s.find("additionalProperties");
      if (!matched && extra != s.end() && extra->is_object()) expand(*extra, child, out, 0);
    }
    const auto index = index_of(token);
    if ((parent == nullptr || parent->is_array()) && index) {
      auto items = s.find("items");
      if (items == s.end()) return;
      if (items->is_object()) {
        expand(*items, child, out, 0);
      } else if (items->is_array() && *index < items->size()) {
        expand((*items)[*index], child, out, 0);
      } else if (auto extra = s.find("additionalItems"); extra != s.end()) {
        expand(*extra, child, out, 0);
      }
    }
  }

  // Whether v satisfies an "if" schema: 1 yes, 0 no, -1 could not tell.
  int matches(const OJson& cond, const Json& v) const {
    if (cond.is_boolean()) return cond.get<bool>() ? 1 : 0;
    try {
      // Only on the error path, so parsing a throwaway schema is fine. Local $refs in
      // the condition need the root's definitions next to it.
      Json tree = Json::parse(cond.dump());
      if (tree.is_object() && !tree.contains("definitions") && root_.contains("definitions")) {
        tree["definitions"] = Json::parse(root_.at("definitions").dump());
      }
      valijson::Schema schema;
      populate(tree, schema);
      valijson::Validator validator;
      valijson::adapters::NlohmannJsonAdapter adapter(v);
      return validator.validate(schema, adapter, nullptr) ? 1 : 0;
    } catch (const std::exception&) {
      return -1;
    }
  }

  const OJson* resolve_ref(const std::string& ref) const {
    if (ref.empty() || ref[0] != '#') return nullptr;  // only references within the schema
    try {
      return &root_.at(OJson::json_pointer(ref.substr(1)));
    } catch (const std::exception&) {
      return nullptr;
    }
  }

  const OJson& root_;
};

// ---- describing what a schema accepts --------------------------------------------------

const OJson* first(const SchemaSet& set, const char* key) {
  for (const OJson* s : set) {
    if (auto it = s->find(key); it != s->end()) return &*it;
  }
  return nullptr;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

std::string noun(const std::string& type, bool plural) {
  static const std::map<std::string, std::pair<std::string, std::string>> names{
      {"number", {"a number", "numbers"}}, {"integer", {"an integer", "integers"}},
      {"string", {"a string", "strings"}}, {"boolean", {"a boolean", "booleans"}},
      {"array", {"an array", "arrays"}},   {"object", {"an object", "objects"}},
      {"null", {"null", "nulls"}}};
  auto it = names.find(type);
  if (it == names.end()) return type;
  return plural ? it->second.second : it->second.first;
}

// "min to max" style phrase for a count, or "" when unconstrained.
std::string count_phrase(const OJson* lo, const OJson* hi) {
  if (lo && hi && *lo == *hi) return "exactly " + lo->dump();
  if (lo && hi) return lo->dump() + " to " + hi->dump();
  if (lo) return "at least " + lo->dump();
  if (hi) return "at most " + hi->dump();
  return "";
}

// E.g. "a number >= 0 and <= 10", "an array of exactly 3 numbers > 0", "one of "a", "b"".
// With anyOf/oneOf alternatives only the first one found is described.
std::string describe(const Resolver& resolver, const SchemaSet& set, bool plural = false) {
  if (const OJson* c = first(set, "const")) return c->dump();
  if (const OJson* e = first(set, "enum"); e && e->is_array() && !e->empty()) {
    std::vector<std::string> values;
    for (const auto& value : *e) values.push_back(value.dump());
    return values.size() == 1 ? values[0] : "one of " + join(values, ", ");
  }
  std::vector<std::string> types;
  if (const OJson* t = first(set, "type")) {
    if (t->is_string()) types.push_back(t->get<std::string>());
    if (t->is_array()) {
      for (const auto& item : *t) {
        if (item.is_string()) types.push_back(item.get<std::string>());
      }
    }
  }
  auto has = [&](const char* type) {
    return std::find(types.begin(), types.end(), type) != types.end();
  };
  std::vector<std::string> nouns;
  for (const auto& t : types) nouns.push_back(noun(t, plural));
  std::string out = nouns.empty() ? (plural ? "values" : "a value") : join(nouns, " or ");

  if (has("number") || has("integer")) {
    std::vector<std::string> bounds;
    const std::pair<const char*, const char*> ops[] = {{"exclusiveMinimum", "> "},
                                                       {"minimum", ">= "},
                                                       {"exclusiveMaximum", "< "},
                                                       {"maximum", "<= "},
                                                       {"multipleOf", "a multiple of "}};
    for (const auto& [key, op] : ops) {
      const OJson* v = first(set, key);
      if (v && v->is_number()) bounds.push_back(op + v->dump());
    }
    if (!bounds.empty()) out += " " + join(bounds, " and ");
  }
  if (has("array")) {
    std::string count = count_phrase(first(set, "minItems"), first(set, "maxItems"));
    SchemaSet items = resolver.items_of(set);
    if (!count.empty() || !items.empty()) {
      out += " of " + (count.empty() ? "" : count + " ") +
             (items.empty() ? "items" : describe(resolver, items, true));
    }
    if (const OJson* u = first(set, "uniqueItems"); u && *u == true) out += ", all different";
  }
  if (has("string")) {
    std::string count = count_phrase(first(set, "minLength"), first(set, "maxLength"));
    if (!count.empty()) out += " of " + count + " characters";
    if (const OJson* p = first(set, "pattern")) out += " matching the pattern " + p->dump();
  }
  if (has("object")) {
    std::string count = count_phrase(first(set, "minProperties"), first(set, "maxProperties"));
    if (!count.empty()) out += " with " + count + " keys";
  }
  return out;
}

std::string describe_value(const Json* v) {
  if (v == nullptr) return "nothing";
  if (v->is_string()) {
    std::string s = v->get<std::string>();
    if (s.size() > 40) {
      // Cut between characters: dump() throws on a cut UTF-8 sequence, which escaped the
      // loader as nlohmann's type_error (fuzz/regressions/scene_loader).
      std::size_t cut = 37;
      while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
      s = s.substr(0, cut) + "...";
    }
    return Json(s).dump();
  }
  if (v->is_array()) {
    return "an array of " + std::to_string(v->size()) + (v->size() == 1 ? " item" : " items");
  }
  if (v->is_object()) return "an object";
  return v->dump();
}

std::string describe_not(const SchemaSet& set) {
  const OJson* n = first(set, "not");
  if (n && n->is_object()) {
    if (auto d = n->find("description"); d != n->end() && d->is_string()) {
      return d->get<std::string>();
    }
    auto req = n->find("required");
    if (n->size() == 1 && req != n->end() && req->is_array()) {
      std::vector<std::string> keys;
      for (const auto& k : *req) keys.push_back(k.is_string() ? k.get<std::string>() : k.dump());
      if (keys.size() == 2) return keys[0] + " and " + keys[1] + " are mutually exclusive";
      return "the keys " + join(keys, ", ") + " must not all be given together";
    }
  }
  return "value not allowed here (it matches a 'not' schema)";
}

// ---- rewording valijson's messages -------------------------------------------------------

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

// The name quoted in e.g. "Missing required property 'time'." after the given prefix.
std::optional<std::string> quoted_after(const std::string& text, const std::string& prefix) {
  if (!starts_with(text, prefix.c_str())) return std::nullopt;
  const std::size_t close = text.rfind('\'');
  if (close == std::string::npos || close < prefix.size()) return std::nullopt;
  return text.substr(prefix.size(), close - prefix.size());
}

// Generic messages that only say a child failed; the child's own error says why. (The
// oneOf "more than one matched" message has no child error, so it is not listed.)
bool is_wrapper(const std::string& text) {
  return (starts_with(text, "Failed to validate") &&
          !starts_with(text, "Failed to validate against exactly one child schema")) ||
         starts_with(text, "Cannot validate item #");
}

// Messages that mean "this value is not what the schema accepts here".
bool is_value_mismatch(const std::string& text) {
  static const char* const prefixes[] = {"Value type not permitted",
                                         "Expected number",
                                         "Failed to match against any enum values",
                                         "Failed to match expected value set by 'const'",
                                         "Array should contain no",
                                         "Array contains more items than allowed",
                                         "String should be no",
                                         "Failed to match regex",
                                         "Value should be a multiple",
                                         "Value could not be converted",
                                         "Object should have no"};
  return std::any_of(std::begin(prefixes), std::end(prefixes),
                     [&](const char* p) { return starts_with(text, p); });
}

// valijson names only the first unknown key of an object; list them all, with the keys
// allowed by every schema here that closes the object (additionalProperties: false).
std::vector<std::string> unknown_keys(const Resolver& resolver, const Json& doc,
                                      const Tokens& tokens, const std::string& reported) {
  bool closed = false, exact = true;
  std::vector<std::string> allowed;
  for (const OJson* s : resolver.at(doc, tokens)) {
    auto extra = s->find("additionalProperties");
    if (extra == s->end() || *extra != false) continue;
    if (s->contains("patternProperties")) exact = false;
    std::vector<std::string> keys;
    auto props = s->find("properties");
    if (props != s->end() && props->is_object()) {
      for (const auto& [k, sub] : props->items()) keys.push_back(k);
    }
    if (!closed) {
      allowed = keys;
    } else {
      std::erase_if(allowed, [&](const std::string& k) {
        return std::find(keys.begin(), keys.end(), k) == keys.end();
      });
    }
    closed = true;
  }
  std::vector<std::string> unknown;
  const Json* object = value_at(doc, tokens);
  if (closed && exact && object && object->is_object()) {
    for (const auto& [k, sub] : object->items()) {
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) unknown.push_back(k);
    }
  }
  if (unknown.empty()) unknown.push_back(reported);
  const std::string tail =
      closed ? " (allowed: " + (allowed.empty() ? "none" : join(allowed, ", ")) + ")" : "";
  std::vector<std::string> lines;
  for (const auto& k : unknown) {
    Tokens at = tokens;
    at.push_back(k);
    lines.push_back(shown(json_pointer(at)) + ": unknown key" + tail);
  }
  return lines;
}

std::vector<std::string> reword(const Resolver& resolver, const Json& doc, const Tokens& tokens,
                                const std::string& text) {
  const std::string here = shown(json_pointer(tokens));
  if (auto key = quoted_after(text, "Missing required property '")) {
    Tokens at = tokens;
    at.push_back(*key);
    return {shown(json_pointer(at)) + ": missing required key"};
  }
  if (auto key = quoted_after(text,
                              "Object contains a property that could not be validated using "
                              "'properties' or 'additionalProperties' constraints: '")) {
    return unknown_keys(resolver, doc, tokens, *key);
  }
  if (starts_with(text, "Target should not validate against schema specified in 'not'")) {
    return {here + ": " + describe_not(resolver.at(doc, tokens))};
  }
  if (starts_with(text, "Failed to validate against exactly one child schema")) {
    return {here + ": matches more than one of the alternatives allowed (oneOf)"};
  }
  if (is_value_mismatch(text)) {
    return {here + ": expected " + describe(resolver, resolver.at(doc, tokens)) + ", got " +
            describe_value(value_at(doc, tokens))};
  }
  return {here + ": " + text};  // anything else: valijson's own words
}

}  // namespace

std::string json_pointer(const std::vector<std::string>& tokens) {
  std::string out;
  for (const auto& t : tokens) {
    out += '/';  // two appends: `"/" + string` trips GCC 12's bogus -Wrestrict (PR 105651)
    out += escape_token(t);
  }
  return out;
}

std::vector<std::string> validate_against_schema(const nlohmann::json& doc,
                                                 const char* schema_text) {
  const CompiledSchema& compiled_schema = compiled(schema_text);
  valijson::Validator validator;  // strong types: "1" is not a number, 1 is not a bool
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(doc);
  if (validator.validate(compiled_schema.schema, adapter, &results)) return {};

  struct Raw {
    Tokens tokens;
    std::string text;
    bool wrapper;
  };
  std::vector<Raw> raw;
  std::unordered_set<std::string> enclosing;  // every prefix of a specific error's pointer
  for (const auto& error : results) {
    Raw r{tokens_of(error.context), error.description, is_wrapper(error.description)};
    if (!r.wrapper) {
      std::string prefix;
      enclosing.insert(prefix);
      for (const auto& t : r.tokens) {
        prefix += '/';
        prefix += escape_token(t);
        enclosing.insert(prefix);
      }
    }
    raw.push_back(std::move(r));
  }

  const Resolver resolver(compiled_schema.tree);
  std::vector<std::string> lines;
  std::unordered_set<std::string> seen;  // type and range failures reword to the same line
  for (const Raw& r : raw) {
    if (r.wrapper && enclosing.count(json_pointer(r.tokens))) continue;
    for (auto& line : reword(resolver, doc, r.tokens, r.text)) {
      if (seen.insert(line).second) lines.push_back(std::move(line));
    }
  }
  return lines;
}

}  // namespace gransweep
