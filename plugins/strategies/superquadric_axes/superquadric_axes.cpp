// The superquadric's grasps: per axis of the superquadric as the closing direction, one grasp
// from the top and one from the sensor side, each ranked by the points in its contact region.
#include "superquadric_axes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "common/plugin_config.h"
#include "common/status_writer.h"
#include "common/superquadric_geometry.h"
#include "common/support_clearance.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/robot_adapter.h"

namespace primgrasp {
namespace {

using plugin_support::SuperquadricShape;

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "superquadric_axes",
  "description": "Grasps of a superquadric: closing along each of its axes that fits the gripper, from the top and from the sensor side. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasps until the hand clears the table (docs/primitives.md, Clear of the table); false: g_p where the approach meets the superquadric"}
  }
})json";

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
// An approach is the reference direction (-z from the top, -y from the sensor side) with its
// component along the closing axis removed; below this length (the axis within 30 deg of the
// reference) the fingers would close along the approach, and the group is not made.
constexpr double kMinApproach = 0.5;
// A side grasp needs its closing axis at least 30 deg from vertical: else the lower finger
// reaches under the object, into the table.
constexpr double kMaxSideClosingZ = 0.866;
// The contact region of each finger in cells: along the approach x across the finger.
constexpr int kDepthCells = 4, kAcrossCells = 3;
constexpr int kCells = 2 * kDepthCells * kAcrossCells;

std::string label_of(bool top, int axis) {
  return std::string(top ? "top_" : "side_") + kAxisNames[axis];
}

// The fraction of the 2 x 4 x 3 cells of the two fingers' contact regions that hold a point of
// the cluster (docs/primitives.md, "Superquadric"). A finger's region: from g_p along the approach
// to the fingertips' depth (at most the superquadric's depth there), as wide as the finger across
// the approach and closing directions, on its side of g'_p along the closing axis, and no closer
// to g'_p than half the semi-axis (the part of the object a finger presses on).
double contact_support(const Grasp& g, const GraspRequest& r, const SuperquadricShape& shape,
                       double semi_axis, const Cluster& cluster, const RobotAdapter& robot) {
  const HandVolume hand = robot.hand_volume();
  const Eigen::Vector3d across_tool = hand.approach.cross(hand.closing);
  const double half_width = across_tool.cwiseAbs().dot(hand.fingers[0].half_size);
  const double object_depth = shape.reach(r.approach) + shape.reach(-r.approach);
  double depth = plugin_support::fingertip_reach(g, hand, r.approach);
  depth = depth > 0.0 ? std::min(depth, object_depth) : object_depth;
  if (!(half_width > 0.0) || !(depth > 0.0)) return 0.0;
  const Eigen::Vector3d across = r.approach.cross(r.closing).normalized();
  std::array<bool, kCells> hit{};
  for (const Eigen::Vector3d& p : cluster.points) {
    const double d = (p - g.g_p).dot(r.approach);
    const double s = (p - g.g_p_offset).dot(across) + half_width;
    const double c = (p - g.g_p_offset).dot(r.closing);
    if (d < 0.0 || d >= depth || s < 0.0 || s >= 2.0 * half_width) continue;
    if (std::abs(c) < 0.5 * semi_axis) continue;
    const int i = static_cast<int>(d / depth * kDepthCells);
    const int j = static_cast<int>(s / (2.0 * half_width) * kAcrossCells);
    hit[static_cast<std::size_t>((c > 0.0 ? kDepthCells * kAcrossCells : 0) + i * kAcrossCells +
                                 j)] = true;
  }
  return static_cast<double>(std::count(hit.begin(), hit.end(), true)) / kCells;
}

class SuperquadricAxes final : public GraspStrategy {
 public:
  explicit SuperquadricAxes(bool clear_support) : clear_support_(clear_support) {}

  std::vector<std::string> labels(const std::string& /*type*/) const override {
    std::vector<std::string> out;
    for (const bool top : {true, false}) {
      for (int k = 0; k < 3; ++k) out.push_back(label_of(top, k));
    }
    return out;
  }

  GraspSet generate(const PrimitiveModel& model, const Cluster& cluster,
                    const RobotAdapter& robot) const override {
    GraspSet out;
    SuperquadricShape shape;
    if (!plugin_support::superquadric_from_model(model, shape)) {
      for (const std::string& label : labels(model.type)) {
        out.missing.push_back({label, MissingGraspReason::kInvalidModel,
                               "the model has no finite centre, rotation, semi-axes > 0 and "
                               "exponents > 0"});
      }
      return out;
    }
    std::vector<double> scores;
    for (const bool top : {true, false}) {
      for (int k = 0; k < 3; ++k) grasp_along(shape, k, top, cluster, robot, out, scores);
    }
    rank(out, scores);
    return out;
  }

 private:
  // The group of axis k from the top or the side: a grasp (its score in `scores`) or a missing
  // entry.
  void grasp_along(const SuperquadricShape& shape, int k, bool top, const Cluster& cluster,
                   const RobotAdapter& robot, GraspSet& out, std::vector<double>& scores) const {
    const std::string label = label_of(top, k);
    const Eigen::Vector3d u = shape.rotation.col(k);
    const double width = 2.0 * shape.semi_axes[k];
    const Eigen::Vector3d ref = top ? -Eigen::Vector3d::UnitZ() : -Eigen::Vector3d::UnitY();
    const Eigen::Vector3d approach = ref - ref.dot(u) * u;
    if (width > robot.max_opening()) {
      out.missing.push_back({label, MissingGraspReason::kWiderThanGripper,
                             "extent along axis " + std::string(kAxisNames[k]) + " " +
                                 plugin_support::metres(width) + " exceeds Omega " +
                                 plugin_support::metres(robot.max_opening())});
      return;
    }
    if (width < robot.min_opening()) {
      out.missing.push_back({label, MissingGraspReason::kOther,
                             "extent along axis " + std::string(kAxisNames[k]) + " " +
                                 plugin_support::metres(width) +
                                 " is below the gripper's closed opening " +
                                 plugin_support::metres(robot.min_opening())});
      return;
    }
    if (approach.norm() < kMinApproach || (!top && std::abs(u.z()) > kMaxSideClosingZ)) {
      out.missing.push_back(
          {label, MissingGraspReason::kDegenerateGeometry,
           top ? "the axis is within 30 deg of vertical: it cannot close across a top approach"
               : "the axis is within 30 deg of the view's -y or of vertical: no side grasp "
                 "closes along it"});
      return;
    }
    GraspRequest r;
    r.kind = top ? GraspKind::kTop : GraspKind::kSide;
    r.label = label;
    r.approach = approach.normalized();
    r.closing = u;
    r.g_p = shape.center - shape.reach(-r.approach) * r.approach;
    r.object_width = width;
    Grasp g = place(r, cluster, robot);
    if (!g.pose.allFinite() || !g.g_p.allFinite()) {
      out.missing.push_back({label, MissingGraspReason::kRobotRefused,
                             "the robot adapter's grasp for this request is not finite"});
      return;
    }
    g.score = contact_support(g, r, shape, shape.semi_axes[k], cluster, robot);
    out.grasps.push_back(g);
    scores.push_back(g.score);
  }

  // Clear of the table (docs/primitives.md): from the top at most until the fingertips hold only
  // 1 cm of the object, from the side until the fingers' upper edge reaches the cluster's top.
  Grasp place(const GraspRequest& r, const Cluster& cluster, const RobotAdapter& robot) const {
    const double support = clear_support_ ? plugin_support::support_height(cluster) : kNaN;
    if (r.kind == GraspKind::kTop) {
      return plugin_support::clear_of_support(robot, r, support,
                                              plugin_support::top_raise_limit(robot, r));
    }
    double top = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : cluster.points) top = std::max(top, p.z());
    return plugin_support::clear_of_support(robot, r, support,
                                            plugin_support::side_raise_limit(robot, r, top));
  }

  // Best supported first; equal scores keep the order made (top before side, x, y, z).
  static void rank(GraspSet& out, const std::vector<double>& scores) {
    std::vector<std::size_t> order(out.grasps.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&scores](std::size_t a, std::size_t b) { return scores[a] > scores[b]; });
    std::vector<Grasp> sorted;
    sorted.reserve(order.size());
    for (const std::size_t i : order) sorted.push_back(std::move(out.grasps[i]));
    out.grasps = std::move(sorted);
  }

  bool clear_support_;
};

}  // namespace

const char* superquadric_axes_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_superquadric_axes(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "superquadric_axes");
  return std::make_unique<SuperquadricAxes>(c.boolean("clear_support"));
}

const PluginDescriptor* superquadric_axes_descriptor() {
  static const PluginDescriptor d = make_plugin_descriptor("superquadric_axes", "1.0.0", kSchema,
                                                           "superquadric", &make_superquadric_axes);
  return &d;
}

}  // namespace primgrasp
