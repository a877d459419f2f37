// YAML -> JSON with positions, JSON Schema validation (valijson), plain-word messages, defaults.
#include "config/yaml_schema.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <yaml-cpp/eventhandler.h>

#define VALIJSON_USE_EXCEPTIONS 1
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "config/embedded_schemas.h"
#include "io/input_file.h"
#include "primgrasp/error.h"

namespace primgrasp::config {
namespace {

using json = nlohmann::json;

// One step of a key path: an object key or an array index.
struct Step {
  std::string key;
  bool index = false;
};
using Path = std::vector<Step>;

std::string pointer_of(const Path& path) {
  std::string out;
  for (const Step& s : path) {
    out += '/';
    for (char c : s.key) {
      if (c == '~')
        out += "~0";
      else if (c == '/')
        out += "~1";
      else
        out += c;
    }
  }
  return out;
}

std::string display(const std::string& prefix, const Path& path) {
  std::string out = prefix;
  for (const Step& s : path) {
    if (s.index) {
      out += "[" + s.key + "]";
    } else {
      if (!out.empty()) out += '.';
      out += s.key;
    }
  }
  return out.empty() ? "(top level)" : out;
}

// Positions of the YAML nodes, by JSON pointer: of each value, and of each mapping key.
struct Marks {
  std::map<std::string, YAML::Mark> value;
  std::map<std::string, YAML::Mark> key;
};

bool has_line(const YAML::Mark& m) {
  return m.line >= 0;
}

// Bounds on a YAML document once aliases are expanded, so that an alias bomb (nine levels of
// nine aliases: a 300-byte file of 4e8 values) or deep nesting fails fast with a message: the
// values, the bytes of their keys and text, the nesting depth and one scalar's length. The
// shipped configs and scenes have below 2000 values, 6 levels and 200-character strings.
constexpr std::size_t kMaxValues = 1000000;
constexpr std::size_t kMaxBytes = std::size_t{64} << 20;
constexpr std::size_t kMaxDepth = 64;
constexpr std::size_t kMaxScalar = 4096;
// A string checked against a schema `pattern` without a `maxLength` may be at most this long:
// std::regex matches by recursion, one level per character.
constexpr std::size_t kMaxPatternInput = 256;

struct Budget {
  std::size_t values = 0;
  std::size_t bytes = 0;
};

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// [-+]?[0-9]+
bool is_int(std::string_view s) {
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  return all_digits(s);
}

// [-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?
bool is_float(std::string_view s) {
  if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
  const std::size_t e = s.find_first_of("eE");
  const std::string_view mantissa = s.substr(0, e);
  if (e != std::string_view::npos) {
    std::string_view exp = s.substr(e + 1);
    if (!exp.empty() && (exp[0] == '-' || exp[0] == '+')) exp.remove_prefix(1);
    if (!all_digits(exp)) return false;
  }
  const std::size_t dot = mantissa.find('.');
  if (dot == std::string_view::npos) return all_digits(mantissa);
  const std::string_view whole = mantissa.substr(0, dot), frac = mantissa.substr(dot + 1);
  if (whole.empty()) return all_digits(frac);
  return all_digits(whole) && (frac.empty() || all_digits(frac));
}

// YAML 1.2 core schema resolution of a plain scalar.
json resolve_plain(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (s == "null" || s == "Null" || s == "NULL" || s == "~" || s.empty()) return nullptr;
  if (is_int(s)) {
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (errno != ERANGE) return static_cast<std::int64_t>(v);
    return std::strtod(s.c_str(), nullptr);
  }
  if (is_float(s)) {
    const double v = std::strtod(s.c_str(), nullptr);
    if (std::isfinite(v)) return v;
    return s;  // 1e999: not a finite number, so it stays text (and fails a number's schema)
  }
  return s;  // .inf/.nan and everything else stay strings: no non-finite numbers get through
}

[[noreturn]] void too_large(const std::string& what, const std::string& prefix, const Path& path,
                            const YAML::Node& node, const std::string& source) {
  throw ConfigError("`" + display(prefix, path) + "`: " + what + ", at " + location(node, source));
}

// Well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past U+10FFFF). A YAML
// stream is Unicode; a value that is not would come back as an exception from the JSON library
// wherever it is printed.
bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x6  ? 2
                          : (c >> 4) == 0xe  ? 3
                          : (c >> 3) == 0x1e ? 4
                                             : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? c : c & (0x7f >> n);
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3f);
    }
    const std::uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < least[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    i += n;
  }
  return true;
}

[[noreturn]] void too_many_values(const std::string& prefix, const YAML::Node& node,
                                  const std::string& source) {
  too_large("the document expands to more than " + std::to_string(kMaxValues) + " values or " +
                std::to_string(kMaxBytes) + " bytes (aliases repeated within aliases?)",
            prefix, {}, node, source);
}

// The number of values a node expands to, an alias counted each time it is used, saturating at
// kMaxValues + 1. Each distinct node is visited once (an alias is the very node it names, found
// again by its position and identity), so an alias bomb is measured in the time its text takes
// to read instead of the time its expansion would (to_json on 1e6 values: 1 s in Release, over
// 10 s under the sanitizers). Below kMaxDepth only: to_json reports deeper nesting with its path.
class ExpandedValues {
 public:
  std::size_t of(const YAML::Node& node, std::size_t depth) {
    if (depth > kMaxDepth || !node.IsDefined()) return 1;
    if (const std::size_t* known = find(node)) return *known;
    std::size_t n = 1;
    if (node.IsSequence()) {
      for (const YAML::Node& item : node) n = add(n, of(item, depth + 1));
    } else if (node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const YAML::Node value = it->second;
        n = add(n, of(value, depth + 1));
      }
    }
    seen_[node.Mark().pos].push_back({node, n});
    return n;
  }

 private:
  struct Seen {
    YAML::Node node;
    std::size_t values;
  };
  static std::size_t add(std::size_t a, std::size_t b) { return std::min(a + b, kMaxValues + 1); }
  const std::size_t* find(const YAML::Node& node) const {
    const auto at = seen_.find(node.Mark().pos);
    if (at == seen_.end()) return nullptr;
    for (const Seen& s : at->second) {
      if (s.node.is(node)) return &s.values;
    }
    return nullptr;
  }
  std::map<int, std::vector<Seen>> seen_;
};

json to_json(const YAML::Node& node, Path& path, Marks& marks, Budget& budget,
             const std::string& source, const std::string& prefix) {
  if (path.size() > kMaxDepth) {
    const Path top(path.begin(), path.begin() + 2);  // where it starts; the rest is repetition
    too_large("nested more than " + std::to_string(kMaxDepth) + " levels deep", prefix, top, node,
              source);
  }
  std::string pointer = pointer_of(path);
  budget.bytes += pointer.size();
  if (++budget.values > kMaxValues || budget.bytes > kMaxBytes)
    too_many_values(prefix, node, source);
  marks.value[std::move(pointer)] = node.Mark();
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return nullptr;
    case YAML::NodeType::Scalar: {
      const std::string& text = node.Scalar();
      budget.bytes += text.size();
      if (text.size() > kMaxScalar) {
        too_large("a value of " + std::to_string(text.size()) + " characters, more than the " +
                      std::to_string(kMaxScalar) + " allowed",
                  prefix, path, node, source);
      }
      if (!valid_utf8(text))
        too_large("a value that is not valid UTF-8", prefix, path, node, source);
      const std::string& tag = node.Tag();
      if (tag == "!" || tag == "tag:yaml.org,2002:str") return text;  // quoted / !!str
      return resolve_plain(text);
    }
    case YAML::NodeType::Sequence: {
      json out = json::array();
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        path.push_back({std::to_string(i++), true});
        out.push_back(to_json(item, path, marks, budget, source, prefix));
        path.pop_back();
      }
      return out;
    }
    case YAML::NodeType::Map: {
      json out = json::object();
      for (auto it = node.begin(); it != node.end(); ++it) {
        // A copy: `it->` returns a proxy that dies with the statement, and with it `first`.
        const YAML::Node k = it->first;
        if (!k.IsScalar()) {
          throw ConfigError("`" + display(prefix, path) + "`: expected a plain key, got a " +
                            (k.IsMap() ? "mapping" : "list") + ", at " + location(k, source));
        }
        const std::string key = k.Scalar();
        if (key.size() > kMaxPatternInput) {
          too_large("a key of " + std::to_string(key.size()) + " characters, more than the " +
                        std::to_string(kMaxPatternInput) + " allowed",
                    prefix, path, k, source);
        }
        if (!valid_utf8(key)) too_large("a key that is not valid UTF-8", prefix, path, k, source);
        path.push_back({key, false});
        if (out.contains(key)) {
          throw ConfigError("`" + display(prefix, path) + "`: duplicate key, at " +
                            location(k, source));
        }
        marks.key[pointer_of(path)] = k.Mark();
        out[key] = to_json(it->second, path, marks, budget, source, prefix);
        path.pop_back();
      }
      return out;
    }
  }
  return nullptr;
}

// ---- schema navigation ----------------------------------------------------------------------

const json& resolve_ref(const json& schema, const json& root) {
  const json* s = &schema;
  for (int guard = 0; guard < 16 && s->is_object() && s->contains("$ref"); ++guard) {
    const json& r = (*s)["$ref"];
    if (!r.is_string()) break;
    const std::string& ref = r.get_ref<const std::string&>();
    if (ref.empty() || ref[0] != '#') break;  // only local references
    if (ref.size() == 1) {
      s = &root;
      continue;
    }
    try {
      const json::json_pointer ptr(ref.substr(1));
      if (!root.contains(ptr)) break;
      s = &root.at(ptr);
    } catch (const json::exception&) {
      break;  // not a JSON pointer: valijson reports the schema
    }
  }
  return *s;
}

const json& empty_schema() {
  static const json kEmpty = json::object();
  return kEmpty;
}

// Subschema of the child `step` of a value validated by `schema`.
const json& child_schema(const json& schema, const Step& step, const json& root) {
  const json& s = resolve_ref(schema, root);
  if (!s.is_object()) return empty_schema();
  if (step.index) {
    if (!s.contains("items")) return empty_schema();
    const json& items = s["items"];
    if (items.is_array()) {
      const std::size_t i = std::stoul(step.key);
      return i < items.size() ? resolve_ref(items[i], root) : empty_schema();
    }
    return resolve_ref(items, root);
  }
  if (s.contains("properties") && s["properties"].contains(step.key)) {
    return resolve_ref(s["properties"][step.key], root);
  }
  if (s.contains("additionalProperties") && s["additionalProperties"].is_object()) {
    return resolve_ref(s["additionalProperties"], root);
  }
  return empty_schema();
}

// ---- plain-word descriptions ----------------------------------------------------------------

std::vector<std::string> types_of(const json& s) {
  if (!s.contains("type")) return {};
  if (s["type"].is_string()) return {s["type"].get<std::string>()};
  std::vector<std::string> out;
  for (const json& t : s["type"]) out.push_back(t.get<std::string>());
  return out;
}

std::string number_text(const json& v) {
  return v.dump();
}

std::string bounds_phrase(const json& s) {
  std::vector<std::string> parts;
  if (s.contains("exclusiveMinimum")) parts.push_back("> " + number_text(s["exclusiveMinimum"]));
  if (s.contains("minimum")) parts.push_back(">= " + number_text(s["minimum"]));
  if (s.contains("exclusiveMaximum")) parts.push_back("< " + number_text(s["exclusiveMaximum"]));
  if (s.contains("maximum")) parts.push_back("<= " + number_text(s["maximum"]));
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? " and " : " ") + parts[i];
  return out;
}

std::string enum_phrase(const json& s) {
  std::string out = "one of: ";
  bool first = true;
  for (const json& e : s["enum"]) {
    out += (first ? "" : ", ") + (e.is_string() ? e.get<std::string>() : e.dump());
    first = false;
  }
  return out;
}

std::string plural_of(const json& items, const json& root) {
  const json& s = resolve_ref(items, root);
  const std::vector<std::string> t = types_of(s);
  if (t.size() != 1) return "items";
  static const std::map<std::string, std::string> kPlural = {
      {"number", "numbers"},   {"integer", "integers"}, {"string", "names"},
      {"boolean", "booleans"}, {"array", "lists"},      {"object", "mappings"}};
  auto it = kPlural.find(t[0]);
  return it == kPlural.end() ? "items" : it->second;
}

std::string type_phrase(const std::string& type, const json& s, const json& root) {
  if (type == "number") return "a number" + bounds_phrase(s);
  if (type == "integer") return "an integer" + bounds_phrase(s);
  if (type == "boolean") return "true or false";
  if (type == "null") return "null";
  if (type == "object") return "a mapping";
  if (type == "string") return s.contains("enum") ? enum_phrase(s) : "a string";
  if (type == "array") {
    std::string out = "a list";
    const bool fixed =
        s.contains("minItems") && s.contains("maxItems") && s["minItems"] == s["maxItems"];
    const bool at_least = s.contains("minItems") && s["minItems"].get<int>() > 0;
    const bool counted = fixed || at_least || s.contains("maxItems");
    if (fixed) {
      out += " of " + s["minItems"].dump();
    } else if (at_least && s.contains("maxItems")) {
      out += " of " + s["minItems"].dump() + " to " + s["maxItems"].dump();
    } else if (at_least) {
      out += " of at least " + s["minItems"].dump();
    } else if (s.contains("maxItems")) {
      out += " of at most " + s["maxItems"].dump();
    }
    if (s.contains("items") && s["items"].is_object()) {
      out += (counted ? " " : " of ") + plural_of(s["items"], root);
    } else if (counted) {
      out += " items";
    }
    return out;
  }
  return "a " + type;
}

std::string expected_phrase(const json& s, const json& root) {
  const std::vector<std::string> t = types_of(s);
  if (t.empty()) return s.contains("enum") ? enum_phrase(s) : "a valid value";
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    out += (i ? " or " : "") + type_phrase(t[i], s, root);
  }
  return out;
}

// The first item of `array` equal to an earlier one (numbers by value, so 1 and 1.0 are one),
// or null: n log n, where comparing every pair would be quadratic in a hostile list.
const json* first_repeat(const json& array) {
  std::set<std::string> seen;
  for (const json& item : array) {
    std::string key;
    if (item.is_number()) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "n%.17g", item.get<double>());
      key = buf;
    } else {
      key = item.dump();
    }
    if (!seen.insert(std::move(key)).second) return &item;
  }
  return nullptr;
}

std::string found_phrase(const json& v) {
  if (v.is_object()) return "a mapping";
  if (v.is_array())
    return "a list of " + std::to_string(v.size()) + (v.size() == 1 ? " item" : " items");
  if (v.is_null()) return "nothing";
  return v.dump();
}

bool matches_type(const json& v, const std::string& t) {
  if (t == "number") return v.is_number();
  if (t == "integer") {
    if (v.is_number_integer()) return true;
    if (!v.is_number_float()) return false;
    // Whole and within int64 (the range of the integers read from it; a cast from beyond it is
    // undefined behaviour, which UBSan reported for a height of 1.1e21).
    const double d = v.get<double>();
    return std::fabs(d) < 9.2e18 && d == std::trunc(d);
  }
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  return true;
}

// What is wrong with `v` itself against `s` (not its children); the step names the key for an
// unknown-key message. Empty if this node's own constraints hold.
struct Problem {
  std::string text;
  std::optional<Step> key;  // the offending key of an object
};

std::optional<Problem> explain(const json& v, const json& s, const json& root) {
  if (!s.is_object()) return std::nullopt;
  const std::vector<std::string> t = types_of(s);
  if (!t.empty() &&
      std::none_of(t.begin(), t.end(), [&](const std::string& x) { return matches_type(v, x); })) {
    return Problem{"expected " + expected_phrase(s, root) + ", got " + found_phrase(v), {}};
  }
  if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end()) {
    return Problem{"expected " + enum_phrase(s) + ", got " + found_phrase(v), {}};
  }
  if (v.is_number()) {
    const double x = v.get<double>();
    const bool bad = (s.contains("minimum") && x < s["minimum"].get<double>()) ||
                     (s.contains("maximum") && x > s["maximum"].get<double>()) ||
                     (s.contains("exclusiveMinimum") && x <= s["exclusiveMinimum"].get<double>()) ||
                     (s.contains("exclusiveMaximum") && x >= s["exclusiveMaximum"].get<double>());
    if (bad) {
      const std::string what =
          v.is_number_integer() && !t.empty() && t[0] == "integer" ? "an integer" : "a number";
      return Problem{"expected " + what + bounds_phrase(s) + ", got " + found_phrase(v), {}};
    }
  }
  if (v.is_string()) {
    const std::string& str = v.get_ref<const std::string&>();
    if (s.contains("minLength") && str.size() < s["minLength"].get<std::size_t>()) {
      return Problem{"expected a non-empty string, got " + found_phrase(v), {}};
    }
    if (s.contains("maxLength") && str.size() > s["maxLength"].get<std::size_t>()) {
      return Problem{"expected a string of at most " + s["maxLength"].dump() +
                         " characters, got one of " + std::to_string(str.size()),
                     {}};
    }
    if (s.contains("pattern") &&
        !std::regex_search(str, std::regex(s["pattern"].get<std::string>()))) {
      return Problem{"expected a name matching " + s["pattern"].get<std::string>() + ", got " +
                         found_phrase(v),
                     {}};
    }
  }
  if (v.is_array() && s.value("uniqueItems", false)) {
    if (const json* repeat = first_repeat(v)) {
      return Problem{"expected a list without repeats, got " + repeat->dump() + " twice", {}};
    }
  }
  if (v.is_array()) {
    const bool bad = (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>()) ||
                     (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>());
    if (bad) {
      return Problem{"expected " + type_phrase("array", s, root) + ", got " + found_phrase(v), {}};
    }
  }
  if (v.is_object()) {
    const json props = s.value("properties", json::object());
    if (s.contains("additionalProperties") && s["additionalProperties"] == false) {
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (props.contains(it.key())) continue;
        std::string allowed;
        for (auto p = props.begin(); p != props.end(); ++p) {
          allowed += (allowed.empty() ? "" : ", ") + p.key();
        }
        return Problem{"unknown key (expected " +
                           (allowed.empty() ? std::string("no keys") : "one of: " + allowed) + ")",
                       Step{it.key(), false}};
      }
    }
    if (s.contains("required")) {
      for (const json& r : s["required"]) {
        if (!v.contains(r.get<std::string>())) {
          return Problem{"missing required key", Step{r.get<std::string>(), false}};
        }
      }
    }
  }
  return std::nullopt;
}

// ---- defaults -------------------------------------------------------------------------------

// False when the defaults would nest deeper than kMaxDepth: a schema whose object property
// refers back to itself ({"properties": {"a": {"$ref": "#"}}}) has defaults without end.
bool fill_defaults(json& v, const json& schema, const json& root, std::size_t depth = 0) {
  if (depth > kMaxDepth) return false;
  const json& s = resolve_ref(schema, root);
  if (!s.is_object()) return true;
  if (v.is_object() && s.contains("properties")) {
    for (auto p = s["properties"].begin(); p != s["properties"].end(); ++p) {
      const json& ps = resolve_ref(p.value(), root);
      if (!v.contains(p.key())) {
        if (ps.is_object() && ps.contains("default")) {
          v[p.key()] = ps["default"];
        } else if (ps.is_object() && types_of(ps) == std::vector<std::string>{"object"}) {
          v[p.key()] = json::object();
        } else {
          continue;
        }
      }
      if (!fill_defaults(v[p.key()], ps, root, depth + 1)) return false;
    }
  } else if (v.is_array() && s.contains("items") && s["items"].is_object()) {
    for (json& item : v) {
      if (!fill_defaults(item, s["items"], root, depth + 1)) return false;
    }
  }
  return true;
}

// ---- validation -----------------------------------------------------------------------------

// valijson context ("<root>", "[frame]", "[mode]") -> path, using the value to tell indices.
Path path_of(const std::vector<std::string>& context, const json& value) {
  Path out;
  const json* v = &value;
  for (std::size_t i = 1; i < context.size(); ++i) {
    std::string tok = context[i];
    if (tok.size() >= 2 && tok.front() == '[' && tok.back() == ']')
      tok = tok.substr(1, tok.size() - 2);
    const bool index = v && v->is_array();
    out.push_back({tok, index});
    if (v && index) {
      const std::size_t k = std::stoul(tok);
      v = k < v->size() ? &(*v)[k] : nullptr;
    } else if (v && v->is_object() && v->contains(tok)) {
      v = &(*v)[tok];
    } else {
      v = nullptr;
    }
  }
  return out;
}

std::string line_of(const Path& path, bool key, const Marks* marks, const std::string& source) {
  if (!marks) return source;
  Path p = path;
  while (true) {
    const std::string ptr = pointer_of(p);
    const auto& table = key ? marks->key : marks->value;
    auto it = table.find(ptr);
    if (it != table.end() && has_line(it->second)) {
      return source + ":" + std::to_string(it->second.line + 1);
    }
    key = false;
    if (p.empty()) return source;
    p.pop_back();
  }
}

// The most characters a string may have before valijson sees it: its schema's maxLength, and
// kMaxPatternInput where a pattern applies to it.
std::size_t string_limit(const json& s, const json& root) {
  std::size_t limit = std::numeric_limits<std::size_t>::max();
  if (!s.is_object()) return limit;
  if (s.contains("maxLength") && s["maxLength"].is_number_unsigned()) {
    limit = s["maxLength"].get<std::size_t>();
  }
  bool pattern = s.contains("pattern");
  for (const char* k : {"anyOf", "oneOf", "allOf"}) {
    if (!s.contains(k) || !s[k].is_array()) continue;
    for (const json& branch : s[k]) {
      const json& b = resolve_ref(branch, root);
      pattern = pattern || (b.is_object() && b.contains("pattern"));
    }
  }
  return pattern ? std::min(limit, kMaxPatternInput) : limit;
}

// A list longer than its schema's maxItems, or with a repeat where uniqueItems holds: the
// message validation gives, at the list's line.
void check_list(const json& v, const json& s, const json& root, const Path& path,
                const std::string& source, const std::string& prefix, const Marks* marks) {
  if (!s.is_object()) return;
  const auto where = [&] { return ", at " + line_of(path, false, marks, source); };
  if (s.contains("maxItems") && s["maxItems"].is_number_unsigned() &&
      v.size() > s["maxItems"].get<std::size_t>()) {
    throw ConfigError("`" + display(prefix, path) + "`: expected " + type_phrase("array", s, root) +
                      ", got " + found_phrase(v) + where());
  }
  if (s.value("uniqueItems", false)) {
    if (const json* repeat = first_repeat(v)) {
      throw ConfigError("`" + display(prefix, path) + "`: expected a list without repeats, got " +
                        repeat->dump() + " twice" + where());
    }
  }
}

// Sizes first: no long string reaches std::regex (valijson's `pattern`), and no long or
// repeating list reaches valijson's `uniqueItems`, which reports every equal pair (a config of
// 4000 empty items took 9 s and 1.7 GB before this check).
void check_lengths(const json& v, const json& schema, const json& root, Path& path,
                   const std::string& source, const std::string& prefix, const Marks* marks) {
  const json& s = resolve_ref(schema, root);
  if (v.is_string()) {
    const std::size_t n = v.get_ref<const std::string&>().size();
    const std::size_t limit = string_limit(s, root);
    if (n > limit) {
      throw ConfigError("`" + display(prefix, path) + "`: expected a string of at most " +
                        std::to_string(limit) + " characters, got one of " + std::to_string(n) +
                        ", at " + line_of(path, false, marks, source));
    }
  } else if (v.is_array()) {
    check_list(v, s, root, path, source, prefix, marks);
    for (std::size_t i = 0; i < v.size(); ++i) {
      path.push_back({std::to_string(i), true});
      check_lengths(v[i], child_schema(s, path.back(), root), root, path, source, prefix, marks);
      path.pop_back();
    }
  } else if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      path.push_back({it.key(), false});
      check_lengths(*it, child_schema(s, path.back(), root), root, path, source, prefix, marks);
      path.pop_back();
    }
  }
}

// Values made from schema text, by that text: a process checks the same few schemas again and
// again, and parsing them is most of a load's time. A text that fails to make a value is not
// kept, so it fails the same way each time. Bounded: past 64 texts or 8 MiB of them the cache
// starts over (values in use stay alive through their shared_ptr). Thread-safe.
template <typename V>
class SchemaCache {
 public:
  template <typename Make>
  std::shared_ptr<const V> get(std::string key, Make make) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = values_.find(key);
      if (it != values_.end()) return it->second;
    }
    std::shared_ptr<const V> value = make();  // outside the lock: it may throw, and takes long
    std::lock_guard<std::mutex> lock(mutex_);
    if (values_.size() >= kMaxTexts || bytes_ + key.size() > kMaxBytes) {
      values_.clear();
      bytes_ = 0;
    }
    bytes_ += key.size();
    values_.emplace(std::move(key), value);
    return value;
  }

 private:
  static constexpr std::size_t kMaxTexts = 64;
  static constexpr std::size_t kMaxBytes = std::size_t{8} << 20;
  std::mutex mutex_;
  std::unordered_map<std::string, std::shared_ptr<const V>> values_;
  std::size_t bytes_ = 0;
};

// valijson's form of a schema (its tree of constraints), by the schema's text: building it took
// 40 % of a scene's load and 25 % of a config's (Release, perf).
std::shared_ptr<const valijson::Schema> compiled(const json& schema, const std::string& source,
                                                 const std::string& prefix) {
  static auto* const cache = new SchemaCache<valijson::Schema>;  // never destroyed: no exit order
  return cache->get(schema.dump(), [&] {
    auto parsed = std::make_shared<valijson::Schema>();
    try {
      valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
      valijson::adapters::NlohmannJsonAdapter schema_adapter(schema);
      parser.populateSchema(schema_adapter, *parsed);
    } catch (const std::exception& e) {
      throw ConfigError("`" + display(prefix, {}) + "`: its schema is not a valid JSON Schema (" +
                        e.what() + "), for " + source);
    }
    return std::shared_ptr<const valijson::Schema>(std::move(parsed));
  });
}

json validate(json value, const json& schema, const std::string& source, const std::string& prefix,
              const Marks* marks) {
  const std::shared_ptr<const valijson::Schema> parsed = compiled(schema, source, prefix);
  Path checked;
  check_lengths(value, schema, schema, checked, source, prefix, marks);
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(value);
  if (!validator.validate(*parsed, target, &results)) {
    // Explain each reported node in plain words; report the first one in document order.
    std::optional<std::pair<std::size_t, std::string>> best;  // (line key, message)
    std::string fallback;
    std::size_t fallback_depth = 0;
    for (const auto& error : results) {
      const Path path = path_of(error.context, value);
      const json* v = &value;
      const json* s = &resolve_ref(schema, schema);
      for (const Step& step : path) {
        if (!v) break;
        if (step.index && v->is_array() && std::stoul(step.key) < v->size()) {
          v = &(*v)[std::stoul(step.key)];
        } else if (!step.index && v->is_object() && v->contains(step.key)) {
          v = &(*v)[step.key];
        } else {
          v = nullptr;
          break;
        }
        s = &child_schema(*s, step, schema);
      }
      if (!v) continue;
      if (path.size() + 1 > fallback_depth) {
        fallback_depth = path.size() + 1;
        fallback = "`" + display(prefix, path) + "`: " + error.description + ", at " +
                   line_of(path, false, marks, source);
      }
      const std::optional<Problem> problem = explain(*v, *s, schema);
      if (!problem) continue;
      Path where = path;
      if (problem->key) where.push_back(*problem->key);
      const bool is_key = problem->key.has_value() && v->contains(problem->key->key);
      std::size_t order = static_cast<std::size_t>(-1);
      if (marks) {
        const auto& table = is_key ? marks->key : marks->value;
        auto it = table.find(pointer_of(is_key ? where : path));
        if (it != table.end() && has_line(it->second)) {
          order = static_cast<std::size_t>(it->second.pos);
        }
      }
      const std::string msg = "`" + display(prefix, where) + "`: " + problem->text + ", at " +
                              line_of(is_key ? where : path, is_key, marks, source);
      if (!best || order < best->first) best = std::make_pair(order, msg);
    }
    if (best) throw ConfigError(best->second);
    throw ConfigError(fallback.empty() ? "`" + display(prefix, {}) + "`: invalid, at " + source
                                       : fallback);
  }
  if (!fill_defaults(value, schema, schema)) {
    throw ConfigError("`" + display(prefix, {}) + "`: the defaults of its schema nest more than " +
                      std::to_string(kMaxDepth) + " levels deep (a $ref back to itself?), for " +
                      source);
  }
  return value;
}

}  // namespace

std::string location(const YAML::Node& node, const std::string& source) {
  const YAML::Mark m = node.Mark();
  return has_line(m) ? source + ":" + std::to_string(m.line + 1) : source;
}

nlohmann::json validate_yaml(const YAML::Node& node, const nlohmann::json& schema,
                             const std::string& source, const std::string& key_prefix) {
  if (ExpandedValues().of(node, 0) > kMaxValues) too_many_values(key_prefix, node, source);
  Marks marks;
  Path path;
  Budget budget;
  json value = to_json(node, path, marks, budget, source, key_prefix);
  return validate(std::move(value), schema, source, key_prefix, &marks);
}

nlohmann::json validate_json(const nlohmann::json& value, const nlohmann::json& schema,
                             const std::string& source, const std::string& key_prefix) {
  return validate(value, schema, source, key_prefix, nullptr);
}

namespace {

// Where each document of a stream starts (its first node), from yaml-cpp's events, without
// building nodes. Not YAML::LoadAll: on some malformed streams (a line starting with `,`)
// yaml-cpp 0.7 keeps reporting one more empty document, and LoadAll collects them until memory
// runs out (15 GB in a minute for a 35-byte config).
class DocumentStarts : public YAML::EventHandler {
 public:
  const std::vector<YAML::Mark>& starts() const { return starts_; }
  void OnDocumentStart(const YAML::Mark&) override { pending_ = true; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (pending_) starts_.push_back(m);
    pending_ = false;
  }
  std::vector<YAML::Mark> starts_;
  bool pending_ = false;
};

}  // namespace

YAML::Node parse_yaml_string(const std::string& text, const std::string& source) {
  DocumentStarts documents;
  YAML::Node root;
  try {
    // Two documents are enough to refuse the stream, and stopping there bounds yaml-cpp.
    std::istringstream in(text);
    YAML::Parser parser(in);
    for (int i = 0; i < 2 && parser.HandleNextDocument(documents); ++i) {
    }
    root = YAML::Load(text);  // the first document only
  } catch (const YAML::Exception& e) {
    std::string where = source;
    if (e.mark.line >= 0) {
      where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    }
    throw ConfigError("YAML syntax error at " + where + ": " + e.msg);
  }
  // A second document would otherwise be dropped without a word.
  if (documents.starts().size() > 1) {
    const YAML::Mark second = documents.starts()[1];
    throw ConfigError("`(top level)`: expected one YAML document, got more (the second at " +
                      (has_line(second) ? source + ":" + std::to_string(second.line + 1) : source) +
                      "); remove the `---` line");
  }
  return root;
}

YAML::Node parse_yaml_file(const std::string& path) {
  std::string text, reason;
  if (!io::read_regular_file(path, io::kMaxYamlBytes, &text, &reason)) {
    throw ConfigError("cannot read `" + path + "`: " + reason);
  }
  return parse_yaml_string(text, path);
}

std::string load_schema_file(const std::string& name) {
  if (const char* embedded = embedded_schema(name)) return embedded;
  throw ConfigError("no schema `" + name + "` is embedded in the library");
}

nlohmann::json parse_schema_text(const std::string& text, const std::string& what) {
  return *parsed_schema_text(text, what);
}

std::shared_ptr<const nlohmann::json> parsed_schema_text(const std::string& text,
                                                         const std::string& what) {
  static auto* const cache = new SchemaCache<json>;  // never destroyed: no exit order
  return cache->get(text, [&] {
    try {
      return std::make_shared<const json>(json::parse(text));
    } catch (const json::parse_error& e) {
      throw ConfigError("schema of " + what + " is not valid JSON: " + e.what());
    }
  });
}

}  // namespace primgrasp::config
