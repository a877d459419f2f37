// primgrasp/grasp_strategy.h -- a grasp strategy plugin: turns a fitted primitive into grasps.
#pragma once

#include <string>
#include <vector>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

class RobotAdapter;

// A grasp strategy computes, per semantic group (top, side, pinch, ...), the grasp point g_p
// of a fitted primitive from the primitive's parameters, plus the approach and closing
// directions; the robot adapter adds what depends on the gripper (g'_p, g1, g2, the pose). The
// paper's tables are three strategy plugins (Table II sphere_paper, Table III cylinder_paper,
// Table IV box_paper); a plugin declares the primitive types it serves in its descriptor
// (PluginDescriptor::serves), and the deployment config lists, per primitive type, the
// strategies to run and in which order (`strategies`, docs/config.md).
//
// Contract:
// - `model` was produced by Primitive::fit for `cluster`, and model.type is one of the types
//   the strategy serves.
// - At most one grasp per semantic group (label), and every label in labels(model.type).
// - Every group the strategy offers for this kind of model and that it does not make is in
//   `missing`, with a reason code and a one-line message (docs/writing-plugins.md); a label is
//   never both made and missing. So an ok model with no grasps has at least one missing.
// - Never throws on data; returns no grasps when none is feasible.
// - Poses are in the base frame (primgrasp/types.h). Grasp::strategy and
//   MissingGrasp::strategy are set by the detector (to the plugin's name), not by the strategy.
// - Must be safe to call concurrently (it is const and holds no mutable state).
class PRIMGRASP_EXPORT GraspStrategy {
 public:
  virtual ~GraspStrategy();
  // Every semantic group the strategy may make or list as missing for a model of `type` (one
  // it serves). The detector refuses a config that runs two strategies whose labels for one
  // type overlap (docs/config.md, `strategies`).
  virtual std::vector<std::string> labels(const std::string& type) const = 0;
  virtual GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                            const RobotAdapter& robot) const = 0;
};

}  // namespace primgrasp
