// plugins/common/support_clearance.h: grasps raised along +Z until the hand clears the table,
// within the limit the strategy gives (docs/primitives.md, "Clear of the table").
#include <cmath>

#include <gtest/gtest.h>

#include "common/support_clearance.h"
#include "parallel_gripper.h"

namespace primgrasp::plugin_support {
namespace {

// With parallel_gripper's defaults the tool origin is at g_p and the fingers, 4.5 cm long, reach
// 4.5 cm past it along the approach; the fingers are 2 cm wide.
GraspRequest from_above(double z) {
  GraspRequest q;
  q.kind = GraspKind::kTop;
  q.g_p = Eigen::Vector3d(0.1, 0.0, z);
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  q.object_width = 0.05;
  return q;
}

GraspRequest from_the_side(double z) {
  GraspRequest q = from_above(z);
  q.kind = GraspKind::kSide;
  q.approach = -Eigen::Vector3d::UnitY();
  return q;
}

TEST(SupportClearance, AGraspFromAboveOfAFlatObjectStopsItsTipsAboveTheTable) {
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const HandVolume hand = robot->hand_volume();
  const GraspRequest q = from_above(0.03);  // a 3 cm flat box's top face
  const double tips = hand_bottom(hand, robot->make_grasp(q).pose);
  ASSERT_LT(tips, 0.0);  // as Table IV gives it, the fingertips are below the table
  const Grasp g = clear_of_support(*robot, q, 0.0, top_raise_limit(*robot, q));
  EXPECT_NEAR(hand_bottom(hand, g.pose), kSupportClearance, 1e-9);
  EXPECT_NEAR(g.g_p.z() - q.g_p.z(), kSupportClearance - tips, 1e-9);
  EXPECT_NEAR(g.g_p.x(), q.g_p.x(), 1e-12);
  // The pre-grasp moves with it, its distance kept.
  EXPECT_NEAR(g.pre_grasp(2, 3) - g.pose(2, 3), 0.10, 1e-9);
}

TEST(SupportClearance, AnObjectTooFlatToHoldAboveTheClearanceKeepsItsGrasp) {
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const GraspRequest q = from_above(0.015);  // 1.5 cm: tips 1.2 cm up would hold 3 mm of it
  const Grasp g = clear_of_support(*robot, q, 0.0, top_raise_limit(*robot, q));
  EXPECT_NEAR(g.g_p.z(), q.g_p.z(), 1e-12);
  EXPECT_LT(hand_bottom(robot->hand_volume(), g.pose), 0.0);
}

TEST(SupportClearance, ASideGraspRisesWithinItsLimitAndAHandAlreadyClearStays) {
  const auto robot = make_parallel_gripper({{"palm_height", 0.08}});
  const HandVolume hand = robot->hand_volume();
  const GraspRequest low = from_the_side(0.035);  // a 7 cm ball's equator: palm to 0.035 - 0.04
  const Grasp raised = clear_of_support(*robot, low, 0.0, 0.02);
  EXPECT_NEAR(raised.g_p.z(), 0.04 + kSupportClearance, 1e-9);
  EXPECT_NEAR(hand_bottom(hand, raised.pose), kSupportClearance, 1e-9);
  // The same needs 1.7 cm: with a 1 cm limit it stays where it was.
  EXPECT_NEAR(clear_of_support(*robot, low, 0.0, 0.01).g_p.z(), 0.035, 1e-12);
  // On a table 5 cm lower nothing is in the way.
  EXPECT_NEAR(clear_of_support(*robot, low, -0.05, 0.02).g_p.z(), 0.035, 1e-12);
  // The limit for a side grasp: the fingers' upper edge (1 cm above g'_p) at the top.
  EXPECT_NEAR(side_raise_limit(*robot, low, 0.07), 0.07 - 0.035 - 0.01, 1e-9);
}

TEST(SupportClearance, TheSupportIsTheTableUnderAClusterStandingOnIt) {
  Cluster on_table;
  on_table.points = {{0, 0, -0.001}, {0, 0, 0.06}};
  EXPECT_EQ(support_height(on_table), 0.0);
  Cluster below;  // a frame whose z = 0 is no table (the camera's axes): no known support
  below.points = {{0, 0, -0.70}, {0, 0, -0.62}};
  EXPECT_TRUE(std::isnan(support_height(below)));
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const GraspRequest q = from_above(0.03);
  EXPECT_NEAR(clear_of_support(*robot, q, support_height(below), 1.0).g_p.z(), 0.03, 1e-12);
}

}  // namespace
}  // namespace primgrasp::plugin_support
