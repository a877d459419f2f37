// The cylinder_paper plugin: its schema, options and the GraspStrategy over cylinder_grasps().
#include "cylinder_paper.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "common/plugin_config.h"
#include "common/support_clearance.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "cylinder_paper",
  "description": "Grasps of a cylinder (Table III): Side (or Side opposite a protrusion) and Top when upright, Pinch when wider than the gripper, Top when lateral. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "pinch_wall": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
      "description": "object width between the fingers of a pinch grasp (the rim), m"},
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasps until the hand clears the table (docs/primitives.md, Clear of the table); false: the grasp positions of Table III exactly"}
  }
})json";

// The cluster's highest point's z (base frame, m); NaN for an empty cluster.
double highest_point(const Cluster& cluster) {
  if (cluster.points.empty()) return std::numeric_limits<double>::quiet_NaN();
  double top = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : cluster.points) top = std::max(top, p.z());
  return top;
}

class CylinderPaper final : public GraspStrategy {
 public:
  explicit CylinderPaper(const CylinderGraspOptions& options) : options_(options) {}

  std::vector<std::string> labels(const std::string& /*type*/) const override {
    return {"side", "side_opposite_protrusion", "top", "pinch"};
  }

  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override {
    const double support = options_.clear_support ? plugin_support::support_height(cluster)
                                                  : std::numeric_limits<double>::quiet_NaN();
    return cylinder_grasps(model, options_, robot, support, highest_point(cluster));
  }

 private:
  const CylinderGraspOptions options_;
};

}  // namespace

const char* cylinder_paper_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_cylinder_paper(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "cylinder_paper");
  CylinderGraspOptions o;
  o.pinch_wall = c.number("pinch_wall");
  o.clear_support = c.boolean("clear_support");
  return std::make_unique<CylinderPaper>(o);
}

const PluginDescriptor* cylinder_paper_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("cylinder_paper", "1.0.0", kSchema, "cylinder", &make_cylinder_paper);
  return &d;
}

}  // namespace primgrasp
