// The config error a plugin's subtree gives through load_config_string: what a deployment sees
// for a value out of the range its schema declares, or a rule between keys its factory checks.
#pragma once

#include <string>

#include "box_paper.h"
#include "cylinder_paper.h"
#include "parallel_gripper.h"
#include "primgrasp/config.h"
#include "primgrasp/error.h"
#include "primgrasp/registry.h"
#include "sphere_paper.h"

namespace primgrasp::testing {

// The ConfigError message of loading `yaml` (as "deploy.yaml") and building a detector from it,
// with `primitive`, the paper's three grasp strategies and the default robot registered
// statically; "" when both succeed. Link pg_grasp_strategy_{sphere,cylinder,box}_paper_impl.
inline std::string config_error(const std::string& yaml, const PluginDescriptor* primitive) {
  PluginRegistry registry;
  registry.add_static(primitive);
  registry.add_static(parallel_gripper_descriptor());
  for (const PluginDescriptor* s :
       {sphere_paper_descriptor(), cylinder_paper_descriptor(), box_paper_descriptor()}) {
    registry.add_static(s);
  }
  try {
    const DeploymentConfig config = load_config_string(yaml, "deploy.yaml", registry);
    for (const std::string& name : config.primitives) {
      (void)registry.create_primitive(name, config.plugin_configs.at(name));
    }
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace primgrasp::testing
