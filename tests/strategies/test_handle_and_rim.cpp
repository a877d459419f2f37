// The strategies beyond the paper on synthetic clusters of their true shapes, fitted by the
// cylinder plugin: cylinder_handle closes across a mug's handle from the handle's side with its
// fingertips off the body, and makes nothing without a handle; cylinder_rim pinches the near
// wall of an open cup from above, and makes nothing on a closed can or a cup whose inside is
// not seen. Both pass the conformance kit's strategy checks on these shapes.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cylinder.h"
#include "cylinder_handle.h"
#include "cylinder_rim.h"
#include "parallel_gripper.h"
#include "primgrasp/testing/conformance.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

using testing::HandleSpec;
using testing::SampleOptions;

constexpr double kDeg = M_PI / 180.0;
// Mug: Ø8 cm, 9.5 cm high, its handle 3 cm out with a 6 mm tube (docs/synth.md's mug).
constexpr double kRadius = 0.04, kHeight = 0.095, kReach = 0.03, kTube = 0.006;
// Noise of the samples: 1 mm along the line of sight (a Kinect at ~0.8 m, after smoothing).
constexpr double kNoise = 0.001;

HandleSpec handle_towards(double yaw_deg, double reach = kReach, double tube = kTube) {
  HandleSpec h;
  h.enabled = true;
  h.direction = testing::yaw_rotation(yaw_deg * kDeg) * Eigen::Vector3d::UnitX();
  h.reach = reach;
  h.tube = tube;
  return h;
}

SampleOptions noisy(std::uint64_t seed = 3) {
  SampleOptions o;
  o.noise = kNoise;
  o.seed = seed;
  return o;
}

const Eigen::Vector3d kMugCentre(0.0, 0.0, kHeight / 2);

struct Fixture : ::testing::Test {
  std::unique_ptr<Primitive> cylinder = make_cylinder(nlohmann::json::object());
  std::unique_ptr<RobotAdapter> robot = make_parallel_gripper(nlohmann::json::object());
  std::unique_ptr<GraspStrategy> handle = make_cylinder_handle(nlohmann::json::object());
  std::unique_ptr<GraspStrategy> rim = make_cylinder_rim(nlohmann::json::object());

  PrimitiveModel fit(const Cluster& c) const {
    const FitResult r = cylinder->fit(c, FitContext{});
    EXPECT_TRUE(r.status.ok()) << r.status.message;
    return r.model;
  }
  // The kit's rules for a strategy's output on `c` (labels, missing groups, each grasp).
  void expect_conformant(const GraspStrategy& s, const Cluster& c, const GraspSet& set) const {
    EXPECT_TRUE(testing::check_missing_grasps(set.grasps, set.missing).passed())
        << testing::check_missing_grasps(set.grasps, set.missing).message();
    for (const Grasp& g : set.grasps) {
      const testing::CheckResult r = testing::check_grasp(g, *robot, testing::Tolerances{});
      EXPECT_TRUE(r.passed()) << r.message();
    }
    const testing::CheckResult labels =
        testing::check_strategy_labels(*cylinder, s, *robot, {c}, 7);
    EXPECT_TRUE(labels.passed()) << labels.message();
    const testing::CheckResult invalid =
        testing::check_strategy_invalid_models(*cylinder, s, *robot, c, 7);
    EXPECT_TRUE(invalid.passed()) << invalid.message();
  }
};

const MissingGrasp* find_missing(const GraspSet& set, const std::string& label) {
  for (const MissingGrasp& m : set.missing) {
    if (m.label == label) return &m;
  }
  return nullptr;
}

// ---- cylinder_handle
// -----------------------------------------------------------------------------

// The handle's tube at mid height, where its outside is vertical: the line the fingers close on.
Eigen::Vector3d tube_centre(const Eigen::Vector3d& d) {
  return kMugCentre + (kRadius + kReach - kTube) * d;
}

TEST_F(Fixture, AHandleGraspClosesAcrossTheHandleFromItsSide) {
  // Handle to the right, toward the sensor's side at 45 deg and straight at the sensor (+Y).
  for (double yaw : {0.0, 45.0, 90.0, 135.0}) {
    SCOPED_TRACE("handle yaw " + std::to_string(yaw));
    const Cluster c = testing::sample_cylinder(kMugCentre, Eigen::Vector3d::UnitZ(), kRadius,
                                               kHeight, noisy(), handle_towards(yaw));
    const PrimitiveModel model = fit(c);
    ASSERT_GT(model.scalar("protrusion"), 0.5);
    const GraspSet set = handle->generate(model, c, *robot);
    ASSERT_EQ(set.grasps.size(), 1u);
    EXPECT_TRUE(set.missing.empty());
    const Grasp& g = set.grasps[0];
    const Eigen::Vector3d d = testing::yaw_rotation(yaw * kDeg) * Eigen::Vector3d::UnitX();
    const Eigen::Matrix3d rot = g.pose.topLeftCorner<3, 3>();
    const Eigen::Vector3d approach = rot.col(2), closing = rot.col(1);  // parallel_gripper's +z, +y
    EXPECT_EQ(g.label, "handle");
    EXPECT_EQ(g.kind, GraspKind::kSide);
    // Toward the axis from the handle's side and closing across the handle's plane, within 5
    // deg (the protrusion direction is the mean of a noisy half torus).
    EXPECT_LT(approach.dot(-d), 1.0 + 1e-9);
    EXPECT_GT(approach.dot(-d), std::cos(5 * kDeg));
    EXPECT_GT(std::abs(closing.dot(d.cross(Eigen::Vector3d::UnitZ()))), std::cos(5 * kDeg));
    // Across the tube (12 mm; a view may show only its near half): fits the 85 mm gripper.
    EXPECT_TRUE(g.fits_gripper);
    EXPECT_GT(g.object_width, 0.004);
    EXPECT_LT(g.object_width, 2 * kTube + 0.004);
    // The tube lies between the fingers: within half the opening across, inside the pads' span
    // along the approach (tips 4.5 cm past g_p), within the finger's 2 cm band in height.
    const Eigen::Vector3d q = tube_centre(d) - g.g_p;
    EXPECT_LT(std::abs(q.dot(closing)), 0.01);
    EXPECT_GT(q.dot(approach), 0.0);
    EXPECT_LT(q.dot(approach), 0.045);
    EXPECT_LT(std::abs(q.z()), 0.01);
    // The fingertips stop short of the body: 5 mm (body_clearance) less 2 mm of noise.
    const double tips = (g.g_p + 0.045 * approach - kMugCentre).dot(d);
    EXPECT_GT(tips, kRadius + 0.003);
    expect_conformant(*handle, c, set);
  }
}

TEST_F(Fixture, AHandleUpOnALateralMugIsGraspedFromAbove) {
  const Eigen::Vector3d centre(0.0, 0.0, kRadius);
  HandleSpec up = handle_towards(0.0);
  up.direction = Eigen::Vector3d::UnitZ();
  const Cluster c =
      testing::sample_cylinder(centre, Eigen::Vector3d::UnitX(), kRadius, kHeight, noisy(), up);
  const PrimitiveModel model = fit(c);
  ASSERT_GT(model.scalar("protrusion"), 0.5);
  const GraspSet set = handle->generate(model, c, *robot);
  ASSERT_EQ(set.grasps.size(), 1u);
  EXPECT_EQ(set.grasps[0].kind, GraspKind::kTop);
  const Eigen::Vector3d approach = set.grasps[0].pose.topLeftCorner<3, 3>().col(2);
  EXPECT_GT(approach.dot(-Eigen::Vector3d::UnitZ()), std::cos(5 * kDeg));
  expect_conformant(*handle, c, set);
}

TEST_F(Fixture, NoHandleGraspWithoutAHandle) {
  const Cluster c =
      testing::sample_cylinder(kMugCentre, Eigen::Vector3d::UnitZ(), kRadius, kHeight, noisy());
  const GraspSet set = handle->generate(fit(c), c, *robot);
  EXPECT_TRUE(set.grasps.empty());
  const MissingGrasp* m = find_missing(set, "handle");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->reason, MissingGraspReason::kFaceNotFound);
  expect_conformant(*handle, c, set);
}

TEST_F(Fixture, AHandleTooCloseToTheBodyIsMissingWithTheFigures) {
  // 14 mm out with a 5 mm tube: 4 mm between tube and body, less than the fingertips need
  // (5 mm clearance, then 8 mm of handle to hold).
  const Cluster c = testing::sample_cylinder(kMugCentre, Eigen::Vector3d::UnitZ(), kRadius, kHeight,
                                             noisy(), handle_towards(45.0, 0.011, 0.004));
  const PrimitiveModel model = fit(c);
  ASSERT_GT(model.scalar("protrusion"), 0.5);
  const GraspSet set = handle->generate(model, c, *robot);
  EXPECT_TRUE(set.grasps.empty());
  const MissingGrasp* m = find_missing(set, "handle");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->reason, MissingGraspReason::kOther);
  EXPECT_NE(m->message.find("min_grip_depth"), std::string::npos) << m->message;
}

// ---- cylinder_rim
// --------------------------------------------------------------------------------

// An open cup (Ø8 cm, 9.5 cm high, 4 mm wall), from the paper's view unless given.
Cluster cup(const SampleOptions& o = noisy(), const HandleSpec& handle = {}) {
  return testing::sample_container(kMugCentre, Eigen::Vector3d::UnitZ(), kRadius, kHeight, 0.004,
                                   kHeight - 0.004, o, handle);
}

TEST_F(Fixture, ARimPinchClosesAcrossTheNearWallFromAbove) {
  for (const bool with_handle : {false, true}) {
    SCOPED_TRACE(with_handle ? "mug" : "cup");
    const Cluster c = cup(noisy(), with_handle ? handle_towards(0.0) : HandleSpec{});
    const PrimitiveModel model = fit(c);
    const OpeningView view = view_of_opening(model, c, CylinderRimOptions{});
    EXPECT_GT(view.wall_arc_deg, 300.0);
    EXPECT_EQ(view.lid_points, 0);
    const GraspSet set = rim->generate(model, c, *robot);
    ASSERT_EQ(set.grasps.size(), 1u);
    const Grasp& g = set.grasps[0];
    EXPECT_EQ(g.label, "rim");
    EXPECT_EQ(g.kind, GraspKind::kPinch);
    const Eigen::Matrix3d rot = g.pose.topLeftCorner<3, 3>();
    EXPECT_GT(rot.col(2).dot(-Eigen::Vector3d::UnitZ()), std::cos(3 * kDeg));  // from above
    EXPECT_GT(std::abs(rot.col(1).dot(Eigen::Vector3d::UnitY())), std::cos(3 * kDeg));
    // On the near wall's middle (radius 38 mm) at the rim (9.5 cm), within the fit's 3 mm.
    const Eigen::Vector3d q = g.g_p - kMugCentre;
    EXPECT_NEAR(q.y(), kRadius - 0.002, 0.003);
    EXPECT_NEAR(q.x(), 0.0, 0.003);
    EXPECT_NEAR(g.g_p.z(), kHeight, 0.003);
    EXPECT_TRUE(g.fits_gripper);
    // The fingertips (4.5 cm down) stay above the inside bottom (4 mm).
    EXPECT_GT(g.g_p.z() - 0.045, 0.004);
    expect_conformant(*rim, c, set);
  }
}

TEST_F(Fixture, ARimPinchKeepsAQuarterTurnFromAHandleOnTheSensorsSide) {
  for (double yaw : {60.0, 90.0, 120.0}) {
    SCOPED_TRACE("handle yaw " + std::to_string(yaw));
    const Cluster c = cup(noisy(), handle_towards(yaw));
    const PrimitiveModel model = fit(c);
    ASSERT_GT(model.scalar("protrusion"), 0.5);
    const GraspSet set = rim->generate(model, c, *robot);
    ASSERT_EQ(set.grasps.size(), 1u);
    const Grasp& g = set.grasps[0];
    const Eigen::Vector3d d = testing::yaw_rotation(yaw * kDeg) * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d side =
        (g.g_p - kMugCentre - (g.g_p - kMugCentre).z() * Eigen::Vector3d::UnitZ()).normalized();
    // 90 deg from the handle (its direction is fitted within 5 deg), on the sensor's half.
    EXPECT_LT(std::abs(side.dot(d)), std::sin(5 * kDeg));
    EXPECT_GE(side.y(), 0.0);
    EXPECT_NEAR((g.g_p - kMugCentre).head<2>().norm(), kRadius - 0.002, 0.003);
  }
}

TEST_F(Fixture, NoRimPinchOnAClosedCan) {
  const Cluster c =
      testing::sample_cylinder(kMugCentre, Eigen::Vector3d::UnitZ(), kRadius, kHeight, noisy());
  const PrimitiveModel model = fit(c);
  EXPECT_LE(view_of_opening(model, c, CylinderRimOptions{}).wall_arc_deg, 200.0);
  const GraspSet set = rim->generate(model, c, *robot);
  EXPECT_TRUE(set.grasps.empty());
  const MissingGrasp* m = find_missing(set, "rim");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->reason, MissingGraspReason::kFaceNotFound);
  EXPECT_NE(m->message.find("lid"), std::string::npos) << m->message;
  expect_conformant(*rim, c, set);
}

TEST_F(Fixture, NoRimPinchWhenTheInsideIsNotSeen) {
  // The sensor level with the rim: the top and the inside are out of view.
  SampleOptions o = noisy();
  o.view = {0.0, 0.8, kHeight};
  const Cluster c = cup(o);
  const GraspSet set = rim->generate(fit(c), c, *robot);
  EXPECT_TRUE(set.grasps.empty());
  const MissingGrasp* m = find_missing(set, "rim");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->reason, MissingGraspReason::kFaceNotFound);
}

TEST_F(Fixture, NoRimPinchOnALateralCup) {
  const Cluster c = testing::sample_container({0.0, 0.0, kRadius}, Eigen::Vector3d::UnitX(),
                                              kRadius, kHeight, 0.004, kHeight - 0.004, noisy());
  const GraspSet set = rim->generate(fit(c), c, *robot);
  EXPECT_TRUE(set.grasps.empty());
  ASSERT_NE(find_missing(set, "rim"), nullptr);
}

TEST_F(Fixture, TheirConfigsAreSchemadWithDefaults) {
  for (const char* schema : {cylinder_handle_schema(), cylinder_rim_schema()}) {
    const testing::CheckResult r = testing::check_schema(schema, PluginKind::kGraspStrategy);
    EXPECT_TRUE(r.passed()) << r.message();
  }
  // What the registry's load refuses (exit 2): a value out of its range, an unknown key.
  EXPECT_THROW(testing::plugin_config(cylinder_rim_schema(), {{"wall", -0.001}}),
               std::invalid_argument);
  EXPECT_THROW(testing::plugin_config(cylinder_rim_schema(), {{"min_wall_arc_deg", 90}}),
               std::invalid_argument);
  EXPECT_THROW(testing::plugin_config(cylinder_handle_schema(), {{"reach", 0.01}}),
               std::invalid_argument);
  // The defaults are the options' defaults.
  const nlohmann::json rim_defaults = testing::plugin_config(cylinder_rim_schema(), {});
  EXPECT_EQ(rim_defaults.at("wall").get<double>(), CylinderRimOptions{}.wall);
  EXPECT_EQ(rim_defaults.at("min_wall_arc_deg").get<double>(),
            CylinderRimOptions{}.min_wall_arc_deg);
  const nlohmann::json handle_defaults = testing::plugin_config(cylinder_handle_schema(), {});
  EXPECT_EQ(handle_defaults.at("body_clearance").get<double>(),
            CylinderHandleOptions{}.body_clearance);
  EXPECT_EQ(handle_defaults.at("min_grip_depth").get<double>(),
            CylinderHandleOptions{}.min_grip_depth);
}

}  // namespace
}  // namespace primgrasp
