// The grasps' collision check and the grasp order per object (docs/frames.md, "Collision check"
// and "Grasp order"). Internal header.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "primgrasp/cloud.h"
#include "primgrasp/options.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp::internal {

// What the hands are checked against, in the base frame: the support plane as
// normal . p + offset = 0 (normal up; `plane` false when the frame has none), and the finite
// points more than `min_height` above it, each with the id of the detected object holding it
// (-1: none).
struct CollisionScene {
  bool plane = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  std::vector<Eigen::Vector3d> points;
  std::vector<int> owner;
  int objects = 0;  // object ids are below this
};

// Into `scene` (its buffers reused). `min_height`: points closer to the plane count as the
// plane's (the workspace's lower bound, workspace.min.z). `clusters`: the segmenter's clusters
// before outlier removal (input indices); a point of one that no detected object holds is one the
// outlier removal dropped as noise (fewer neighbours than outlier_removal asks), not an obstacle,
// and is left out. Without them every point no object holds is kept (`unsegmented`).
void collision_scene(const PointCloud& cloud, const Detection& detection, double min_height,
                     CollisionScene& scene,
                     const std::vector<std::vector<int>>* clusters = nullptr);

// One grasp of object `object` (its id): the palm and finger boxes of `hand`, grown by
// options.margin, swept along the approach from the grasp's pre_grasp to its pose. A box meets
// the plane when a corner lies below it, and a point source when at least options.min_points of
// its points lie inside a box. The grasped object's points count only inside the palm or a
// finger shrunk by the margin (at most to half their size): those between the fingers are what
// the hand closes on, and its surface at the palm face or the inner faces is a contact, not a
// collision. Never throws.
GraspCollision check_grasp(const Grasp& grasp, int object, const HandVolume& hand,
                           const CollisionScene& scene, const CollisionOptions& options);

// The object's grasp_order: collision-free grasps that fit the gripper first, then colliding
// ones that fit (the longest free travel first), then those that do not fit; within each, by
// the strategy's score (higher first), then in the strategy's order. An unchecked grasp counts
// as free.
void order_grasps(DetectedObject& object);

// Every grasp of the detection: its collision (when options.enabled), colliding grasps dropped
// with Action::kDrop, then each object's grasp_order. `clusters` as for collision_scene.
void check_collisions(const PointCloud& cloud, const CollisionOptions& options, double min_height,
                      const RobotAdapter& robot, Detection& detection,
                      const std::vector<std::vector<int>>* clusters = nullptr);

}  // namespace primgrasp::internal
