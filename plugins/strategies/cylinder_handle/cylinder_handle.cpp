// The cylinder_handle plugin: a grasp across the handle of a cylinder, from the handle's side.
#include "cylinder_handle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "common/plugin_config.h"
#include "common/status_writer.h"
#include "common/support_clearance.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "cylinder_handle",
  "description": "A grasp across the handle of a cylinder with a protrusion (a mug): the gripper approaches from the handle's side toward the axis and closes across the handle at the middle of its height, the fingertips short of the body. Group `handle`. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "body_clearance": {"type": "number", "minimum": 0, "maximum": 0.05, "default": 0.005,
      "description": "gap the fingertips keep to the body's surface behind the handle, m"},
    "min_grip_depth": {"type": "number", "exclusiveMinimum": 0, "maximum": 0.1, "default": 0.008,
      "description": "least depth of the handle, from its outside toward the body, that the fingers hold; less: the group is missing (the handle hugs the body, or the fingertips reach too little past the grasp point), m"},
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasp until the hand clears the table, at most until the fingers' upper edge reaches the handle's top (docs/primitives.md, Clear of the table)"}
  }
})json";

const char* const kLabel = "handle";

GraspSet missing(MissingGraspReason reason, std::string message) {
  GraspSet out;
  out.missing.push_back({kLabel, reason, std::move(message)});
  return out;
}

// The cylinder's axis frame: c_c, unit axis a, unit d toward the protrusion (orthogonal to a),
// e = d x a (the closing direction, across the handle's plane); radius c_r.
struct AxisFrame {
  Eigen::Vector3d c, a, d, e;
  double r = 0.0;
};

// The handle in that frame: s along d, t along a, u along e (m from c_c), and its top (base z).
struct Handle {
  double s_out = 0.0;  // its outside, the farthest from the axis
  double t_mid = 0.0;  // the middle of its extent along the axis
  double u_mid = 0.0;  // the middle of its extent across, within the grip band
  double width = 0.0;  // its extent across (along e) within the grip band
  double top = -std::numeric_limits<double>::infinity();
};

// False when the model lacks what the grasp needs (cylinder.h's layout), or its indices do not
// index `cluster`.
bool read_frame(const PrimitiveModel& model, const Cluster& cluster, AxisFrame& f) {
  const Eigen::Vector3d axis = model.vec3("axis");
  const Eigen::Vector3d pr = model.vec3("protrusion_direction");
  f.c = model.vec3("point");
  f.r = model.scalar("radius");
  if (model.type != "cylinder" || !axis.allFinite() || !(axis.norm() > 0.5) || !f.c.allFinite() ||
      !(f.r > 0.0) || !std::isfinite(f.r) || !pr.allFinite()) {
    return false;
  }
  f.a = axis.normalized();
  f.d = pr - pr.dot(f.a) * f.a;
  if (!(f.d.norm() > 0.5)) return false;
  f.d.normalize();
  f.e = f.d.cross(f.a);
  const std::vector<double>* indices = model.find("protrusion_points");
  if (indices == nullptr || indices->empty()) return false;
  for (double i : *indices) {
    if (!(i >= 0.0) || !(i < static_cast<double>(cluster.points.size())) || i != std::floor(i)) {
      return false;
    }
  }
  return true;
}

// Half the extent of a finger across the approach and closing directions (along the handle's
// height for a side approach), m.
double finger_half_span(const HandVolume& hand) {
  const Eigen::Vector3d across = hand.approach.cross(hand.closing);
  return across.cwiseAbs().dot(hand.fingers[0].half_size);
}

// The handle's extents; across, only its points within the fingers' band about t_mid (all of
// them when fewer than 3 lie there).
Handle measure_handle(const PrimitiveModel& model, const Cluster& cluster, const AxisFrame& f,
                      double band) {
  const std::vector<double>& indices = *model.find("protrusion_points");
  Handle h;
  h.s_out = -std::numeric_limits<double>::infinity();
  double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
  for (double i : indices) {
    const Eigen::Vector3d& p = cluster.points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d q = p - f.c;
    h.s_out = std::max(h.s_out, q.dot(f.d));
    t_min = std::min(t_min, q.dot(f.a));
    t_max = std::max(t_max, q.dot(f.a));
    h.top = std::max(h.top, p.z());
  }
  h.t_mid = (t_min + t_max) / 2;
  for (double limit : {band, std::numeric_limits<double>::infinity()}) {
    double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min;
    int n = 0;
    for (double i : indices) {
      const Eigen::Vector3d q = cluster.points[static_cast<std::size_t>(i)] - f.c;
      if (std::abs(q.dot(f.a) - h.t_mid) > limit) continue;
      u_min = std::min(u_min, q.dot(f.e));
      u_max = std::max(u_max, q.dot(f.e));
      ++n;
    }
    h.u_mid = (u_min + u_max) / 2;
    h.width = u_max - u_min;
    if (n >= 3) break;
  }
  return h;
}

// The request at radius `s` (from the axis, along d) on the handle's middle.
GraspRequest handle_request(const AxisFrame& f, const Handle& h, double s) {
  GraspRequest r;
  r.label = kLabel;
  r.approach = -f.d;
  r.closing = f.e;
  r.kind = r.approach.z() < -0.7 ? GraspKind::kTop : GraspKind::kSide;
  r.g_p = f.c + h.t_mid * f.a + h.u_mid * f.e + s * f.d;
  r.object_width = h.width;
  return r;
}

GraspSet handle_grasp(const PrimitiveModel& model, const Cluster& cluster,
                      const CylinderHandleOptions& o, const RobotAdapter& robot, double support) {
  AxisFrame f;
  if (!read_frame(model, cluster, f)) {
    return missing(MissingGraspReason::kInvalidModel,
                   "the model lacks a finite axis, point, radius > 0, protrusion direction "
                   "orthogonal to the axis or protrusion points indexing the cluster");
  }
  if (f.d.z() < -0.7) {
    return missing(MissingGraspReason::kOther,
                   "the handle points down, toward the table: no approach from its side");
  }
  const HandVolume hand = robot.hand_volume();
  const Handle h = measure_handle(model, cluster, f, finger_half_span(hand));
  // The fingertips stop body_clearance off the body: g_p moves out from the handle's outside
  // by as much as they reach past it beyond that.
  GraspRequest r = handle_request(f, h, h.s_out);
  const Grasp trial = robot.make_grasp(r);
  if (!trial.pose.allFinite()) {
    return missing(MissingGraspReason::kRobotRefused, "the robot adapter's grasp is not finite");
  }
  const double reach = plugin_support::fingertip_reach(trial, hand, r.approach);
  const double s = std::max(h.s_out, f.r + o.body_clearance + reach);
  const double held = h.s_out - (s - reach);
  if (!(held >= o.min_grip_depth)) {
    return missing(MissingGraspReason::kOther,
                   "the fingers hold " + plugin_support::metres(std::max(0.0, held)) +
                       " of the handle, less than " + "min_grip_depth " +
                       plugin_support::metres(o.min_grip_depth) + " (its outside is " +
                       plugin_support::metres(h.s_out - f.r) + " off the body)");
  }
  r = handle_request(f, h, s);
  const double limit =
      r.kind == GraspKind::kSide ? plugin_support::side_raise_limit(robot, r, h.top) : 0.0;
  GraspSet out;
  out.grasps.push_back(plugin_support::clear_of_support(robot, r, support, limit));
  return out;
}

class CylinderHandle final : public GraspStrategy {
 public:
  explicit CylinderHandle(const CylinderHandleOptions& options) : options_(options) {}

  std::vector<std::string> labels(const std::string& /*type*/) const override { return {kLabel}; }

  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override {
    const double support = options_.clear_support ? plugin_support::support_height(cluster)
                                                  : std::numeric_limits<double>::quiet_NaN();
    return cylinder_handle_grasps(model, cluster, options_, robot, support);
  }

 private:
  const CylinderHandleOptions options_;
};

}  // namespace

GraspSet cylinder_handle_grasps(const PrimitiveModel& model, const Cluster& cluster,
                                const CylinderHandleOptions& options, const RobotAdapter& robot,
                                double support) {
  const double found = model.scalar("protrusion");
  if (model.type == "cylinder" && std::isfinite(found) && found < 0.5) {
    return missing(MissingGraspReason::kFaceNotFound,
                   "no protrusion (handle) was found beside the cylinder");
  }
  return handle_grasp(model, cluster, options, robot, support);
}

const char* cylinder_handle_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_cylinder_handle(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "cylinder_handle");
  CylinderHandleOptions o;
  o.body_clearance = c.number("body_clearance");
  o.min_grip_depth = c.number("min_grip_depth");
  o.clear_support = c.boolean("clear_support");
  return std::make_unique<CylinderHandle>(o);
}

const PluginDescriptor* cylinder_handle_descriptor() {
  static const PluginDescriptor d = make_plugin_descriptor("cylinder_handle", "1.0.0", kSchema,
                                                           "cylinder", &make_cylinder_handle);
  return &d;
}

}  // namespace primgrasp
