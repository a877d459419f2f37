// The collision check of core/src/collision: a hand swept from the pre-grasp to the grasp
// against the support plane and the scene points (docs/frames.md, "Collision check").
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "collision/collision.h"
#include "parallel_gripper.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/output.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"

namespace primgrasp::internal {
namespace {

// The default generic gripper: Omega 0.085, fingers 0.045 long from the tool origin along
// +approach, 0.01 thick, 0.02 wide; palm 0.06 deep behind the origin; pre-grasp 0.10 back.
std::unique_ptr<RobotAdapter> gripper() {
  return make_parallel_gripper(nlohmann::json::object());
}

// The check's options of these tests: a 5 mm margin, 3 points (not the defaults, which may
// change with the development scenes).
CollisionOptions options() {
  CollisionOptions o;
  o.margin = 0.005;
  o.min_points = 3;
  return o;
}

// A top grasp at g_p (base frame) closing along x.
Grasp top_grasp(const RobotAdapter& robot, const Eigen::Vector3d& g_p) {
  GraspRequest q;
  q.g_p = g_p;
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  q.object_width = 0.05;
  return robot.make_grasp(q);
}

// The plane z = 0 and points: a 5 cm cube's top face points of object `id` around `c`.
CollisionScene scene_with_plane() {
  CollisionScene s;
  s.plane = true;
  s.normal = Eigen::Vector3d::UnitZ();
  s.offset = 0.0;
  return s;
}
void add_block(CollisionScene& s, const Eigen::Vector3d& c, double half, int id) {
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j)
      for (int k = -5; k <= 5; ++k) {
        s.points.push_back(c + half / 5.0 * Eigen::Vector3d(i, j, k));
        s.owner.push_back(id);
      }
  s.objects = std::max(s.objects, id + 1);
}

TEST(CollisionCheck, AGraspInFreeSpaceIsFreeWithTheWholeTravel) {
  const auto robot = gripper();
  CollisionScene s = scene_with_plane();
  add_block(s, {0.0, 0.0, 0.03}, 0.02, 0);  // 4 cm cube, top at 5 cm
  // The fingers (4.5 cm from g_p down) straddle the 4 cm cube: its points lie between them.
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.10});
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), s, options());
  EXPECT_TRUE(c.checked);
  EXPECT_TRUE(c.free);
  EXPECT_FALSE(c.own_object);
  EXPECT_NEAR(c.travel, 0.10, 1e-12);  // the pre-grasp distance
}

TEST(CollisionCheck, FingersBelowTheTableHitTheSupportPlaneWhereTheyReachIt) {
  const auto robot = gripper();
  const CollisionScene s = scene_with_plane();
  // Fingertips at 0.02 - 0.045 = -0.025 (margin 0.005: -0.03): the moving box reaches z = 0
  // after 0.07 of the 0.10 travel (lowest corner starts at +0.07, margin included).
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.02});
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), s, options());
  EXPECT_FALSE(c.free);
  EXPECT_TRUE(c.support_plane);
  EXPECT_NEAR(c.travel, 0.07, 1e-9);
}

TEST(CollisionCheck, AnotherObjectUnderAFingerIsNamed) {
  const auto robot = gripper();
  CollisionScene s = scene_with_plane();
  add_block(s, {0.0, 0.0, 0.03}, 0.02, 0);
  // Object 1's block in finger 1's path (x = +0.0425 .. +0.0525, z 0.055 .. 0.10 at the grasp).
  add_block(s, {0.05, 0.0, 0.07}, 0.005, 1);
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.10});
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), s, options());
  EXPECT_FALSE(c.free);
  EXPECT_EQ(c.objects, std::vector<int>{1});
  EXPECT_FALSE(c.own_object);
  EXPECT_FALSE(c.support_plane);
}

// A patch of object `id`'s points: x in [x0, x1], y in [-0.02, 0.02] (2 mm steps), at height z.
void add_patch(CollisionScene& s, double x0, double x1, double z, int id) {
  for (double x = x0; x <= x1 + 1e-9; x += 0.002)
    for (double y = -0.02; y <= 0.02 + 1e-9; y += 0.002) {
      s.points.emplace_back(x, y, z);
      s.owner.push_back(id);
    }
  s.objects = std::max(s.objects, id + 1);
}

TEST(CollisionCheck, TheObjectsOwnPointsCountOnlyDeepInThePalmOrAFinger) {
  const auto robot = gripper();
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.12});  // fingers z 0.075 .. 0.12
  // Its top face at the palm face (z = g_p +/- 2 mm, sensor noise): a contact, not a collision.
  CollisionScene touch = scene_with_plane();
  add_patch(touch, -0.035, 0.035, 0.122, 0);  // 7 cm wide: fits between the fingers
  add_patch(touch, -0.035, 0.035, 0.118, 0);
  EXPECT_TRUE(check_grasp(g, 0, robot->hand_volume(), touch, options()).free);
  // Wider than Omega: its top under finger 1 (x 0.0425 .. 0.0525), 2 cm below the palm face.
  CollisionScene wide = scene_with_plane();
  add_patch(wide, -0.06, 0.06, 0.10, 0);
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), wide, options());
  EXPECT_FALSE(c.free);
  EXPECT_TRUE(c.own_object);
  EXPECT_TRUE(c.objects.empty());
  // The same points as another object's: a collision with it, grown boxes.
  CollisionScene other = scene_with_plane();
  add_patch(other, 0.053, 0.056, 0.10, 1);  // 0.5-3.5 mm beside finger 1: inside the margin
  EXPECT_EQ(check_grasp(g, 0, robot->hand_volume(), other, options()).objects, std::vector<int>{1});
}

TEST(CollisionCheck, TheHandPreShapedToTheObjectsWidthClearsANeighbourBesideIt) {
  const auto robot = gripper();
  CollisionScene s = scene_with_plane();
  add_block(s, {0.0, 0.0, 0.03}, 0.02, 0);              // 4 cm cube, top at 5 cm
  add_patch(s, 0.052, 0.054, 0.03, 1);                  // a neighbour 3.2-3.4 cm beside the cube
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.06});  // fingers z 0.015 .. 0.06
  // Open at Omega, finger 1 spans x 0.0425 .. 0.0525 (0.0575 with the 5 mm margin): a hit.
  EXPECT_EQ(check_grasp(g, 0, robot->hand_volume(), s, options()).objects, std::vector<int>{1});
  // Pre-shaped to 4 cm + 2 x 1.5 cm, it spans 0.035 .. 0.045 (0.05 with the margin).
  const HandVolume pre = pre_shaped(robot->hand_volume(), 0.04);
  EXPECT_TRUE(check_grasp(g, 0, pre, s, options()).free);
}

TEST(CollisionCheck, FewerPointsThanMinPointsDoNotCount) {
  const auto robot = gripper();
  CollisionScene s = scene_with_plane();
  s.points = {{0.052, 0.0, 0.08}, {0.053, 0.0, 0.08}};  // two stray points under finger 1
  s.owner = {-1, -1};
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.10});
  CollisionOptions o = options();
  EXPECT_TRUE(check_grasp(g, 0, robot->hand_volume(), s, o).free);
  o.min_points = 2;
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), s, o);
  EXPECT_FALSE(c.free);
  EXPECT_TRUE(c.unsegmented);
}

TEST(CollisionCheck, ThePreGraspItselfCollidingHasNoTravel) {
  const auto robot = gripper();
  CollisionScene s = scene_with_plane();
  add_block(s, {0.0, 0.0, 0.21}, 0.02, 1);  // object 1 in the pre-grasp's palm (z 0.20 .. 0.26)
  const Grasp g = top_grasp(*robot, {0.0, 0.0, 0.10});
  const GraspCollision c = check_grasp(g, 0, robot->hand_volume(), s, options());
  EXPECT_FALSE(c.free);
  EXPECT_EQ(c.travel, 0.0);
}

Grasp graded(bool fits, bool free, double score) {
  Grasp g;
  g.fits_gripper = fits;
  g.collision.checked = true;
  g.collision.free = free;
  g.score = score;
  return g;
}

TEST(GraspOrder, FreeFittingFirstThenCollidingThenNotFittingThenByScore) {
  DetectedObject o;
  o.grasps = {graded(true, false, 1.0), graded(false, true, 1.0), graded(true, true, 0.5),
              graded(true, true, 0.9)};
  order_grasps(o);
  EXPECT_EQ(o.grasp_order, (std::vector<int>{3, 2, 0, 1}));
}

TEST(GraspOrder, OfCollidingGraspsTheOneThatGetsFurtherComesFirst) {
  DetectedObject o;
  o.grasps = {graded(true, false, 1.0), graded(true, false, 1.0), graded(false, false, 1.0)};
  o.grasps[0].collision.travel = 0.0;   // hits at the pre-grasp
  o.grasps[1].collision.travel = 0.09;  // hits just before the grasp
  o.grasps[2].collision.travel = 0.10;  // does not fit: last whatever its travel
  order_grasps(o);
  EXPECT_EQ(o.grasp_order, (std::vector<int>{1, 0, 2}));
}

TEST(GraspOrder, EqualGraspsKeepTheStrategysOrder) {
  DetectedObject o;
  o.grasps = {graded(true, true, 1.0), graded(true, true, 1.0), graded(true, true, 1.0)};
  order_grasps(o);
  EXPECT_EQ(o.grasp_order, (std::vector<int>{0, 1, 2}));
}

// The scene as the check sees it: a point of a segmenter's cluster that no object holds (the
// outlier removal dropped it) is noise, left out; a point of no cluster is an unsegmented
// obstacle; points within min_height of the plane are the plane's.
TEST(CollisionScene, ClusterPointsNoObjectHoldsAreLeftOutOthersStayUnsegmented) {
  PointCloud cloud;
  cloud.points = {{0.0f, 0.0f, 0.05f},
                  {0.01f, 0.0f, 0.05f},
                  {0.0f, 0.02f, 0.07f},
                  {0.2f, 0.0f, 0.05f},
                  {0.3f, 0.0f, 0.005f}};
  cloud.width = 5;
  Detection d;  // camera frame = base frame, the plane z = 0
  d.support_plane.found = true;
  d.support_plane.normal = Eigen::Vector3d::UnitZ();
  DetectedObject o;
  o.id = 0;
  o.indices = {0, 1};
  d.objects.push_back(o);
  const std::vector<std::vector<int>> clusters{{0, 1, 2}};
  CollisionScene with;
  collision_scene(cloud, d, 0.008, with, &clusters);
  EXPECT_EQ(with.owner, (std::vector<int>{0, 0, -1}));  // points 0, 1 and 3
  ASSERT_EQ(with.points.size(), 3u);
  EXPECT_NEAR(with.points[2].x(), 0.2, 1e-6);
  CollisionScene without;
  collision_scene(cloud, d, 0.008, without);
  EXPECT_EQ(without.owner, (std::vector<int>{0, 0, -1, -1}));  // point 2 unsegmented too
}

// The detector on a rendered scene: a can beside a box.
const char* const kScene = R"(seed: 3
objects:
  - {type: cylinder, radius: 0.033, height: 0.115, position: [0.0, 0.0]}
  - {type: box, size: [0.06, 0.16, 0.20], position: [0.09, 0.0]}
)";

Detection detect_with(const std::string& yaml) {
  PluginRegistry registry;
  const DeploymentConfig c = load_config_string(yaml, "deploy.yaml", registry);
  const Detector detector(c, registry);
  return detector.detect(render_scene_string(kScene, "collision_scene").cloud);
}

TEST(DetectorCollision, EveryGraspIsCheckedAndOrdered) {
  const Detection d = detect_with("robot: mico\n");
  ASSERT_EQ(d.objects.size(), 2u);
  int colliding = 0;
  for (const DetectedObject& o : d.objects) {
    std::vector<int> order = o.grasp_order;
    std::sort(order.begin(), order.end());
    ASSERT_EQ(order.size(), o.grasps.size());
    for (std::size_t i = 0; i < order.size(); ++i) EXPECT_EQ(order[i], static_cast<int>(i));
    for (const Grasp& g : o.grasps) {
      EXPECT_TRUE(g.collision.checked);
      colliding += g.collision.free ? 0 : 1;
    }
    // The first in order is free whenever any fitting grasp is.
    bool any = false;
    for (const Grasp& g : o.grasps) any = any || (g.collision.free && g.fits_gripper);
    if (any) {
      const Grasp& first = o.grasps[static_cast<std::size_t>(o.grasp_order[0])];
      EXPECT_TRUE(first.collision.free && first.fits_gripper);
    }
  }
  // The can's grasps close along X with the MICO's 13.6 cm opening: the box 2.7 cm beside
  // the can stands in a finger's way.
  EXPECT_GT(colliding, 0);
}

// The can's grasps close along X with the MICO's 13.6 cm opening, into the box beside it: each
// stays colliding, and with the box (not only with noise or the plane).
TEST(DetectorCollision, GraspsIntoTheNeighbourStayCollidingWithIt) {
  const Detection d = detect_with("robot: mico\n");
  ASSERT_EQ(d.objects.size(), 2u);
  const bool can_first = d.objects[0].centroid.x() < d.objects[1].centroid.x();
  const DetectedObject& can = d.objects[can_first ? 0 : 1];
  const DetectedObject& box = d.objects[can_first ? 1 : 0];
  ASSERT_FALSE(can.grasps.empty());
  for (const Grasp& g : can.grasps) {
    EXPECT_FALSE(g.collision.free) << g.label;
    EXPECT_EQ(g.collision.objects, std::vector<int>{box.id}) << g.label;
  }
}

// A 7 cm ball alone on the table (docs/cli.md's example scene): the ball's own noisy edge points,
// which the outlier removal drops from its cluster, are not obstacles, and the side grasp rises
// until the MICO's 8 cm palm clears the table (docs/primitives.md): both grasps are free.
TEST(DetectorCollision, ALoneBallsGraspsAreFree) {
  const char* const ball = R"(seed: 2
sensor: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, noise: kinect}
table: {size: [1.0, 0.8], center: [0, 0]}
objects:
  - {type: sphere, radius: 0.035, position: [0.0, 0.0]}
)";
  PluginRegistry registry;
  const Detector detector(load_config_string("robot: mico\n", "deploy.yaml", registry), registry);
  const Detection d = detector.detect(render_scene_string(ball, "ball").cloud);
  ASSERT_EQ(d.objects.size(), 1u);
  ASSERT_EQ(d.objects[0].grasps.size(), 2u);
  for (const Grasp& g : d.objects[0].grasps) {
    EXPECT_FALSE(g.collision.unsegmented) << g.label;
    EXPECT_FALSE(g.collision.own_object) << g.label;
    EXPECT_TRUE(g.collision.objects.empty()) << g.label;
    EXPECT_TRUE(g.collision.free) << g.label;
  }
}

TEST(DetectorCollision, DropLeavesOnlyFreeGraspsAndDisabledChecksNone) {
  const Detection keep = detect_with("robot: mico\n");
  const Detection drop = detect_with("robot: mico\ncollision: {action: drop}\n");
  const Detection off = detect_with("robot: mico\ncollision: {enabled: false}\n");
  ASSERT_EQ(keep.objects.size(), drop.objects.size());
  for (std::size_t k = 0; k < keep.objects.size(); ++k) {
    int free = 0;
    for (const Grasp& g : keep.objects[k].grasps) free += g.collision.free ? 1 : 0;
    EXPECT_EQ(static_cast<int>(drop.objects[k].grasps.size()), free);
    for (const Grasp& g : drop.objects[k].grasps) EXPECT_TRUE(g.collision.free);
    for (const Grasp& g : off.objects[k].grasps) EXPECT_FALSE(g.collision.checked);
    EXPECT_EQ(off.objects[k].grasps.size(), keep.objects[k].grasps.size());
  }
}

// The output (schema 1.2) carries each grasp's collision and each object's order; the reader
// takes them back, and reads a 1.1 file (neither) with the grasps in the file's order.
TEST(DetectionOutput, CollisionAndOrderRoundTripAndOldFilesStillRead) {
  const Detection d = detect_with("robot: mico\n");
  const nlohmann::json j = detection_to_json(d, false);
  EXPECT_EQ(j.at("schema_version"), kDetectionSchemaVersion);
  const Detection back = detection_from_json(j, "mem");
  ASSERT_EQ(back.objects.size(), d.objects.size());
  for (std::size_t k = 0; k < d.objects.size(); ++k) {
    EXPECT_EQ(back.objects[k].grasp_order, d.objects[k].grasp_order);
    for (std::size_t g = 0; g < d.objects[k].grasps.size(); ++g) {
      const GraspCollision& a = d.objects[k].grasps[g].collision;
      const GraspCollision& b = back.objects[k].grasps[g].collision;
      EXPECT_TRUE(b.checked);
      EXPECT_EQ(b.free, a.free);
      EXPECT_EQ(b.support_plane, a.support_plane);
      EXPECT_EQ(b.own_object, a.own_object);
      EXPECT_EQ(b.objects, a.objects);
      EXPECT_EQ(b.unsegmented, a.unsegmented);
      EXPECT_DOUBLE_EQ(b.travel, a.travel);
    }
  }
  nlohmann::json old = j;  // as a 1.1 file: no collision, no order
  old["schema_version"] = "1.1";
  for (nlohmann::json& o : old["objects"]) {
    o.erase("grasp_order");
    for (nlohmann::json& g : o["grasps"]) g.erase("collision");
  }
  const Detection v1 = detection_from_json(old, "old.json");
  for (const DetectedObject& o : v1.objects) {
    for (std::size_t g = 0; g < o.grasps.size(); ++g) {
      EXPECT_EQ(o.grasp_order[g], static_cast<int>(g));
      EXPECT_FALSE(o.grasps[g].collision.checked);
    }
  }
  nlohmann::json bad = j;
  bad["objects"][0]["grasp_order"] = {0, 0};
  EXPECT_THROW((void)detection_from_json(bad, "bad.json"), InputError);
  bad["schema_version"] = "2.0";
  EXPECT_THROW((void)detection_from_json(bad, "bad.json"), InputError);
}

}  // namespace
}  // namespace primgrasp::internal
