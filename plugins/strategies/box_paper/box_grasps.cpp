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

#include "box_grasps.h"
#include "common/support_clearance.h"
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

// The box's top height: its highest point, or the top face's centroid without points.
double highest(const Cluster& cluster, const PlaneView* top) {
  double z = top != nullptr ? top->centroid.z() : -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : cluster.points) z = std::max(z, p.z());
  return z;
}

// The model's directions, oriented box and fitted planes, as Table IV uses them.
struct BoxView {
  Eigen::Vector3d v0, v1, extents;
  Eigen::Matrix3d axes;
  int num_planes = 0;
};

// False when the model lacks a parameter or has a non-finite one.
bool read_box(const PrimitiveModel& model, BoxView& box) {
  box.v0 = model.vec3("v0");
  box.v1 = model.vec3("v1");
  box.extents = model.vec3("obb_extents");
  const std::vector<double>* axes_values = model.find("obb_axes");
  const double k = model.scalar("num_planes");
  if (!box.v0.allFinite() || !box.v1.allFinite() || !box.extents.allFinite() ||
      axes_values == nullptr || axes_values->size() != 9 || !std::isfinite(k) || k < 0.0 ||
      k > 100.0) {
    return false;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      box.axes(r, c) = (*axes_values)[static_cast<std::size_t>(3 * r + c)];
  box.num_planes = static_cast<int>(k);
  return true;
}

// Into `planes`: the model's plane_<i>_centroid, _normal, _points that are finite, the normal
// unit (names in a buffer: no string built per name).
void read_planes(const PrimitiveModel& model, int k, std::vector<PlaneView>& planes) {
  planes.clear();
  char name[40];
  const auto named = [&](int i, const char* suffix) {
    std::snprintf(name, sizeof name, "plane_%d_%s", i, suffix);
    return std::string_view(name);
  };
  for (int i = 0; i < k; ++i) {
    PlaneView p{model.vec3(named(i, "centroid")), model.vec3(named(i, "normal")),
                model.scalar(named(i, "points"))};
    if (!p.centroid.allFinite() || !p.normal.allFinite() || !std::isfinite(p.points) ||
        p.normal.norm() < 0.5) {
      continue;
    }
    p.normal.normalize();
    planes.push_back(p);
  }
}

std::string degrees(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g deg", v);
  return text;
}

}  // namespace

GraspSet BoxGraspStrategy::generate(const PrimitiveModel& model, const Cluster& cluster,
                                    const RobotAdapter& robot) const {
  GraspSet out;
  BoxView box;
  if (!read_box(model, box)) {
    for (const char* label : {"side", "top"}) {
      out.missing.push_back({label, MissingGraspReason::kInvalidModel,
                             "the model lacks finite v0, v1, obb_axes, obb_extents or num_planes"});
    }
    return out;
  }
  struct Scratch {
    std::vector<PlaneView> planes;  // kept per thread (docs/architecture.md)
  };
  std::vector<PlaneView>& planes = thread_scratch<Scratch>().planes;
  read_planes(model, box.num_planes, planes);

  // Each plane is classified once: along z_hat -> top candidate, else along +-v1 -> side.
  const PlaneView* top = nullptr;
  const PlaneView* side_neg = nullptr;  // n . v1 < 0
  const PlaneView* side_pos = nullptr;  // n . v1 > 0
  for (const PlaneView& p : planes) {
    if (p.normal.z() >= cos_tolerance_) {
      if (top == nullptr || p.centroid.z() > top->centroid.z()) top = &p;  // the highest
    } else if (std::abs(p.normal.dot(box.v1)) >= cos_tolerance_) {
      const PlaneView*& slot = p.normal.dot(box.v1) < 0.0 ? side_neg : side_pos;
      if (slot == nullptr || p.points > slot->points) slot = &p;  // the best supported
    }
  }

  const double support = clear_support_ ? plugin_support::support_height(cluster)
                                        : std::numeric_limits<double>::quiet_NaN();
  const double top_z = highest(cluster, top);
  auto emit = [&](const PlaneView& p, GraspKind kind, const std::string& label) {
    GraspRequest request;
    request.kind = kind;
    request.label = label;
    request.g_p = p.centroid;
    request.approach = -p.normal;
    if (!closing_direction(request.approach, box.v0, box.v1, request.closing)) {
      out.missing.push_back({label, MissingGraspReason::kDegenerateGeometry,
                             "v0, v1 and v0 x v1 are all within 60 deg of the approach"});
      return;
    }
    request.object_width = width_along(cluster, box.axes, box.extents, request.closing);
    // Clear of the table (docs/primitives.md): a side grasp rises at most until the fingers'
    // upper edge meets the box's top, a top grasp until its tips hold only 1 cm of the sides.
    const double limit = kind == GraspKind::kSide
                             ? plugin_support::side_raise_limit(robot, request, top_z)
                             : plugin_support::top_raise_limit(robot, request);
    Grasp g = plugin_support::clear_of_support(robot, request, support, limit);
    if (g.g_p.allFinite() && g.g1.allFinite() && g.g2.allFinite() && g.pose.allFinite()) {
      if (out.grasps.empty()) out.grasps.reserve(3);  // at most two sides and the top (Table IV)
      out.grasps.push_back(std::move(g));
    } else {
      out.missing.push_back({label, MissingGraspReason::kRobotRefused,
                             "the robot adapter's grasp for this face is not finite"});
    }
  };

  const std::string of_planes =
      " (" + std::to_string(planes.size()) + (planes.size() == 1 ? " face" : " faces") + " fitted)";
  if (side_neg != nullptr && side_pos != nullptr) {
    // Two opposite faces: left is the one toward -X (base frame).
    const bool neg_is_left = side_neg->normal.x() <= side_pos->normal.x();
    emit(*(neg_is_left ? side_neg : side_pos), GraspKind::kSide, "side_left");
    emit(*(neg_is_left ? side_pos : side_neg), GraspKind::kSide, "side_right");
  } else if (side_neg != nullptr || side_pos != nullptr) {
    emit(side_neg != nullptr ? *side_neg : *side_pos, GraspKind::kSide, "side");
  } else {
    out.missing.push_back({"side", MissingGraspReason::kFaceNotFound,
                           "no fitted face has its normal within " + degrees(tolerance_deg_) +
                               " of +-v1 and not of +Z" + of_planes});
  }
  if (top != nullptr) {
    emit(*top, GraspKind::kTop, "top");
  } else {
    out.missing.push_back(
        {"top", MissingGraspReason::kFaceNotFound,
         "no fitted face has its normal within " + degrees(tolerance_deg_) + " of +Z" + of_planes});
  }
  return out;
}

}  // namespace primgrasp::box
