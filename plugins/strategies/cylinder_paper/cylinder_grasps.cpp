// Grasp generation for cylindrical objects, Table III.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "common/status_writer.h"
#include "common/support_clearance.h"
#include "cylinder_paper.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp {
namespace {

// Into `r` (its label's storage reused).
void request(GraspRequest& r, GraspKind kind, const char* label, const Eigen::Vector3d& g_p,
             const Eigen::Vector3d& approach, const Eigen::Vector3d& closing, double width) {
  r.kind = kind;
  r.label = label;
  r.g_p = g_p;
  r.approach = approach;
  r.closing = closing;
  r.object_width = width;
}

void missing(GraspSet& out, const char* label, MissingGraspReason reason, std::string message) {
  out.missing.push_back({label, reason, std::move(message)});
}

// Table III's groups of a model too broken to tell upright from lateral.
GraspSet invalid_model() {
  GraspSet out;
  for (const char* label : {"side", "top", "pinch"}) {
    missing(out, label, MissingGraspReason::kInvalidModel,
            "the model lacks a finite axis, point, radius > 0, height >= 0 or upright flag");
  }
  return out;
}

// At most two per cylinder (Table III), kept per thread: a label's string keeps its storage.
struct Requests {
  GraspRequest r[2];
  int n = 0;
  GraspRequest& next() { return r[n++]; }
  const GraspRequest* begin() const { return r; }
  const GraspRequest* end() const { return r + n; }
  std::size_t size() const { return static_cast<std::size_t>(n); }
};

// The model's parameters as Table III names them.
struct CylinderView {
  Eigen::Vector3d a, c_c, c_pr;
  double c_r, c_h;
  bool protrusion;
};

// Upright and within Omega: Side (or Side opposite the protrusion) and Top.
void upright_requests(const CylinderView& v, Requests& requests, GraspSet& out) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (v.protrusion) {
    // Side grasp (protrusion). Table III writes g_p = c_c + c_r c_pr, but the text grasps
    // "on the opposite side of a protrusion"; our c_pr points toward the protrusion, so
    // g_p = c_c - c_r c_pr and the gripper approaches along +c_pr.
    const Eigen::Vector3d pr = v.c_pr.normalized();
    Eigen::Vector3d c_perp_pr = pr.cross(v.a);
    if (c_perp_pr.norm() > 1e-6) {
      c_perp_pr.normalize();
      request(requests.next(), GraspKind::kSide, "side_opposite_protrusion", v.c_c - v.c_r * pr, pr,
              c_perp_pr, 2 * v.c_r);
    } else {
      missing(out, "side_opposite_protrusion", MissingGraspReason::kDegenerateGeometry,
              "the protrusion direction is along the axis: no closing direction");
    }
  } else {
    // Side grasp (upright): g_p = c_c + c_r y, g_{1,2} = g'_p -/+ Omega/2 x.
    request(requests.next(), GraspKind::kSide, "side", v.c_c + v.c_r * y, -y, x, 2 * v.c_r);
  }
  // Top grasp (upright): g_p = c_c + c_h/2 z, g_{1,2} = g'_p -/+ Omega/2 x.
  request(requests.next(), GraspKind::kTop, "top", v.c_c + v.c_h / 2 * z, -z, x, 2 * v.c_r);
}

}  // namespace

GraspSet cylinder_grasps(const PrimitiveModel& model, const CylinderGraspOptions& options,
                         const RobotAdapter& robot, double support, double rim) {
  const Eigen::Vector3d axis = model.vec3("axis");
  const double upright_flag = model.scalar("upright");
  CylinderView v{axis,
                 model.vec3("point"),
                 model.vec3("protrusion_direction"),
                 model.scalar("radius"),
                 model.scalar("height"),
                 false};
  if (model.type != "cylinder" || !axis.allFinite() || !(axis.norm() > 0.5) || !v.c_c.allFinite() ||
      !(v.c_r > 0.0) || !std::isfinite(v.c_r) || !(v.c_h >= 0.0) || !std::isfinite(v.c_h) ||
      !std::isfinite(upright_flag)) {
    return invalid_model();
  }
  v.a = axis.normalized();
  v.protrusion = model.scalar("protrusion") > 0.5 && v.c_pr.allFinite() && v.c_pr.norm() > 0.5;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const double omega = robot.max_opening();
  const bool upright = upright_flag > 0.5;
  const bool wide = v.c_r > omega / 2;  // Side and Top are not feasible (Sec. IV-B-2)

  Requests& requests = thread_scratch<Requests>();
  requests.n = 0;
  GraspSet out;
  if (!upright) {
    // Top grasp (lateral): g_p = c_c + c_r z, g_{1,2} = g'_p -/+ Omega/2 c_perp.
    // c_perp = axis x z is horizontal and orthogonal to the axis; a lateral axis is at least
    // upright_max_tilt_deg away from Z, so the cross product does not vanish.
    Eigen::Vector3d c_perp = v.a.cross(z);
    if (!(c_perp.norm() > 1e-6)) {
      missing(out, "top", MissingGraspReason::kDegenerateGeometry,
              "a lateral cylinder's axis along Z leaves no closing direction");
      return out;
    }
    c_perp.normalize();
    request(requests.next(), GraspKind::kTop, "top", v.c_c + v.c_r * z, -z, c_perp, 2 * v.c_r);
  } else if (wide) {
    // Pinch grasp: g_p = c_c + c_r y + c_h/2 z (at most the rim), g_{1,2} = g'_p -/+ Omega/2 y; the
    // fingers hold the rim, whose thickness is pinch_wall. Side and Top would close across the
    // diameter.
    const std::string why = "diameter " + plugin_support::metres(2 * v.c_r) + " wider than Omega " +
                            plugin_support::metres(omega) + " (pinch instead)";
    missing(out, "side", MissingGraspReason::kWiderThanGripper, why);
    missing(out, "top", MissingGraspReason::kWiderThanGripper, why);
    // Not above the object's highest point, where the points give one: a fit's c_h / 2 above
    // c_c lies above the rim when the axis tilts (a bowl's shell fits a cylinder badly), and
    // the fingers would close on air there.
    Eigen::Vector3d g_p = v.c_c + v.c_r * y + v.c_h / 2 * z;
    if (std::isfinite(rim)) g_p.z() = std::min(g_p.z(), rim);
    request(requests.next(), GraspKind::kPinch, "pinch", g_p, -z, y, options.pinch_wall);
  } else {
    upright_requests(v, requests, out);
  }

  out.grasps.reserve(requests.size());
  const double top = upright ? v.c_c.z() + v.c_h / 2 : v.c_c.z() + v.c_r;
  for (const GraspRequest& r : requests) {
    // Clear of the table (docs/primitives.md): a side grasp rises at most until the fingers'
    // upper edge meets the top, a grasp from above until its tips hold only 1 cm of the side.
    const double limit = r.kind == GraspKind::kSide
                             ? plugin_support::side_raise_limit(robot, r, top)
                             : plugin_support::top_raise_limit(robot, r);
    Grasp g = plugin_support::clear_of_support(robot, r, support, limit);
    // A lateral cylinder wider than the gripper keeps its Top grasp, marked as not fitting.
    if (!upright && wide) g.fits_gripper = false;
    out.grasps.push_back(std::move(g));
  }
  return out;
}

}  // namespace primgrasp
