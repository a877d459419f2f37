// primgrasp/config.h -- one YAML file configures a deployment.
//
// load_config() parses the YAML, validates the core keys against schemas/config.schema.json,
// finds the listed plugins on the search path, validates each plugin's subtree against the
// schema the plugin declares, and fills every default. Any violation is a ConfigError whose
// message names the key, what was expected, what was found, and file:line.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/export.h"
#include "primgrasp/options.h"

namespace primgrasp {

class PluginRegistry;

struct DeploymentConfig {
  std::string source = "<defaults>";      // file the config came from
  std::vector<std::string> plugin_paths;  // extra plugin directories, as given
  FrameOptions frame;
  SupportPlaneOptions support_plane;
  WorkspaceOptions workspace;
  ClusteringOptions clustering;
  OutlierRemovalOptions outlier_removal;
  SmoothingOptions smoothing;
  SelectionOptions selection;
  CollisionOptions collision;
  // Threads per frame for the per-cluster stages (filtering, selection, fit, grasps); 1 (the
  // default) runs them in order on the caller's thread. Results do not depend on it.
  int threads = 1;
  std::vector<std::string> primitives{"sphere", "cylinder", "box"};  // primitive plugins, by name
  // Per primitive type (each of `primitives`), the grasp strategy plugins that make its grasps,
  // run in this order (docs/config.md, `strategies`). A type the file leaves out takes its
  // default: the paper's table (sphere_paper, cylinder_paper, box_paper); a type without a
  // default must be listed.
  std::map<std::string, std::vector<std::string>> strategies{
      {"sphere", {"sphere_paper"}}, {"cylinder", {"cylinder_paper"}}, {"box", {"box_paper"}}};
  std::string robot = "parallel_gripper";  // robot adapter plugin, by name
  std::string segmenter = "euclidean";     // segmenter plugin, by name (primgrasp/segmenter.h)
  // The gripper file that `robot` named (docs/robots.md), else empty. When set, `robot` holds
  // the plugin the file names and that plugin's subtree holds the file's settings.
  std::string gripper_file;
  // Each loaded plugin's config subtree (top-level key = plugin name), validated and with the
  // plugin schema's defaults filled in.
  std::map<std::string, nlohmann::json> plugin_configs;
};

// Throws ConfigError (unreadable file, YAML syntax, schema violation, unknown key) and
// PluginError (a listed plugin cannot be loaded). `registry` gets the config's plugin_paths.
PRIMGRASP_EXPORT DeploymentConfig load_config(const std::string& path, PluginRegistry& registry);
PRIMGRASP_EXPORT DeploymentConfig load_config_string(const std::string& yaml,
                                                     const std::string& source_name,
                                                     PluginRegistry& registry);
// The config with every default (no file): what `primgrasp config default` prints.
PRIMGRASP_EXPORT DeploymentConfig default_config(PluginRegistry& registry);
// A commented YAML document with every key and its default, generated from the schemas.
PRIMGRASP_EXPORT std::string default_config_yaml(PluginRegistry& registry);

// The effective config as a document load_config accepts (as JSON, which is YAML): every core
// key with its value in `config` (not only those the file set), `robot` as the adapter plugin
// (a gripper file's settings are in that plugin's subtree), and every plugin subtree. Keys in
// a fixed (sorted) order, so equal configs give equal text.
PRIMGRASP_EXPORT nlohmann::json config_to_json(const DeploymentConfig& config);
// "fnv1a64:<16 hex digits>" of config_to_json(config).dump(): tells two configs apart (not a
// cryptographic hash).
PRIMGRASP_EXPORT std::string config_digest(const DeploymentConfig& config);

}  // namespace primgrasp
