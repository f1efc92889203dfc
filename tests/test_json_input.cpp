// The strict parser every untrusted JSON input goes through (gransweep/json_input.hpp):
// nesting bounded at kMaxJsonDepth, duplicate keys and NUL characters refused, each with
// the JSON pointer of the place, for arrays, objects and their mixtures alike.
#include <gtest/gtest.h>

#include <string>

#include "gransweep/errors.hpp"
#include "gransweep/json_input.hpp"
#include "gransweep/scene.hpp"

namespace {

using gransweep::InvalidInput;
using gransweep::kMaxJsonDepth;
using gransweep::parse_json_input;

// The one error line parse_json_input gives for text, or "" when it parses.
std::string refusal(const std::string& text) {
  try {
    parse_json_input(text);
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.errors().size(), 1u);
    return e.errors().empty() ? "?" : e.errors()[0];
  }
  return "";
}

// `levels` nested containers: arrays ("[[...]]"), objects ({"k":{"k":...}}) or both in
// turn, with 1 innermost.
std::string nested(int levels, const std::string& kind) {
  std::string open, close;
  for (int i = 0; i < levels; ++i) {
    const bool array = kind == "array" || (kind == "mixed" && i % 2 == 0);
    open += array ? "[" : "{\"k\":";
    close = (array ? "]" : "}") + close;
  }
  return open + "1" + close;
}

// The pointer of the container at `levels` depth in nested(levels, kind).
std::string pointer_of(int levels, const std::string& kind) {
  std::string out;
  for (int i = 0; i + 1 < levels; ++i) {
    const bool array = kind == "array" || (kind == "mixed" && i % 2 == 0);
    out += array ? "/0" : "/k";
  }
  return out;
}

TEST(JsonInput, NestingUpToTheBoundParsesAndOneDeeperIsRefusedWithItsPointer) {
  for (const std::string kind : {"array", "object", "mixed"}) {
    SCOPED_TRACE(kind);
    EXPECT_EQ(refusal(nested(kMaxJsonDepth, kind)), "");
    const std::string line = refusal(nested(kMaxJsonDepth + 1, kind));
    EXPECT_EQ(line.substr(0, line.find(": ")), pointer_of(kMaxJsonDepth + 1, kind).substr(0, 200))
        << line;
    EXPECT_NE(line.find("nested deeper than 64"), std::string::npos) << line;
  }
}

// 70,000 levels (140 kB) crashed recursive code after parsing; refused while parsing.
TEST(JsonInput, VeryDeepNestingIsRefusedWithoutRecursion) {
  for (const std::string kind : {"array", "object", "mixed"}) {
    SCOPED_TRACE(kind);
    const std::string line = refusal(nested(70000, kind));
    EXPECT_NE(line.find("nested deeper than 64"), std::string::npos) << line;
    EXPECT_LT(line.size(), 400u);
  }
  // Also inside a value that is otherwise fine.
  const std::string line =
      refusal(R"({"grid": {"/contact/mu_p": )" + nested(70000, "array") + "}}");
  EXPECT_EQ(line.rfind("/grid/~1contact~1mu_p/0/0/0", 0), 0u) << line;
}

TEST(JsonInput, DuplicateKeysAreRefusedWhereverTheyAre) {
  EXPECT_EQ(refusal(R"({"a": 1, "b": 2})"), "");
  EXPECT_EQ(refusal(R"({"a": 1, "a": 1})"),
            "/a: the key \"a\" appears twice in one object (keys must differ)");
  EXPECT_EQ(refusal(R"({"p": [{"x": 1}, {"x": 1, "y": 2, "x": 3}]})").substr(0, 7), "/p/1/x:");
  // The same key in sibling objects is no duplicate.
  EXPECT_EQ(refusal(R"({"p": [{"x": 1}, {"x": 2}], "q": {"x": 3}})"), "");
  // Beyond the few keys compared one by one.
  std::string many = "{";
  for (int i = 0; i < 40; ++i) {
    many += "\"k";
    many += std::to_string(i);
    many += "\": 0, ";
  }
  EXPECT_EQ(refusal(many + "\"k39\": 1}").substr(0, 5), "/k39:");
  EXPECT_EQ(refusal(many + "\"k40\": 1}"), "");
  // Keys with "/" and "~" are named as a pointer writes them.
  EXPECT_EQ(refusal(R"({"a/b": {"~": 1, "~": 2}})").substr(0, 9), "/a~1b/~0:");
}

TEST(JsonInput, NulInAStringOrKeyIsRefused) {
  EXPECT_EQ(refusal(R"({"base": "scenes/a\u0000.json"})"),
            "/base: a string holding a NUL character (\\u0000)");
  EXPECT_EQ(refusal(R"({"list": ["a", "b\u0000"]})").substr(0, 8), "/list/1:");
  EXPECT_EQ(refusal(R"({"a\u0000b": 1})").substr(0, 1), "/");
  EXPECT_NE(refusal(R"({"a\u0000b": 1})").find("a key holding a NUL"), std::string::npos);
  EXPECT_EQ(refusal(R"("\u0000")"), "/: a string holding a NUL character (\\u0000)");
}

// A 1 MB key is not echoed whole, nor its control characters raw.
TEST(JsonInput, EchoedKeysAreBoundedAndPrintable) {
  const std::string key(1 << 20, 'k');
  const std::string line = refusal("{\"" + key + "\": 1, \"" + key + "\": 2}");
  EXPECT_LT(line.size(), 600u);
  EXPECT_NE(line.find("..."), std::string::npos);
  const std::string esc = refusal("{\"\\u001b[2J\": 1, \"\\u001b[2J\": 2}");
  EXPECT_EQ(esc.find('\x1b'), std::string::npos) << esc;
  EXPECT_NE(esc.find("\\x1b[2J"), std::string::npos) << esc;
}

// Syntax errors stay nlohmann's, so callers keep their line and column.
TEST(JsonInput, SyntaxErrorsAreParseErrors) {
  EXPECT_THROW(parse_json_input("{\"a\": }"), nlohmann::json::parse_error);
}

// The scene loader goes through it: a duplicate key in a scene names its pointer.
TEST(JsonInput, SceneLoaderRefusesDuplicateKeysAndDeepNesting) {
  try {
    gransweep::load_scene_text(R"({"kind": "simple_shear", "contact": {"mu_p": 0.1, "mu_p": 0.5}})",
                               ".");
    ADD_FAILURE() << "a duplicate key was accepted";
  } catch (const InvalidInput& e) {
    ASSERT_FALSE(e.errors().empty());
    EXPECT_EQ(e.errors()[0].substr(0, 13), "/contact/mu_p") << e.what();
  }
  EXPECT_THROW(gransweep::load_scene_text(nested(70000, "mixed"), "."), InvalidInput);
}

}  // namespace
