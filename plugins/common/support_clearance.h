// Grasps kept clear of the support plane: the primitives' strategies raise a grasp's g_p along +Z
// by the least amount that lifts the robot adapter's hand volume (palm and fingers, the boxes the
// collision check and the simulation use) a clearance above the table, within a limit each
// strategy states for its grasp (docs/primitives.md, "Clear of the table"). Base frame, metres.
// Header-only; include only from a plugin's .cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp::plugin_support {

// How far above the support the hand's lowest point stays: the collision check's default margin
// (collision.margin, 1 cm) and 2 mm for the plane's own noise, so that a raised grasp is free of
// the plane for the check too.
inline constexpr double kSupportClearance = 0.012;
// A grasp from above keeps its fingertips at least this far below its original g_p (the top of
// the object), so that the fingers still hold a band of its sides.
inline constexpr double kMinFingerOverlap = 0.01;

// The lowest height (z) that box `b` of the tool frame reaches at `pose`.
inline double box_bottom(const HandBox& b, const Eigen::Matrix4d& pose) {
  const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>();
  const double centre = (r * b.center + pose.topRightCorner<3, 1>()).z();
  return centre - r.row(2).cwiseAbs().dot(b.half_size);
}

// The lowest height of the hand's palm and fingers at `pose`.
inline double hand_bottom(const HandVolume& hand, const Eigen::Matrix4d& pose) {
  return std::min({box_bottom(hand.palm, pose), box_bottom(hand.fingers[0], pose),
                   box_bottom(hand.fingers[1], pose)});
}

// Half the height a finger spans at `pose` (for a side grasp, half its width across).
inline double finger_half_height(const HandVolume& hand, const Eigen::Matrix4d& pose) {
  return pose.topLeftCorner<3, 3>().row(2).cwiseAbs().dot(hand.fingers[0].half_size);
}

// How far past g_p, along the unit `approach`, the fingertips of grasp `g` reach (the farthest
// point of its finger boxes), m.
inline double fingertip_reach(const Grasp& g, const HandVolume& hand,
                              const Eigen::Vector3d& approach) {
  const Eigen::Matrix3d rot = g.pose.topLeftCorner<3, 3>();
  const Eigen::Vector3d origin = g.pose.topRightCorner<3, 1>();
  double depth = -std::numeric_limits<double>::infinity();
  for (const HandBox& b : hand.fingers) {
    const double centre = (rot * b.center + origin - g.g_p).dot(approach);
    depth = std::max(depth, centre + (rot.transpose() * approach).cwiseAbs().dot(b.half_size));
  }
  return depth;
}

// The height of the support under a cluster: the base frame's z = 0, the table top when the frame
// comes from the support plane, if the cluster stands on or above it (its lowest point at most
// 2 cm below: noise and the plane's error); NaN (no known support, the grasps stay as they are)
// when it lies lower, as in a frame without the plane, where z = 0 is no table.
inline double support_height(const Cluster& cluster) {
  double low = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : cluster.points) low = std::min(low, p.z());
  return low >= -0.02 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
}

// The grasp of `request`, its g_p raised along +Z by the least amount that keeps the hand, at the
// pose and at the pre-grasp, kSupportClearance above `support`. Unchanged when the hand is clear
// already, or when it would take more than `max_raise` (the grasp then stays as the table of the
// paper gives it, and the collision check marks it). Never throws.
inline Grasp clear_of_support(const RobotAdapter& robot, GraspRequest request, double support,
                              double max_raise) {
  Grasp g = robot.make_grasp(request);
  if (!g.pose.allFinite() || !g.pre_grasp.allFinite() || !std::isfinite(support)) return g;
  const HandVolume hand = robot.hand_volume();
  const double low = std::min(hand_bottom(hand, g.pose), hand_bottom(hand, g.pre_grasp));
  const double raise = support + kSupportClearance - low;
  if (!(raise > 0.0) || !(raise <= max_raise)) return g;
  request.g_p.z() += raise;
  return robot.make_grasp(request);
}

// For a grasp from above: how far its g_p may rise with the fingertips still kMinFingerOverlap
// below the original g_p. 0 when they do not reach that deep.
inline double top_raise_limit(const RobotAdapter& robot, const GraspRequest& request) {
  const Grasp g = robot.make_grasp(request);
  if (!g.pose.allFinite()) return 0.0;
  const HandVolume hand = robot.hand_volume();
  const double tips =
      std::min(box_bottom(hand.fingers[0], g.pose), box_bottom(hand.fingers[1], g.pose));
  return std::max(0.0, request.g_p.z() - kMinFingerOverlap - tips);
}

// For a grasp from the side: how far its g_p may rise with the fingers' upper edge still at or
// below `top`, the object's top.
inline double side_raise_limit(const RobotAdapter& robot, const GraspRequest& request, double top) {
  const Grasp g = robot.make_grasp(request);
  if (!g.pose.allFinite()) return 0.0;
  const double edge = g.g_p_offset.z() + finger_half_height(robot.hand_volume(), g.pose);
  return std::max(0.0, top - edge);
}

}  // namespace primgrasp::plugin_support
