// The Provenance a Detector gives its detections (primgrasp/provenance.h).
#pragma once

#include <memory>

#include "primgrasp/config.h"
#include "primgrasp/provenance.h"

namespace primgrasp {
class PluginRegistry;
class RobotAdapter;
}  // namespace primgrasp

namespace primgrasp::internal {

// The version, the robot (probing `robot` once for its tool-frame axes), the configured plugins
// as `registry` finds them, and the effective config with its digest.
std::shared_ptr<const Provenance> describe(const DeploymentConfig& config,
                                           const PluginRegistry& registry,
                                           const RobotAdapter& robot);

}  // namespace primgrasp::internal
