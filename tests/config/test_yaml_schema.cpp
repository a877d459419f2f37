// validate_yaml(): typing of YAML scalars, plain-word messages with the right line, defaults.
#include <gtest/gtest.h>

#include <string>

#include "config/yaml_schema.h"
#include "primgrasp/error.h"

namespace primgrasp::config {
namespace {

const nlohmann::json kSchema = nlohmann::json::parse(R"({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "type": "object", "additionalProperties": false,
  "properties": {
    "radius_max": {"type": "number", "exclusiveMinimum": 0, "default": 0.2},
    "count": {"type": "integer", "minimum": 1, "default": 3},
    "enabled": {"type": "boolean", "default": true},
    "mode": {"type": "string", "enum": ["fast", "exact"], "default": "fast"},
    "point": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
              "default": [0, 0, 0]},
    "inner": {"type": "object", "additionalProperties": false, "default": {},
              "properties": {"depth": {"type": "number", "minimum": 0, "default": 0.5}}}
  }
})");

std::string error_of(const std::string& yaml, const std::string& prefix = "") {
  try {
    validate_yaml(parse_yaml_string(yaml, "deploy.yaml"), kSchema, "deploy.yaml", prefix);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(YamlSchema, FillsDefaultsRecursively) {
  const nlohmann::json j = validate_yaml(parse_yaml_string("count: 7\n", "t"), kSchema, "t");
  EXPECT_EQ(j["count"], 7);
  EXPECT_DOUBLE_EQ(j["radius_max"].get<double>(), 0.2);
  EXPECT_EQ(j["enabled"], true);
  EXPECT_EQ(j["mode"], "fast");
  EXPECT_EQ(j["point"], nlohmann::json::array({0, 0, 0}));
  EXPECT_DOUBLE_EQ(j["inner"]["depth"].get<double>(), 0.5);
}

TEST(YamlSchema, ScalarsAreTypedLikeYaml12) {
  const nlohmann::json j = validate_yaml(
      parse_yaml_string("radius_max: 1e-1\ncount: 2\nenabled: false\nmode: exact\n", "t"), kSchema,
      "t");
  EXPECT_TRUE(j["radius_max"].is_number_float());
  EXPECT_DOUBLE_EQ(j["radius_max"].get<double>(), 0.1);
  EXPECT_TRUE(j["count"].is_number_integer());
  EXPECT_EQ(j["enabled"], false);
  // A quoted number is a string, not a number.
  EXPECT_EQ(error_of("radius_max: \"0.5\"\n"),
            "`radius_max`: expected a number > 0, got \"0.5\", at deploy.yaml:1");
  // Non-finite values never pass as numbers.
  EXPECT_EQ(error_of("radius_max: .nan\n"),
            "`radius_max`: expected a number > 0, got \".nan\", at deploy.yaml:1");
}

TEST(YamlSchema, MessagesNameKeyExpectationValueAndLine) {
  EXPECT_EQ(error_of("count: 2\nradius_max: -1\n", "sphere"),
            "`sphere.radius_max`: expected a number > 0, got -1, at deploy.yaml:2");
  EXPECT_EQ(error_of("count: 0\n"), "`count`: expected an integer >= 1, got 0, at deploy.yaml:1");
  EXPECT_EQ(error_of("count: 1.5\n"),
            "`count`: expected an integer >= 1, got 1.5, at deploy.yaml:1");
  EXPECT_EQ(error_of("enabled: maybe\n"),
            "`enabled`: expected true or false, got \"maybe\", at deploy.yaml:1");
  EXPECT_EQ(error_of("\nmode: slow\n"),
            "`mode`: expected one of: fast, exact, got \"slow\", at deploy.yaml:2");
  EXPECT_EQ(error_of("point: [1, 2]\n"),
            "`point`: expected a list of 3 numbers, got a list of 2 items, at deploy.yaml:1");
  EXPECT_EQ(error_of("point: [1, x, 2]\n"),
            "`point[1]`: expected a number, got \"x\", at deploy.yaml:1");
  EXPECT_EQ(error_of("count: 1\ninner:\n  depthh: 2\n"),
            "`inner.depthh`: unknown key (expected one of: depth), at deploy.yaml:3");
  EXPECT_EQ(error_of("inner: 3\n"), "`inner`: expected a mapping, got 3, at deploy.yaml:1");
}

TEST(YamlSchema, ReportsTheFirstViolationInDocumentOrder) {
  EXPECT_EQ(error_of("count: 1\nmode: slow\nradius_max: 0\n"),
            "`mode`: expected one of: fast, exact, got \"slow\", at deploy.yaml:2");
}

TEST(YamlSchema, DuplicateKeysAreErrors) {
  EXPECT_EQ(error_of("count: 1\ncount: 2\n"), "`count`: duplicate key, at deploy.yaml:2");
}

// A flow list of `n` copies of `item`, the first one written as `first`.
std::string flow_list(const std::string& first, const std::string& item, int n) {
  std::string y = "[" + first;
  for (int i = 1; i < n; ++i) y += ", " + item;
  return y + "]";
}

// The error validate_yaml gives on `yaml` against a schema that takes anything.
std::string expansion_error_of(const std::string& yaml) {
  try {
    validate_yaml(parse_yaml_string(yaml, "t"), nlohmann::json::object(), "t");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// Aliases count every time they are used: the top-level map, the list `v`, 999 uses of a list
// of 999 scalars (1000 values each) and 998 more scalars make exactly the 1,000,000 values
// allowed; one more scalar is refused, and so is an alias bomb of 12 levels of 12 (9e12 values),
// measured without being expanded.
TEST(YamlSchema, ExpandedValuesAreCountedWithAliasesUpToTheLimit) {
  const std::string list = "&a " + flow_list("x", "x", 999);
  const std::string uses = flow_list(list, "*a", 999);
  const auto document = [&](int scalars) {
    std::string y = "v: " + uses.substr(0, uses.size() - 1);  // without its closing bracket
    for (int i = 0; i < scalars; ++i) y += ", 1";
    return y + "]\n";
  };
  const nlohmann::json at_limit =
      validate_yaml(parse_yaml_string(document(998), "t"), nlohmann::json::object(), "t");
  EXPECT_EQ(at_limit["v"].size(), 999u + 998u);
  const std::string expected = "`(top level)`: the document expands to more than 1000000 values";
  EXPECT_EQ(expansion_error_of(document(999)).rfind(expected, 0), 0u);
  std::string bomb = "v: [&a0 " + flow_list("x", "x", 12);
  for (int level = 1; level <= 12; ++level) {
    const std::string a = "*a" + std::to_string(level - 1);
    bomb += ", &a" + std::to_string(level) + " " + flow_list(a, a, 12);
  }
  EXPECT_EQ(expansion_error_of(bomb + "]\n").rfind(expected, 0), 0u);
}

// Values and keys must be UTF-8: multi-byte characters pass; stray continuation bytes,
// overlong forms, surrogates and truncated sequences are refused with the key's path.
TEST(YamlSchema, ValuesAndKeysMustBeUtf8) {
  const nlohmann::json any = nlohmann::json::object();
  for (const std::string ok : {"caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\xa4\x96"}) {
    EXPECT_EQ(validate_yaml(parse_yaml_string("v: " + ok + "\n", "t"), any, "t")["v"], ok);
  }
  for (const std::string bad : {"a\x90"
                                "b",
                                "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "x\xe2\x82"}) {
    EXPECT_EQ(expansion_error_of("v: " + bad + "\n"),
              "`v`: a value that is not valid UTF-8, at t:1")
        << bad;
  }
  EXPECT_EQ(expansion_error_of("w: {\xff: 1}\n"), "`w`: a key that is not valid UTF-8, at t:1");
}

TEST(YamlSchema, SyntaxAndFileErrors) {
  try {
    parse_yaml_string("a: [1, 2\nb: 3\n", "deploy.yaml");
    FAIL() << "expected a syntax error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("YAML syntax error at deploy.yaml:", 0), 0u) << e.what();
  }
  try {
    parse_yaml_file("/nonexistent/deploy.yaml");
    FAIL() << "expected a read error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot read `/nonexistent/deploy.yaml`", 0), 0u);
  }
}

TEST(YamlSchema, SchemasAreEmbedded) {
  const nlohmann::json s = parse_schema_text(load_schema_file("config.schema.json"), "config");
  EXPECT_EQ(s["type"], "object");
  EXPECT_THROW(load_schema_file("no_such.schema.json"), ConfigError);
}

// Schemas are parsed once per distinct text and kept; what is kept must never stand in for a
// schema of other text, not even after the cache has started over (past 64 schemas).
TEST(YamlSchema, SchemasAreKeptByTheirText) {
  const std::string text = R"({"type": "object", "properties": {"n": {"maximum": 3}}})";
  const auto first = parsed_schema_text(text, "test");
  EXPECT_EQ(parsed_schema_text(std::string(text), "test"), first);  // the same text, kept
  EXPECT_EQ((*first)["properties"]["n"]["maximum"], 3);
  EXPECT_NE(parsed_schema_text(text + " ", "test"), first);
  for (int limit = 0; limit < 150; ++limit) {
    const auto schema = parsed_schema_text(
        R"({"type": "object", "properties": {"n": {"maximum": )" + std::to_string(limit) + "}}}",
        "test");
    EXPECT_EQ(validate_json({{"n", limit}}, *schema, "t")["n"], limit);
    EXPECT_THROW(validate_json({{"n", limit + 1}}, *schema, "t"), ConfigError) << limit;
  }
}

// A schema that is not JSON, or that valijson refuses, is not kept: it fails each time alike.
TEST(YamlSchema, RefusedSchemasFailEveryTime) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    EXPECT_THROW(parsed_schema_text("{\"type\": ", "plugin `p`"), ConfigError);
    try {
      validate_json(nlohmann::json::object(), nlohmann::json{{"type", 5}}, "t", "p");
      ADD_FAILURE() << "a schema of type 5 was taken";
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("`p`: its schema is not a valid JSON Schema (", 0), 0u)
          << e.what();
    }
  }
}

// Found by the plugin_descriptor fuzz target: an object property that refers back to the whole
// schema gave defaults without end, and filling them overflowed the stack.
TEST(YamlSchema, DefaultsThatNestWithoutEndAreRefused) {
  const nlohmann::json cycle = nlohmann::json::parse(
      R"({"type": "object", "properties": {"a": {"$ref": "#"}, "n": {"default": 1}}})");
  try {
    validate_json(nlohmann::json::object(), cycle, "fuzz.yaml", "p");
    ADD_FAILURE() << "endless defaults were filled";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "`p`: the defaults of its schema nest more than 64 levels deep (a $ref back to "
                 "itself?), for fuzz.yaml");
  }
  // A reference that does not come back is followed as before.
  const nlohmann::json ref = nlohmann::json::parse(R"({"type": "object",
      "definitions": {"d": {"type": "object", "properties": {"x": {"default": 2}}}},
      "properties": {"a": {"$ref": "#/definitions/d"}}})");
  EXPECT_EQ(validate_json(nlohmann::json::object(), ref, "t")["a"]["x"], 2);
}

// Long and repeating lists are refused before valijson, whose uniqueItems reports every equal
// pair: 4000 empty items made 8 million reports (9 s, 1.7 GB) before the check. Each case here
// is a list of at least 20000 items, so without the check it would not end within ctest's time.
TEST(YamlSchema, LongOrRepeatingListsAreRefusedInOnePass) {
  const nlohmann::json schema = nlohmann::json::parse(R"({
    "type": "object",
    "properties": {
      "names": {"type": "array", "minItems": 1, "maxItems": 32, "uniqueItems": true,
                "items": {"type": "string"}},
      "any": {"type": "array", "uniqueItems": true},
      "few": {"type": "array", "maxItems": 2}
    }
  })");
  auto error = [&](const std::string& yaml) {
    try {
      validate_yaml(parse_yaml_string(yaml, "deploy.yaml"), schema, "deploy.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("names: [a" + std::string(20000, ',') + "]\n"),
            "`names`: expected a list of 1 to 32 names, got a list of 20000 items, at "
            "deploy.yaml:1");
  EXPECT_EQ(error("\nany: [x" + std::string(20000, ',') + "]\n"),
            "`any`: expected a list without repeats, got null twice, at deploy.yaml:2");
  // Numbers by value, as JSON Schema compares them: 1 and 1.0 are one number.
  EXPECT_EQ(error("any: [3, 1, 2.5, 1.0]\n"),
            "`any`: expected a list without repeats, got 1.0 twice, at deploy.yaml:1");
  EXPECT_EQ(error("any: [1, \"1\", [1], {a: 1}]\n"), "(no error)");
  EXPECT_EQ(error("few: [1, 2, 3]\n"),
            "`few`: expected a list of at most 2 items, got a list of 3 items, at deploy.yaml:1");
}

}  // namespace
}  // namespace primgrasp::config
