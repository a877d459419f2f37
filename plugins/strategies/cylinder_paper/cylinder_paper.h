// cylinder_paper.h -- the grasp strategy of Table III for the cylinder primitive: Side (or Side
// opposite a protrusion) and Top for an upright cylinder, Pinch for one wider than the gripper,
// Top for a lateral one. It reads the model layout of plugins/primitives/cylinder/cylinder.h.
//
// Tests and static builds use this header directly: link
// pg_grasp_strategy_cylinder_paper_impl and call
//
//   auto grasps = primgrasp::make_cylinder_paper({{"pinch_wall", 0.005}});
#pragma once

#include <limits>

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp {

struct CylinderGraspOptions {
  double pinch_wall = 0.01;   // object_width of a pinch grasp (the rim), m
  bool clear_support = true;  // grasps raised clear of the table (support_clearance.h)
};

// Table III for a cylinder model, with the groups it does not make and why (every group
// invalid_model when the model is unusable). `support`: the table's height (base z, m) that
// the grasps keep the hand clear of (docs/primitives.md, "Clear of the table"); NaN: none.
// `rim`: the height (base z, m) of the object's highest point; a pinch grasp holds the rim
// there when the model's top, c_c + c_h / 2 (Table III), lies higher. NaN: the model's top.
GraspSet cylinder_grasps(const PrimitiveModel& model, const CylinderGraspOptions& options,
                         const RobotAdapter& robot, double support = 0.0,
                         double rim = std::numeric_limits<double>::quiet_NaN());

// JSON Schema (draft 7) of the `cylinder_paper` config subtree, with every default.
const char* cylinder_paper_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_cylinder_paper(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_cylinder_paper.so.
const PluginDescriptor* cylinder_paper_descriptor();

}  // namespace primgrasp
