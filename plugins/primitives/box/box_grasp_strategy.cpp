// Table IV: g_p = p_c, g_{1,2} = g'_p -/+ Omega/2 * v0, approach -n_p; Side grasps on the planes
// whose normal is along +-v1, a Top grasp on the plane whose normal is along z_hat.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "box_internal.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp::box {
namespace {

// The closing direction: v0 made orthogonal to the approach (Table IV). When v0 is within 30
// degrees of the approach (a flat box seen from above has v0 ~ z), the next eigenvector is
// used instead, so that the fingers still close across the thinnest usable extent.
bool closing_direction(const Eigen::Vector3d& approach, const Eigen::Vector3d& v0,
                       const Eigen::Vector3d& v1, Eigen::Vector3d& closing) {
  const Eigen::Vector3d candidates[] = {v0, v1, v0.cross(v1)};
  for (const Eigen::Vector3d& v : candidates) {
    const Eigen::Vector3d c = v - v.dot(approach) * approach;
    if (c.norm() >= 0.5) {  // sin(30 deg)
      closing = c.normalized();
      return true;
    }
  }
  return false;
}

// Extent of the object along unit direction d: of the cluster's points when given, else of the
// oriented box. The points come first because the optimal box of a 2.5D view is ambiguous (the
// hull of a front and a top face is a prism whose tightest boxes also include tilted ones),
// while the points' extent along a horizontal direction is the box's (the top face spans the
// whole footprint).
double width_along(const Cluster& cluster, const Eigen::Matrix3d& axes,
                   const Eigen::Vector3d& extents, const Eigen::Vector3d& d) {
  if (!cluster.points.empty()) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Eigen::Vector3d& p : cluster.points) {
      lo = std::min(lo, d.dot(p));
      hi = std::max(hi, d.dot(p));
    }
    if (std::isfinite(hi - lo)) return hi - lo;
  }
  double w = 0.0;
  for (int i = 0; i < 3; ++i) w += extents[i] * std::abs(axes.row(i).dot(d));
  return w;
}

struct PlaneView {
  Eigen::Vector3d centroid, normal;
  double points;
};

}  // namespace

std::vector<Grasp> BoxGraspStrategy::generate(const PrimitiveModel& model, const Cluster& cluster,
                                              const RobotAdapter& robot) const {
  std::vector<Grasp> grasps;
  const Eigen::Vector3d v0 = model.vec3("v0");
  const Eigen::Vector3d v1 = model.vec3("v1");
  const Eigen::Vector3d extents = model.vec3("obb_extents");
  const std::vector<double>* axes_values = model.find("obb_axes");
  const double k = model.scalar("num_planes");
  if (!v0.allFinite() || !v1.allFinite() || !extents.allFinite() || axes_values == nullptr ||
      axes_values->size() != 9 || !std::isfinite(k) || k < 0.0 || k > 100.0) {
    return grasps;
  }
  Eigen::Matrix3d axes;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) axes(r, c) = (*axes_values)[static_cast<std::size_t>(3 * r + c)];

  struct Scratch {
    std::vector<PlaneView> planes;  // kept per thread (docs/architecture.md)
  };
  std::vector<PlaneView>& planes = thread_scratch<Scratch>().planes;
  planes.clear();
  // plane_<i>_centroid, _normal, _points, named in a buffer (no string built per name).
  char name[40];
  const auto named = [&](int i, const char* suffix) {
    std::snprintf(name, sizeof name, "plane_%d_%s", i, suffix);
    return std::string_view(name);
  };
  for (int i = 0; i < static_cast<int>(k); ++i) {
    PlaneView p{model.vec3(named(i, "centroid")), model.vec3(named(i, "normal")),
                model.scalar(named(i, "points"))};
    if (!p.centroid.allFinite() || !p.normal.allFinite() || !std::isfinite(p.points) ||
        p.normal.norm() < 0.5) {
      continue;
    }
    p.normal.normalize();
    planes.push_back(p);
  }

  // Each plane is classified once: along z_hat -> top candidate, else along +-v1 -> side.
  const PlaneView* top = nullptr;
  const PlaneView* side_neg = nullptr;  // n . v1 < 0
  const PlaneView* side_pos = nullptr;  // n . v1 > 0
  for (const PlaneView& p : planes) {
    if (p.normal.z() >= cos_tolerance_) {
      if (top == nullptr || p.centroid.z() > top->centroid.z()) top = &p;  // the highest
    } else if (std::abs(p.normal.dot(v1)) >= cos_tolerance_) {
      const PlaneView*& slot = p.normal.dot(v1) < 0.0 ? side_neg : side_pos;
      if (slot == nullptr || p.points > slot->points) slot = &p;  // the best supported
    }
  }

  auto emit = [&](const PlaneView& p, GraspKind kind, const std::string& label) {
    GraspRequest request;
    request.kind = kind;
    request.label = label;
    request.g_p = p.centroid;
    request.approach = -p.normal;
    if (!closing_direction(request.approach, v0, v1, request.closing)) return;
    request.object_width = width_along(cluster, axes, extents, request.closing);
    Grasp g = robot.make_grasp(request);
    if (g.g_p.allFinite() && g.g1.allFinite() && g.g2.allFinite() && g.pose.allFinite()) {
      if (grasps.empty()) grasps.reserve(3);  // at most two sides and the top (Table IV)
      grasps.push_back(std::move(g));
    }
  };

  if (side_neg != nullptr && side_pos != nullptr) {
    // Two opposite faces: left is the one toward -X (base frame).
    const bool neg_is_left = side_neg->normal.x() <= side_pos->normal.x();
    emit(*(neg_is_left ? side_neg : side_pos), GraspKind::kSide, "side_left");
    emit(*(neg_is_left ? side_pos : side_neg), GraspKind::kSide, "side_right");
  } else if (side_neg != nullptr || side_pos != nullptr) {
    emit(side_neg != nullptr ? *side_neg : *side_pos, GraspKind::kSide, "side");
  }
  if (top != nullptr) emit(*top, GraspKind::kTop, "top");
  return grasps;
}

}  // namespace primgrasp::box
