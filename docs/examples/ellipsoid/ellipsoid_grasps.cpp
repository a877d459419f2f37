// An out-of-tree grasp strategy plugin for the ellipsoid primitive (ellipsoid.cpp): Table II-like
// top and side grasps through the centre, closing along base X. It serves the type "ellipsoid"
// and reads its model layout: "center" [3], "semi_axes" [3], "axes" [9] (column-major rotation).
#include <cmath>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/robot_adapter.h"

namespace {
using namespace primgrasp;

// The quadric (x-c)^T Q (x-c) = 1 of a model.
struct Quadric {
  Eigen::Vector3d c;
  Eigen::Matrix3d Q;
};

bool quadric_of(const PrimitiveModel& m, Quadric& q) {
  const std::vector<double>* c = m.find("center");
  const std::vector<double>* s = m.find("semi_axes");
  const std::vector<double>* a = m.find("axes");
  if (!c || !s || !a || c->size() != 3 || s->size() != 3 || a->size() != 9) return false;
  q.c = Eigen::Vector3d((*c)[0], (*c)[1], (*c)[2]);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix3d>(a->data());
  const Eigen::Vector3d inv2((*s)[0], (*s)[1], (*s)[2]);
  q.Q = R * inv2.cwiseAbs2().cwiseInverse().asDiagonal() * R.transpose();
  return q.c.allFinite() && q.Q.allFinite();
}

class EllipsoidStrategy final : public GraspStrategy {
 public:
  std::vector<std::string> labels(const std::string&) const override { return {"top", "side"}; }

  GraspSet generate(const PrimitiveModel& model, const Cluster&,
                    const RobotAdapter& robot) const override {
    GraspSet out;
    Quadric q;
    if (!quadric_of(model, q)) {
      for (const char* label : {"top", "side"}) {
        out.missing.push_back({label, MissingGraspReason::kInvalidModel,
                               "the model lacks a finite center, semi_axes or axes"});
      }
      return out;
    }
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
    // Width between the fingers: the ellipsoid's extent along the closing direction x.
    const double width = 2.0 * std::sqrt(x.dot(q.Q.inverse() * x));
    for (const auto& [kind, label, dir] :
         {std::tuple{GraspKind::kTop, "top", Eigen::Vector3d(Eigen::Vector3d::UnitZ())},
          std::tuple{GraspKind::kSide, "side", Eigen::Vector3d(Eigen::Vector3d::UnitY())}}) {
      GraspRequest r;
      r.kind = kind;
      r.label = label;
      r.g_p = q.c + dir / std::sqrt(dir.dot(q.Q * dir));  // surface point along dir
      r.approach = -dir;
      r.closing = x;
      r.object_width = width;
      out.grasps.push_back(robot.make_grasp(r));
    }
    return out;
  }
};

std::unique_ptr<GraspStrategy> make_ellipsoid_grasps(const nlohmann::json&) {
  return std::make_unique<EllipsoidStrategy>();
}

const PluginDescriptor* ellipsoid_grasps_descriptor() {
  // No settings: an empty schema. "ellipsoid": the primitive type it serves.
  static const PluginDescriptor d = make_plugin_descriptor(
      "ellipsoid_grasps", "0.1.0", R"({"type": "object", "additionalProperties": false})",
      "ellipsoid", &make_ellipsoid_grasps);
  return &d;
}

}  // namespace

PRIMGRASP_PLUGIN(ellipsoid_grasps_descriptor)
