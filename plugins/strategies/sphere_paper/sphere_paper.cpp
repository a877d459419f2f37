// The grasp strategy of Table II: Side and Top of a fitted sphere, raised clear of the table.
#include "sphere_paper.h"

#include <cmath>
#include <string>
#include <vector>

#include "common/plugin_config.h"
#include "common/support_clearance.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/robot_adapter.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "sphere_paper",
  "description": "Grasps of a sphere (Table II): Side and Top. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasps until the hand clears the table (docs/primitives.md, Clear of the table); false: the grasp positions of Table II exactly"}
  }
})json";

// How far a side grasp's g_p may rise above the equator to keep the hand clear of the table, in
// radii: sin(30 deg).
constexpr double kSideRaise = 0.5;

class SpherePaper final : public GraspStrategy {
 public:
  explicit SpherePaper(bool clear_support) : clear_support_(clear_support) {}

  std::vector<std::string> labels(const std::string& /*type*/) const override {
    return {"side", "top"};
  }

  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override {
    GraspSet out;
    const std::vector<double>* c = model.find("center");
    const std::vector<double>* r = model.find("radius");
    const bool sized = c != nullptr && c->size() == 3 && r != nullptr && r->size() == 1;
    const Eigen::Vector3d s_c =
        sized ? Eigen::Vector3d((*c)[0], (*c)[1], (*c)[2]) : Eigen::Vector3d::Constant(kNaN);
    const double s_r = sized ? (*r)[0] : kNaN;
    if (!s_c.allFinite() || !std::isfinite(s_r) || !(s_r > 0.0)) {
      for (const char* label : {"side", "top"}) {
        out.missing.push_back({label, MissingGraspReason::kInvalidModel,
                               "the model has no finite center and radius > 0"});
      }
      return out;
    }
    // Table II: Side g_p = s_c + s_r * y_hat, Top g_p = s_c + s_r * z_hat; both close along
    // x_hat. Pinch is not feasible for a sphere (Sec. IV-B-1), so not a group of its table. The
    // adapter flags fits_gripper when 2 s_r exceeds Omega; the grasps are returned either way.
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                          z = Eigen::Vector3d::UnitZ();
    out.grasps.reserve(2);  // Side and Top (Table II)
    GraspRequest side;
    side.kind = GraspKind::kSide;
    side.label = "side";
    side.g_p = s_c + s_r * y;
    side.approach = -y;
    side.closing = x;
    side.object_width = 2.0 * s_r;
    GraspRequest top = side;
    top.kind = GraspKind::kTop;
    top.label = "top";
    top.g_p = s_c + s_r * z;
    top.approach = -z;
    // Clear of the table (docs/primitives.md): the side grasp rises at most s_r / 2 above the
    // equator (the fingers then meet the ball within 30 deg of it), the top grasp until its tips
    // hold only 1 cm of the ball.
    const double support = clear_support_ ? plugin_support::support_height(cluster) : kNaN;
    out.grasps.push_back(plugin_support::clear_of_support(robot, side, support, kSideRaise * s_r));
    out.grasps.push_back(plugin_support::clear_of_support(
        robot, top, support, plugin_support::top_raise_limit(robot, top)));
    return out;
  }

 private:
  bool clear_support_;
};

}  // namespace

const char* sphere_paper_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_sphere_paper(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "sphere_paper");
  return std::make_unique<SpherePaper>(c.boolean("clear_support"));
}

const PluginDescriptor* sphere_paper_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("sphere_paper", "1.0.0", kSchema, "sphere", &make_sphere_paper);
  return &d;
}

}  // namespace primgrasp
