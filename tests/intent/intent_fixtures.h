// Small hand-made inputs for the intent tests (not the evaluation's data, which comes from the
// detector): poses, candidates, a two-object detection.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "primgrasp/intent_scorer.h"
#include "primgrasp/types.h"

namespace primgrasp::intent_test {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

inline Eigen::Quaterniond rz(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()));
}

inline EndEffectorSample sample(double t, const Eigen::Vector3d& p,
                                const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  EndEffectorSample s;
  s.t = t;
  s.position = p;
  s.orientation = q;
  return s;
}

inline IntentCandidate candidate(int object, int grasp, const Eigen::Vector3d& p,
                                 const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  IntentCandidate c;
  c.object = object;
  c.grasp = grasp;
  c.position = p;
  c.orientation = q;
  return c;
}

inline Grasp grasp_at(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, bool fits = true) {
  Grasp g;
  g.kind = GraspKind::kSide;
  g.label = "side";
  g.g_p = p;
  g.g_p_offset = p;
  g.g1 = p;
  g.g2 = p;
  g.pose.setIdentity();
  g.pose.topLeftCorner<3, 3>() = q.toRotationMatrix();
  g.pose.topRightCorner<3, 1>() = p;
  g.pre_grasp = g.pose;
  g.fits_gripper = fits;
  return g;
}

// Two objects: object 0 with grasps at (0.2, 0, 0.1) [top-like, yaw 0] and (0.2, 0.05, 0.1)
// [yaw 90]; object 1 with one grasp at (-0.2, 0, 0.1) and one that does not fit the gripper.
inline Detection two_object_detection() {
  Detection d;
  d.input.path = "hand-made";
  d.frame_source = "camera_axes";
  for (int id = 0; id < 2; ++id) {
    DetectedObject o;
    o.id = id;
    o.num_points = 100;
    o.centroid = Eigen::Vector3d(id == 0 ? 0.2 : -0.2, 0.0, 0.05);
    o.delta = 0.1;
    PrimitiveModel m;
    m.type = "sphere";
    m.set("center", o.centroid);
    m.set("radius", std::vector<double>{0.04});
    m.rmse = 0.001;
    o.primitive = m;
    if (id == 0) {
      o.grasps.push_back(grasp_at({0.2, 0.0, 0.1}, rz(0)));
      o.grasps.push_back(grasp_at({0.2, 0.05, 0.1}, rz(90)));
    } else {
      o.grasps.push_back(grasp_at({-0.2, 0.0, 0.1}, rz(0)));
      o.grasps.push_back(grasp_at({-0.2, 0.1, 0.1}, rz(0), false));
    }
    d.objects.push_back(o);
  }
  return d;
}

}  // namespace primgrasp::intent_test
