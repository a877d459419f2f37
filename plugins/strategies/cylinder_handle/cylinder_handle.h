// cylinder_handle.h -- a grasp strategy beyond the paper for the cylinder primitive: the
// handle of a cylinder with a protrusion (a mug, a jug), approached from the handle's side
// toward the axis and closed across the handle, the fingertips short of the body. It reads the
// model layout of plugins/primitives/cylinder/cylinder.h (protrusion, protrusion_direction,
// protrusion_points) and makes one group, `handle` (docs/primitives.md, "Beyond the paper").
//
// Tests and static builds use this header directly: link pg_grasp_strategy_cylinder_handle_impl
// and call
//
//   auto grasps = primgrasp::make_cylinder_handle({{"body_clearance", 0.004}});
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp {

struct CylinderHandleOptions {
  double body_clearance = 0.005;  // m the fingertips stay off the body behind the handle
  double min_grip_depth = 0.008;  // m of the handle, from its outside inward, the fingers hold
  bool clear_support = true;      // the grasp raised clear of the table (support_clearance.h)
};

// The `handle` grasp of a cylinder model fitted to `cluster` (its protrusion_points index the
// cluster), or the group missing with its reason: face_not_found without a protrusion,
// invalid_model for a model or indices it cannot use, other when the handle points down or the
// fingers cannot hold min_grip_depth of it. Base frame, metres. `support`: the table's height
// (base z) the hand keeps clear of; NaN: none. Never throws.
GraspSet cylinder_handle_grasps(const PrimitiveModel& model, const Cluster& cluster,
                                const CylinderHandleOptions& options, const RobotAdapter& robot,
                                double support);

// JSON Schema (draft 7) of the `cylinder_handle` config subtree, with every default.
const char* cylinder_handle_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_cylinder_handle(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_cylinder_handle.so.
const PluginDescriptor* cylinder_handle_descriptor();

}  // namespace primgrasp
