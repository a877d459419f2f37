// box_paper.h -- the grasp strategy of Table IV for the box primitive: Side grasps on the fitted
// faces whose normal is along +-v1, a Top grasp on the face along +Z. It reads the model layout
// of plugins/primitives/box/box.h (v0, v1, obb_*, num_planes, plane_<i>_*).
//
// Tests and static builds use this header directly: link pg_grasp_strategy_box_paper_impl and
// call
//
//   auto grasps = primgrasp::make_box_paper({{"direction_tolerance_deg", 20}});
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

// JSON Schema (draft 7) of the `box_paper` config subtree, with every default.
const char* box_paper_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_box_paper(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_box_paper.so.
const PluginDescriptor* box_paper_descriptor();

}  // namespace primgrasp
