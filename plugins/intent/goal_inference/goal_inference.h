// goal_inference.h -- probabilistic goal inference over the candidate grasps: a posterior that
// accumulates, step by step, each step's progress toward each grasp under a noisy-rational
// (Boltzmann) user model (docs/intent.md).
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/intent_scorer.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

const char* goal_inference_schema();
// The factory; throws ConfigError naming `goal_inference.<key>`. Missing keys take the
// schema's defaults.
std::unique_ptr<IntentScorer> make_goal_inference(const nlohmann::json& config);
const PluginDescriptor* goal_inference_descriptor();

}  // namespace primgrasp
