// sphere_paper.h -- the grasp strategy of Table II for the sphere primitive: Side and Top.
//
// Tests and static builds use this header directly: link pg_grasp_strategy_sphere_paper_impl
// and call
//
//   auto grasps = primgrasp::make_sphere_paper({{"clear_support", false}});
//
// Keys left out take their defaults (docs/primitives.md, "Clear of the table").
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

// JSON Schema (draft 7) of the `sphere_paper` config subtree, with every default.
const char* sphere_paper_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_sphere_paper(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_sphere_paper.so; for
// PluginRegistry::add_static().
const PluginDescriptor* sphere_paper_descriptor();

}  // namespace primgrasp
