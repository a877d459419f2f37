// primgrasp/plugin.h -- the plugin ABI: a C entry point returning a descriptor.
//
// A plugin is a shared object that exports
//
//   extern "C" const primgrasp::PluginDescriptor* primgrasp_plugin_descriptor();
//
// (write PRIMGRASP_PLUGIN(my_descriptor_function) in one .cpp). The loader checks
// `abi_version == kPluginAbiVersion`, the kind it was asked for and a non-null factory, and
// refuses the file otherwise with one message naming the file and the versions. The same
// descriptor function can be linked statically and registered with
// PluginRegistry::add_static(), which runs the same checks.
//
// Plugins are compiled against the same compiler and C++ standard library as the core: the
// descriptor passes C++ types. Bump kPluginAbiVersion on any change to this file, the
// interfaces, or the value types in primgrasp/types.h.
#pragma once

#include <cstdint>
#include <memory>

#include <nlohmann/json_fwd.hpp>

#include "primgrasp/export.h"

namespace primgrasp {

class Primitive;
class RobotAdapter;
class IntentScorer;
class Segmenter;
class GraspStrategy;

// The version of this ABI; a plugin built against another is refused. CHANGELOG.md lists what
// each version changed.
inline constexpr std::uint32_t kPluginAbiVersion = 9;

enum class PluginKind : std::uint32_t {
  kPrimitive = 1,
  kRobotAdapter = 2,
  kIntentScorer = 3,
  kSegmenter = 4,
  kGraspStrategy = 5,
};
// "primitive", "robot", "intent_scorer", "segmenter", "grasp_strategy"
PRIMGRASP_EXPORT const char* to_string(PluginKind kind);

// Factories take the plugin's config subtree, already validated against `config_schema` with
// the schema's defaults filled in, and throw ConfigError for what a schema cannot express.
using PrimitiveFactory = std::unique_ptr<Primitive> (*)(const nlohmann::json& config);
using RobotAdapterFactory = std::unique_ptr<RobotAdapter> (*)(const nlohmann::json& config);
using IntentScorerFactory = std::unique_ptr<IntentScorer> (*)(const nlohmann::json& config);
using SegmenterFactory = std::unique_ptr<Segmenter> (*)(const nlohmann::json& config);
using GraspStrategyFactory = std::unique_ptr<GraspStrategy> (*)(const nlohmann::json& config);

struct PluginDescriptor {
  std::uint32_t abi_version = kPluginAbiVersion;
  PluginKind kind = PluginKind::kPrimitive;
  const char* name = "";             // unique per kind, [a-z0-9_]+; the key of its config subtree
  const char* version = "0.0.0";     // the plugin's own semantic version
  const char* config_schema = "{}";  // JSON Schema (draft 7) text of the config subtree
  PrimitiveFactory make_primitive = nullptr;         // set iff kind == kPrimitive
  RobotAdapterFactory make_robot_adapter = nullptr;  // set iff kind == kRobotAdapter
  bool thread_safe = true;                           // const calls may run concurrently
  // Last, so that existing aggregate initialisers of the fields above stay valid.
  IntentScorerFactory make_intent_scorer = nullptr;    // set iff kind == kIntentScorer
  SegmenterFactory make_segmenter = nullptr;           // set iff kind == kSegmenter
  GraspStrategyFactory make_grasp_strategy = nullptr;  // set iff kind == kGraspStrategy
  // kGraspStrategy only: the primitive types (Primitive::type()) whose models the strategy
  // takes, separated by single spaces, each [a-z0-9_]+ ("cylinder", "box cylinder"); at least
  // one. Empty for the other kinds.
  const char* serves = "";
};

}  // namespace primgrasp

#define PRIMGRASP_PLUGIN_ENTRY_NAME "primgrasp_plugin_descriptor"

// Exports the C entry point from a plugin built as a shared object. When the plugin is linked
// statically (PRIMGRASP_STATIC_PLUGINS defined), the macro expands to nothing and the host
// registers `fn()` with PluginRegistry::add_static().
#if defined(PRIMGRASP_STATIC_PLUGINS)
#define PRIMGRASP_PLUGIN(fn)
#else
#define PRIMGRASP_PLUGIN(fn)                                                             \
  extern "C" __attribute__((visibility("default"))) const ::primgrasp::PluginDescriptor* \
  primgrasp_plugin_descriptor() {                                                        \
    return fn();                                                                         \
  }
#endif
