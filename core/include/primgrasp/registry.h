// primgrasp/registry.h -- finds, checks and loads plugins.
//
// Search path, in order: directories added with add_search_path() (e.g. `plugin_paths` of the
// config), then each directory of the PRIMGRASP_PLUGIN_PATH environment variable (':'
// separated), then the default directory next to the core library (lib/primgrasp/plugins, both
// in the build tree and under an install prefix). A plugin named NAME of kind KIND lives in a
// file `pg_<KIND>_<NAME>.so` (KIND = primitive | robot | intent_scorer | segmenter |
// grasp_strategy); the first match on the path wins.
//
// Every instance returned by create_*() keeps its shared object loaded for as long as it lives.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "primgrasp/export.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

struct PluginInfo {
  PluginKind kind = PluginKind::kPrimitive;
  std::string name;
  std::string version;
  std::uint32_t abi_version = 0;
  std::string file;           // absolute path, or "<static>"
  std::string config_schema;  // JSON Schema text
  bool thread_safe = true;
  std::vector<std::string> serves;  // grasp_strategy: the primitive types it serves, in order
};

class PRIMGRASP_EXPORT PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Prepends `dir` to the search path (later calls come first).
  void add_search_path(const std::string& dir);
  std::vector<std::string> search_path() const;

  // Registers a statically linked plugin; runs the same descriptor checks as loading.
  // Throws PluginError. Static plugins are found before the search path.
  void add_static(const PluginDescriptor* descriptor);

  // Everything on the search path (each pg_*.so): valid plugins in `found`, one message per
  // file that fails the checks in `problems`.
  struct Listing {
    std::vector<PluginInfo> found;
    std::vector<std::string> problems;
  };
  Listing list() const;

  // Finds and checks (loading it) the plugin; throws PluginError naming what was searched.
  PluginInfo find(PluginKind kind, const std::string& name) const;

  // `config` must already be validated against the plugin's schema (load_config does it).
  std::shared_ptr<Primitive> create_primitive(const std::string& name,
                                              const nlohmann::json& config) const;
  std::shared_ptr<RobotAdapter> create_robot_adapter(const std::string& name,
                                                     const nlohmann::json& config) const;
  std::shared_ptr<IntentScorer> create_intent_scorer(const std::string& name,
                                                     const nlohmann::json& config) const;
  std::shared_ptr<Segmenter> create_segmenter(const std::string& name,
                                              const nlohmann::json& config) const;
  std::shared_ptr<GraspStrategy> create_grasp_strategy(const std::string& name,
                                                       const nlohmann::json& config) const;

  // Loads one file and checks its descriptor: entry point present, ABI version, a known kind,
  // a valid name, the factory of its kind and, for a grasp strategy, the types it serves. Throws
  // PluginError naming the file and versions.
  static PluginInfo inspect(const std::string& file);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace primgrasp
