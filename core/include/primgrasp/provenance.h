// primgrasp/provenance.h -- what produced a Detection: the library's version, the robot
// adapter, the loaded plugins and the effective config (docs/cli.md, "Output").
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

// The primgrasp version the library was built as, "x.y.z" (PRIMGRASP_VERSION of version.h).
PRIMGRASP_EXPORT const char* library_version();

struct PluginUse {
  std::string kind;  // to_string(PluginKind): "primitive", "robot"
  std::string name;
  std::string version;  // x.y.z, from the plugin's descriptor
  std::string file;     // the module it was loaded from, or "<static>"
};

struct RobotDescription {
  std::string name;             // as `robot` names it: a gripper file's name, or the adapter
  std::string gripper_file;     // the gripper file, "" when `robot` names the adapter
  std::string adapter;          // the robot adapter plugin
  std::string adapter_version;  // its version
  double max_opening = kNaN;    // Omega, m
  double min_opening = kNaN;    // m
  double finger_offset = kNaN;  // |g'_p - g_p|, m
  // The tool-frame columns along the approach and along the closing direction (g1 -> g2):
  // "+x", "-x", "+y", ..., found by asking the adapter for one grasp; "" when neither axis is
  // one of the pose's columns.
  std::string approach_axis;
  std::string closing_axis;
};

struct Provenance {
  std::string version;  // library_version()
  RobotDescription robot;
  std::vector<PluginUse> plugins;  // the configured primitives in order, then the adapter
  std::string config_source;       // the file the config came from, or "<defaults>"
  std::string config_digest;       // config_digest() (primgrasp/config.h)
  nlohmann::json config;           // config_to_json(): written whole with --embed-config
};

}  // namespace primgrasp
