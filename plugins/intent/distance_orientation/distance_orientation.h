// distance_orientation.h -- the paper's Sec. V confidence of a candidate grasp: (1) the
// Euclidean distance from the end effector to the grasp position and (2) the alignment of the
// end-effector orientation with the grasp pose (docs/intent.md).
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/intent_scorer.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

const char* distance_orientation_schema();
// The factory; throws ConfigError naming `distance_orientation.<key>`. Missing keys take the
// schema's defaults.
std::unique_ptr<IntentScorer> make_distance_orientation(const nlohmann::json& config);
const PluginDescriptor* distance_orientation_descriptor();

}  // namespace primgrasp
