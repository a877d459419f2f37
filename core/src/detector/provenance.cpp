#include "detector/provenance.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/version.h"

namespace primgrasp {

const char* library_version() {
  return PRIMGRASP_VERSION;
}

namespace internal {
namespace {

// "+z" when column c of the pose's rotation is along +direction (within 1e-6), etc.
std::string axis_along(const Eigen::Matrix4d& pose, const Eigen::Vector3d& direction) {
  static const char* const kNames[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    const double d = pose.block<3, 1>(0, c).dot(direction);
    if (std::abs(std::abs(d) - 1.0) < 1e-6) return std::string(d > 0 ? "+" : "-") + kNames[c];
  }
  return "";
}

RobotDescription describe_robot(const DeploymentConfig& config, const PluginInfo& info,
                                const RobotAdapter& robot) {
  RobotDescription r;
  r.gripper_file = config.gripper_file;
  r.name = config.gripper_file.empty() ? config.robot
                                       : std::filesystem::path(config.gripper_file).stem().string();
  r.adapter = info.name;
  r.adapter_version = info.version;
  r.max_opening = robot.max_opening();
  r.min_opening = robot.min_opening();
  r.finger_offset = robot.finger_offset();
  GraspRequest probe;  // a top grasp: approach -Z, closing +X (orthogonal, both unit)
  probe.approach = -Eigen::Vector3d::UnitZ();
  probe.closing = Eigen::Vector3d::UnitX();
  probe.object_width = 0.5 * (r.min_opening + r.max_opening);
  try {
    const Grasp g = robot.make_grasp(probe);
    r.approach_axis = axis_along(g.pose, probe.approach);
    r.closing_axis = axis_along(g.pose, probe.closing);
  } catch (const std::exception&) {  // the detection reports the adapter's errors itself
  }
  return r;
}

PluginUse use_of(const PluginInfo& info) {
  return {to_string(info.kind), info.name, info.version, info.file};
}

}  // namespace

std::shared_ptr<const Provenance> describe(const DeploymentConfig& config,
                                           const PluginRegistry& registry,
                                           const RobotAdapter& robot) {
  auto p = std::make_shared<Provenance>();
  p->version = library_version();
  for (const std::string& name : config.primitives) {
    p->plugins.push_back(use_of(registry.find(PluginKind::kPrimitive, name)));
  }
  std::vector<std::string> strategies;  // each once, in the order of their first use
  for (const auto& [type, names] : config.strategies) {
    const auto& prims = config.primitives;
    if (std::find(prims.begin(), prims.end(), type) == prims.end()) continue;  // not loaded
    for (const std::string& name : names) {
      if (std::find(strategies.begin(), strategies.end(), name) != strategies.end()) continue;
      strategies.push_back(name);
      p->plugins.push_back(use_of(registry.find(PluginKind::kGraspStrategy, name)));
    }
  }
  const PluginInfo robot_info = registry.find(PluginKind::kRobotAdapter, config.robot);
  p->plugins.push_back(use_of(robot_info));
  p->robot = describe_robot(config, robot_info, robot);
  p->config_source = config.source;
  p->config = config_to_json(config);
  p->config_digest = config_digest(config);
  return p;
}

}  // namespace internal
}  // namespace primgrasp
