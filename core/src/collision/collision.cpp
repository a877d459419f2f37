#include "collision/collision.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "primgrasp/thread_scratch.h"

namespace primgrasp::internal {
namespace {

// A hand box as the check uses it, in the tool frame: the box at the grasp pose (grown or
// shrunk by `delta`, never below half its size) and its sweep back along the approach to the
// pre-grasp.
struct SweptBox {
  Eigen::Vector3d center, half;              // at the grasp pose
  Eigen::Vector3d swept_center, swept_half;  // from the pre-grasp to the grasp
  double lo = 0, hi = 0;                     // its extent along the approach at the grasp
};

SweptBox sweep(const HandBox& box, const Eigen::Vector3d& approach, double distance, double delta) {
  SweptBox s;
  s.center = box.center;
  s.half = (box.half_size + Eigen::Vector3d::Constant(delta)).cwiseMax(0.5 * box.half_size);
  s.swept_center = s.center - 0.5 * distance * approach;
  s.swept_half = s.half + 0.5 * distance * approach.cwiseAbs();
  const double c = s.center.dot(approach);
  const double h = s.half.dot(approach.cwiseAbs());
  s.lo = c - h;
  s.hi = c + h;
  return s;
}

bool inside(const Eigen::Vector3d& p, const Eigen::Vector3d& center, const Eigen::Vector3d& half) {
  return ((p - center).cwiseAbs() - half).maxCoeff() <= 0.0;
}

// The hand's boxes of one grasp, in its tool frame and placed in the base frame: grown by the
// margin against everything else, shrunk by it against the grasped object itself, which the
// palm and fingers touch by design (the palm face at g_p, the inner faces at the object's sides
// when it is nearly Omega wide): only its points deeper than the margin count.
struct PlacedHand {
  std::array<SweptBox, 3> boxes;      // palm, finger 0, finger 1
  std::array<SweptBox, 3> own_boxes;  // the same, shrunk
  Eigen::Matrix3d rotation;           // tool -> base
  Eigen::Vector3d origin;             // the grasp pose's origin, base frame
  Eigen::Vector3d approach_tool;
  double distance = 0;                                      // pre-grasp to grasp, m
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();  // bounds the swept boxes, base frame
  double sphere_radius2 = 0;
};

PlacedHand place(const Grasp& grasp, const HandVolume& hand, double margin) {
  PlacedHand h;
  h.rotation = grasp.pose.topLeftCorner<3, 3>();
  h.origin = grasp.pose.topRightCorner<3, 1>();
  h.approach_tool = hand.approach;
  h.distance = (grasp.pre_grasp.topRightCorner<3, 1>() - h.origin).norm();
  if (!std::isfinite(h.distance)) h.distance = 0.0;
  const HandBox* src[3] = {&hand.palm, &hand.fingers[0], &hand.fingers[1]};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int b = 0; b < 3; ++b) {
    h.boxes[b] = sweep(*src[b], hand.approach, h.distance, margin);
    h.own_boxes[b] = sweep(*src[b], hand.approach, h.distance, -margin);
    lo = lo.cwiseMin(h.boxes[b].swept_center - h.boxes[b].swept_half);
    hi = hi.cwiseMax(h.boxes[b].swept_center + h.boxes[b].swept_half);
  }
  h.sphere_center = h.rotation * (0.5 * (lo + hi)) + h.origin;
  h.sphere_radius2 = (0.5 * (hi - lo)).squaredNorm();
  return h;
}

// The first shift from the pre-grasp (0 .. distance) at which box `b`, moving along the
// approach, contains the tool-frame point p (which lies in its sweep).
double first_contact(const PlacedHand& h, const SweptBox& b, const Eigen::Vector3d& p) {
  const double u = p.dot(h.approach_tool);
  return std::clamp(u - b.hi + h.distance, 0.0, h.distance);
}

// The support plane against the moving boxes: below the plane -> hit, with the first shift.
bool plane_hit(const PlacedHand& h, const CollisionScene& scene, double& travel) {
  if (!scene.plane) return false;
  const double k = scene.normal.dot(h.rotation * h.approach_tool);  // height change per metre
  bool hit = false;
  for (const SweptBox& b : h.boxes) {
    double lowest = 1e300;  // at the grasp pose
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d s((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
      const Eigen::Vector3d p = h.rotation * (b.center + b.half.cwiseProduct(s)) + h.origin;
      lowest = std::min(lowest, scene.normal.dot(p) + scene.offset);
    }
    // Lowest height at shift s from the pre-grasp: lowest - (distance - s) * k.
    if (lowest - h.distance * k >= 0.0 && lowest >= 0.0) continue;
    hit = true;
    const double s = k < 0.0 ? h.distance - lowest / k : 0.0;
    travel = std::min(travel, std::clamp(s, 0.0, h.distance));
  }
  return hit;
}

// Per source of scene points: how many lie in the hand and the first shift that meets one.
struct SourceCounts {
  std::vector<int> objects;  // per object id
  std::vector<double> objects_travel;
  int own = 0, unsegmented = 0;
  double own_travel = 0, unsegmented_travel = 0;
  void reset(std::size_t n, double distance) {
    objects.assign(n, 0);
    objects_travel.assign(n, distance);
    own = unsegmented = 0;
    own_travel = unsegmented_travel = distance;
  }
};

void count_points(const PlacedHand& h, int object, const CollisionScene& scene, SourceCounts& c) {
  const Eigen::Matrix3d to_tool = h.rotation.transpose();
  for (std::size_t i = 0; i < scene.points.size(); ++i) {
    if ((scene.points[i] - h.sphere_center).squaredNorm() > h.sphere_radius2) continue;
    const Eigen::Vector3d p = to_tool * (scene.points[i] - h.origin);
    const int owner = scene.owner[i];
    double first = h.distance + 1.0;
    for (const SweptBox& b : owner == object ? h.own_boxes : h.boxes) {
      if (inside(p, b.swept_center, b.swept_half)) first = std::min(first, first_contact(h, b, p));
    }
    if (first > h.distance) continue;
    if (owner == object) {
      ++c.own;
      c.own_travel = std::min(c.own_travel, first);
    } else if (owner >= 0 && static_cast<std::size_t>(owner) < c.objects.size()) {
      ++c.objects[static_cast<std::size_t>(owner)];
      c.objects_travel[static_cast<std::size_t>(owner)] =
          std::min(c.objects_travel[static_cast<std::size_t>(owner)], first);
    } else {
      ++c.unsegmented;
      c.unsegmented_travel = std::min(c.unsegmented_travel, first);
    }
  }
}

constexpr int kNoOwner = -1;  // a scene point no object holds: unsegmented
constexpr int kNoise = -2;    // a cluster's point the outlier removal dropped

// Every point of `clusters` (when given) marked as noise; the objects' own points are then
// given their owner over it.
void mark_cluster_noise(const std::vector<std::vector<int>>* clusters, std::vector<int>& owner_of) {
  if (clusters == nullptr) return;
  for (const std::vector<int>& c : *clusters) {
    for (int i : c) {
      if (i >= 0 && static_cast<std::size_t>(i) < owner_of.size()) {
        owner_of[static_cast<std::size_t>(i)] = kNoise;
      }
    }
  }
}

}  // namespace

void collision_scene(const PointCloud& cloud, const Detection& detection, double min_height,
                     CollisionScene& scene, const std::vector<std::vector<int>>* clusters) {
  const Eigen::Matrix3d R = detection.camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = detection.camera_to_base.topRightCorner<3, 1>();
  const SupportPlane& sp = detection.support_plane;
  scene.plane = sp.found;
  if (scene.plane) {
    scene.normal = R * sp.normal;  // toward the sensor's side: up
    scene.offset = sp.offset - scene.normal.dot(t);
  }
  struct Owners {
    std::vector<int> of;  // per cloud index, kept from frame to frame
  };
  std::vector<int>& owner_of = thread_scratch<Owners>().of;
  owner_of.assign(cloud.size(), kNoOwner);
  mark_cluster_noise(clusters, owner_of);
  scene.objects = 0;
  for (const DetectedObject& o : detection.objects) {
    scene.objects = std::max(scene.objects, o.id + 1);
    for (int i : o.indices) {
      if (i >= 0 && static_cast<std::size_t>(i) < owner_of.size()) {
        owner_of[static_cast<std::size_t>(i)] = o.id;
      }
    }
  }
  scene.points.clear();
  scene.owner.clear();
  // At their bound once (a first frame would otherwise regrow them a dozen times); capacity that
  // no point uses is never touched, so it costs address space, not memory.
  scene.points.reserve(cloud.size());
  scene.owner.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite() || owner_of[i] == kNoise) continue;
    const Eigen::Vector3d p = R * cloud.points[i].cast<double>() + t;
    if (scene.plane && scene.normal.dot(p) + scene.offset <= min_height) continue;
    scene.points.push_back(p);
    scene.owner.push_back(owner_of[i]);
  }
}

GraspCollision check_grasp(const Grasp& grasp, int object, const HandVolume& hand,
                           const CollisionScene& scene, const CollisionOptions& options) {
  GraspCollision out;
  out.checked = true;
  if (!grasp.pose.allFinite() || !grasp.pre_grasp.allFinite()) {
    out.free = false;
    out.travel = 0.0;
    return out;
  }
  const PlacedHand h = place(grasp, hand, options.margin);
  double travel = h.distance;
  out.support_plane = plane_hit(h, scene, travel);
  SourceCounts& c = thread_scratch<SourceCounts>();
  c.reset(static_cast<std::size_t>(std::max(0, scene.objects)), h.distance);
  count_points(h, object, scene, c);
  const int enough = std::max(1, options.min_points);
  if (c.own >= enough) {
    out.own_object = true;
    travel = std::min(travel, c.own_travel);
  }
  if (c.unsegmented >= enough) {
    out.unsegmented = true;
    travel = std::min(travel, c.unsegmented_travel);
  }
  for (std::size_t id = 0; id < c.objects.size(); ++id) {
    if (c.objects[id] < enough) continue;
    out.objects.push_back(static_cast<int>(id));
    travel = std::min(travel, c.objects_travel[id]);
  }
  out.free = !out.support_plane && !out.own_object && !out.unsegmented && out.objects.empty();
  out.travel = travel;
  return out;
}

void order_grasps(DetectedObject& object) {
  const std::vector<Grasp>& g = object.grasps;
  object.grasp_order.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) object.grasp_order[i] = static_cast<int>(i);
  auto rank = [&g](int i) {
    const Grasp& x = g[static_cast<std::size_t>(i)];
    const int group = x.fits_gripper ? (x.collision.free ? 0 : 1) : 2;
    // A colliding grasp that gets further before its first hit is nearer to a free one.
    const double travel = group == 1 && std::isfinite(x.collision.travel) ? x.collision.travel : 0;
    const double score = std::isfinite(x.score) ? x.score : 0.0;
    return std::make_tuple(group, -travel, -score, i);
  };
  std::sort(object.grasp_order.begin(), object.grasp_order.end(),
            [&rank](int a, int b) { return rank(a) < rank(b); });
}

void check_collisions(const PointCloud& cloud, const CollisionOptions& options, double min_height,
                      const RobotAdapter& robot, Detection& detection,
                      const std::vector<std::vector<int>>* clusters) {
  if (options.enabled) {
    CollisionScene& scene = thread_scratch<CollisionScene>();
    collision_scene(cloud, detection, min_height, scene, clusters);
    const HandVolume hand = robot.hand_volume();
    for (DetectedObject& o : detection.objects) {
      for (Grasp& g : o.grasps) {
        g.collision = check_grasp(g, o.id, pre_shaped(hand, g.object_width), scene, options);
      }
      if (options.action == CollisionOptions::Action::kDrop) {
        o.grasps.erase(std::remove_if(o.grasps.begin(), o.grasps.end(),
                                      [](const Grasp& g) { return !g.collision.free; }),
                       o.grasps.end());
      }
    }
  }
  for (DetectedObject& o : detection.objects) order_grasps(o);
}

}  // namespace primgrasp::internal
