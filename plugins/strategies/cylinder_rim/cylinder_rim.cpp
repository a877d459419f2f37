// The cylinder_rim plugin: a pinch across the wall at the rim of an open container.
#include "cylinder_rim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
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
  "title": "cylinder_rim",
  "description": "A pinch from above across the wall at the near rim of an upright open container (cup, glass), made when the cluster shows it open: its wall seen over more of the circumference than a cylinder's outside shows from one viewpoint, and no lid on top. Group `rim`. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "wall": {"type": "number", "exclusiveMinimum": 0, "maximum": 0.05, "default": 0.005,
      "description": "the wall's thickness between the fingers (the grasp's object_width), m"},
    "top_band": {"type": "number", "exclusiveMinimum": 0, "maximum": 0.1, "default": 0.01,
      "description": "how far below the model's top a point counts as part of the top (rim or lid), m"},
    "min_wall_arc_deg": {"type": "number", "minimum": 180, "maximum": 360, "default": 220,
      "description": "least circumference, degrees, that wall points below the top band must cover for the inside of the far wall to count as seen (one viewpoint sees at most 180 degrees of a cylinder's outside)"},
    "max_lid_fraction": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.05,
      "description": "most of the top band's points that may lie nearer the axis than half the radius (a lid) for the top to count as open"},
    "min_top_points": {"type": "integer", "minimum": 1, "maximum": 100000, "default": 20,
      "description": "least points in the top band for the top to count as seen"},
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasp until the hand clears the table, at most until its fingertips hold only 1 cm of the wall (docs/primitives.md, Clear of the table)"}
  }
})json";

const char* const kLabel = "rim";
constexpr int kArcBins = 36;             // 10 degree bins of the circumference
constexpr int kMinPointsPerBin = 3;      // a bin with fewer is not seen
constexpr double kFingerMargin = 0.002;  // m the inner finger keeps off the inner wall
// m beyond the fitted radius a point still counts as the wall (a handle starts farther out,
// the cylinder's protrusion.min_gap)
constexpr double kWallTolerance = 0.005;

GraspSet missing(MissingGraspReason reason, std::string message) {
  GraspSet out;
  out.missing.push_back({kLabel, reason, std::move(message)});
  return out;
}

// The model's parameters as Table III names them; false when one is unusable.
struct CylinderView {
  Eigen::Vector3d a, c_c;
  Eigen::Vector3d handle = Eigen::Vector3d::Zero();  // c_pr, unit; zero without a protrusion
  double c_r = 0.0, c_h = 0.0;
  bool upright = false;
};
bool read_model(const PrimitiveModel& model, CylinderView& v) {
  const Eigen::Vector3d axis = model.vec3("axis");
  const double upright = model.scalar("upright");
  v.c_c = model.vec3("point");
  v.c_r = model.scalar("radius");
  v.c_h = model.scalar("height");
  if (model.type != "cylinder" || !axis.allFinite() || !(axis.norm() > 0.5) || !v.c_c.allFinite() ||
      !(v.c_r > 0.0) || !std::isfinite(v.c_r) || !(v.c_h > 0.0) || !std::isfinite(v.c_h) ||
      !std::isfinite(upright)) {
    return false;
  }
  v.a = axis.normalized();
  v.upright = upright > 0.5;
  const Eigen::Vector3d pr = model.vec3("protrusion_direction");
  if (model.scalar("protrusion") > 0.5 && pr.allFinite() && pr.norm() > 0.5) {
    v.handle = pr - pr.dot(v.a) * v.a;
    v.handle =
        v.handle.norm() > 1e-6 ? Eigen::Vector3d(v.handle.normalized()) : Eigen::Vector3d::Zero();
  }
  return true;
}

// Unit ŷ made orthogonal to the axis: toward the sensor's side (docs/frames.md), across the
// near wall.
Eigen::Vector3d toward_sensor(const Eigen::Vector3d& a) {
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = y - y.dot(a) * a;
  return n.norm() > 1e-6 ? Eigen::Vector3d(n.normalized()) : a.unitOrthogonal();
}

// Where on the rim the pinch closes (unit, orthogonal to the axis, from the axis out): the
// sensor's side, or, when a handle (protrusion) lies within 90 deg of it, the side a quarter
// turn from the handle nearer the sensor, so that the outer finger stays clear of the handle.
Eigen::Vector3d rim_side(const CylinderView& v) {
  const Eigen::Vector3d near = toward_sensor(v.a);
  if (!(v.handle.dot(near) > 0.0)) return near;
  const Eigen::Vector3d quarter = v.handle.cross(v.a);
  return quarter.dot(near) >= 0.0 ? quarter : Eigen::Vector3d(-quarter);
}

OpeningView view_of(const CylinderView& v, const Cluster& cluster, const CylinderRimOptions& o) {
  const Eigen::Vector3d x = toward_sensor(v.a).cross(v.a);
  const Eigen::Vector3d y = v.a.cross(x);
  std::array<int, kArcBins> bins{};
  OpeningView view;
  view.top = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : cluster.points) {
    const Eigen::Vector3d q = p - v.c_c;
    if ((q - q.dot(v.a) * v.a).norm() <= v.c_r + kWallTolerance) {
      view.top = std::max(view.top, q.dot(v.a));
    }
  }
  for (const Eigen::Vector3d& p : cluster.points) {
    const Eigen::Vector3d q = p - v.c_c;
    const double t = q.dot(v.a);
    const Eigen::Vector3d radial = q - t * v.a;
    const double rho = radial.norm();
    if (rho > v.c_r + kWallTolerance) continue;  // a handle starts 5 mm beyond the surface
    if (t >= view.top - o.top_band) {
      ++view.top_points;
      if (rho < v.c_r / 2) ++view.lid_points;
    } else if (rho >= 0.7 * v.c_r) {  // the wall, outside or inside
      const double phi = std::atan2(radial.dot(y), radial.dot(x)) + M_PI;
      ++bins[static_cast<std::size_t>(
          std::min(kArcBins - 1, static_cast<int>(phi / (2 * M_PI) * kArcBins)))];
    }
  }
  const int seen = static_cast<int>(
      std::count_if(bins.begin(), bins.end(), [](int n) { return n >= kMinPointsPerBin; }));
  view.wall_arc_deg = 360.0 * seen / kArcBins;
  return view;
}

// Why the top does not count as open; empty when it does.
std::string closed_because(const OpeningView& view, const CylinderRimOptions& o) {
  char text[160];
  if (view.top_points < o.min_top_points) {
    std::snprintf(text, sizeof text, "the top is not seen (%d points in its band, expected >= %d)",
                  view.top_points, o.min_top_points);
  } else if (view.lid_points > o.max_lid_fraction * view.top_points) {
    std::snprintf(text, sizeof text, "a lid covers the top (%d of its %d points near the axis)",
                  view.lid_points, view.top_points);
  } else if (view.wall_arc_deg < o.min_wall_arc_deg) {
    std::snprintf(text, sizeof text,
                  "the inside of the wall is not seen (wall over %.0f deg, expected >= %.0f)",
                  view.wall_arc_deg, o.min_wall_arc_deg);
  } else {
    return {};
  }
  return text;
}

// Whether the inner finger, pre-shaped to `wall`, fits inside the opening of inner radius
// r_in next to the near wall (docs/robots.md, "Pre-shape").
bool finger_fits_inside(const HandVolume& hand, double r, double wall) {
  const double r_in = r - wall;
  const double face = (r - wall / 2) - pre_shape_opening(hand, wall) / 2;
  const double thickness = 2 * hand.closing.cwiseAbs().dot(hand.fingers[0].half_size);
  const Eigen::Vector3d across = hand.approach.cross(hand.closing);
  const double half_span = across.cwiseAbs().dot(hand.fingers[0].half_size);
  for (double y : {face, face - thickness}) {
    if (std::hypot(y, half_span) > r_in - kFingerMargin) return false;
  }
  return true;
}

// The pinch at the near rim; g_p raised so that the fingertips stay `wall` + 5 mm above the
// inside bottom of a shallow container.
GraspSet rim_grasp(const CylinderView& v, double top, const CylinderRimOptions& o,
                   const RobotAdapter& robot, double support) {
  GraspRequest r;
  r.kind = GraspKind::kPinch;
  r.label = kLabel;
  r.approach = -v.a;
  r.closing = rim_side(v);
  r.g_p = v.c_c + top * v.a + (v.c_r - o.wall / 2) * r.closing;
  r.object_width = o.wall;
  const Grasp trial = robot.make_grasp(r);
  if (!trial.pose.allFinite()) {
    return missing(MissingGraspReason::kRobotRefused, "the robot adapter's grasp is not finite");
  }
  const double depth = v.c_h - o.wall - 0.005;  // inside, from the rim to above the bottom
  const double reach = plugin_support::fingertip_reach(trial, robot.hand_volume(), r.approach);
  if (depth < plugin_support::kMinFingerOverlap) {
    return missing(MissingGraspReason::kOther, "the container is " + plugin_support::metres(v.c_h) +
                                                   " deep: too shallow to hold its wall");
  }
  if (reach > depth) r.g_p += (reach - depth) * v.a;
  const double limit = plugin_support::top_raise_limit(robot, r);
  GraspSet out;
  out.grasps.push_back(plugin_support::clear_of_support(robot, r, support, limit));
  return out;
}

class CylinderRim final : public GraspStrategy {
 public:
  explicit CylinderRim(const CylinderRimOptions& options) : options_(options) {}

  std::vector<std::string> labels(const std::string& /*type*/) const override { return {kLabel}; }

  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override {
    const double support = options_.clear_support ? plugin_support::support_height(cluster)
                                                  : std::numeric_limits<double>::quiet_NaN();
    return cylinder_rim_grasps(model, cluster, options_, robot, support);
  }

 private:
  const CylinderRimOptions options_;
};

}  // namespace

OpeningView view_of_opening(const PrimitiveModel& model, const Cluster& cluster,
                            const CylinderRimOptions& options) {
  CylinderView v;
  if (!read_model(model, v)) return {};
  return view_of(v, cluster, options);
}

GraspSet cylinder_rim_grasps(const PrimitiveModel& model, const Cluster& cluster,
                             const CylinderRimOptions& options, const RobotAdapter& robot,
                             double support) {
  CylinderView v;
  if (!read_model(model, v)) {
    return missing(MissingGraspReason::kInvalidModel,
                   "the model lacks a finite axis, point, radius > 0, height > 0 or upright flag");
  }
  if (!v.upright) {
    return missing(MissingGraspReason::kOther, "a lateral cylinder's top faces sideways");
  }
  const OpeningView view = view_of(v, cluster, options);
  const std::string closed = closed_because(view, options);
  if (!closed.empty()) return missing(MissingGraspReason::kFaceNotFound, closed);
  if (!(v.c_r > options.wall) || !finger_fits_inside(robot.hand_volume(), v.c_r, options.wall)) {
    return missing(MissingGraspReason::kOther, "the opening, radius " +
                                                   plugin_support::metres(v.c_r - options.wall) +
                                                   ", is too narrow for a finger inside");
  }
  return rim_grasp(v, view.top, options, robot, support);
}

const char* cylinder_rim_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_cylinder_rim(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "cylinder_rim");
  CylinderRimOptions o;
  o.wall = c.number("wall");
  o.top_band = c.number("top_band");
  o.min_wall_arc_deg = c.number("min_wall_arc_deg");
  o.max_lid_fraction = c.number("max_lid_fraction");
  o.min_top_points = c.integer("min_top_points");
  o.clear_support = c.boolean("clear_support");
  return std::make_unique<CylinderRim>(o);
}

const PluginDescriptor* cylinder_rim_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("cylinder_rim", "1.0.0", kSchema, "cylinder", &make_cylinder_rim);
  return &d;
}

}  // namespace primgrasp
