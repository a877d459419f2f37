// cylinder_rim.h -- a grasp strategy beyond the paper for the cylinder primitive: a pinch from
// above across the wall at the rim of an upright open container (a cup, a glass, a jar without
// its lid), made only when the cluster shows the container open: its wall is seen over more of
// the circumference than the outside of a cylinder can show from one viewpoint (so the inside
// of the far wall is seen through the opening), and no lid covers the top. It reads the model
// layout of plugins/primitives/cylinder/cylinder.h and makes one group, `rim` (docs/primitives.md,
// "Beyond the paper").
//
// Tests and static builds use this header directly: link pg_grasp_strategy_cylinder_rim_impl
// and call
//
//   auto grasps = primgrasp::make_cylinder_rim({{"wall", 0.003}});
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp {

struct CylinderRimOptions {
  double wall = 0.005;              // m, the wall's thickness between the fingers (object_width)
  double top_band = 0.01;           // m below the top that counts as the top
  double min_wall_arc_deg = 220.0;  // degrees of wall seen below the top band: open
  double max_lid_fraction = 0.05;   // of the top band's points, at most this many on a lid
  int min_top_points = 20;          // points in the top band: the top is seen
  bool clear_support = true;        // the grasp raised clear of the table (support_clearance.h)
};

// What the cluster shows of a cylinder's top (measured by cylinder_rim_grasps).
struct OpeningView {
  double top = 0.0;           // m along the axis from the model's point to the highest wall point
  double wall_arc_deg = 0.0;  // circumference covered by wall points below the top band
  int top_points = 0;         // points within top_band below the top
  int lid_points = 0;         // of those, the ones nearer the axis than half the radius
};
// The view of `cluster` about an upright cylinder model (axis, point, radius, height valid).
OpeningView view_of_opening(const PrimitiveModel& model, const Cluster& cluster,
                            const CylinderRimOptions& options);

// The `rim` grasp of an upright cylinder model fitted to `cluster`, or the group missing with
// its reason: invalid_model for a model it cannot use, face_not_found when the top is not seen
// open (too few top points, a lid, the wall not seen inside), other for a lateral cylinder or an
// opening too narrow for a finger. Base frame, metres. `support`: the table's height (base z)
// the hand keeps clear of; NaN: none. Never throws.
GraspSet cylinder_rim_grasps(const PrimitiveModel& model, const Cluster& cluster,
                             const CylinderRimOptions& options, const RobotAdapter& robot,
                             double support);

// JSON Schema (draft 7) of the `cylinder_rim` config subtree, with every default.
const char* cylinder_rim_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_cylinder_rim(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_cylinder_rim.so.
const PluginDescriptor* cylinder_rim_descriptor();

}  // namespace primgrasp
