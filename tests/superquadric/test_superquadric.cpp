// Superquadric primitive: the fit on one-sided views of known solids (box-, cylinder- and
// ellipsoid-like, thin and wide), degenerate clusters, config rules; its superquadric_axes
// grasps fit the gripper and are ranked by the points at the fingers.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "common/superquadric_geometry.h"
#include "parallel_gripper.h"
#include "primgrasp/error.h"
#include "primgrasp/testing/shapes.h"
#include "superquadric.h"
#include "superquadric_axes.h"

namespace primgrasp {
namespace {

namespace shapes = testing::shapes;
using plugin_support::SuperquadricShape;

// The seeds of the noise differ from the ones the defaults were chosen on (seed 1).
shapes::Sampling view(double noise, std::uint64_t seed) {
  shapes::Sampling o;
  o.noise = noise;
  o.seed = seed;
  return o;
}

SuperquadricShape fit_shape(const Cluster& c) {
  const FitResult r = make_superquadric(nlohmann::json::object())->fit(c, {});
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  SuperquadricShape s;
  EXPECT_TRUE(plugin_support::superquadric_from_model(r.model, s));
  return s;
}

Eigen::Vector3d sorted(Eigen::Vector3d v) {
  std::sort(v.data(), v.data() + 3);
  return v;
}

// Semi-axes within 3 mm + 15 % of the true one: the points pin the visible sides to the noise
// (<= 1 mm), the hidden depth of a one-sided view is pinned only by the size prior, which pulls
// a curved back in by up to 6 mm on a 4 cm sphere (docs/primitives.md, "Superquadric").
void expect_sizes(const SuperquadricShape& s, const Eigen::Vector3d& truth) {
  const Eigen::Vector3d a = sorted(s.semi_axes), t = sorted(truth);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], t[i], 0.003 + 0.15 * t[i]) << "semi-axis " << i;
}

// Centre within 8 mm: the same hidden-depth bias moves it toward the sensor.
constexpr double kCentreTol = 0.008;

class NoiseLevels : public ::testing::TestWithParam<double> {};

TEST_P(NoiseLevels, EllipsoidIsRoundAndSized) {
  const Eigen::Vector3d c(0.05, -0.02, 0.035), semi(0.055, 0.04, 0.035);
  const SuperquadricShape s =
      fit_shape(shapes::ellipsoid(c, shapes::yaw_rotation(0.4), semi, view(GetParam(), 11)));
  expect_sizes(s, semi);
  EXPECT_NEAR(s.e1, 1.0, 0.2);
  EXPECT_NEAR(s.e2, 1.0, 0.2);
  EXPECT_LT((s.center - c).norm(), kCentreTol);
}

TEST_P(NoiseLevels, BoxIsSquareAndSized) {
  const Eigen::Vector3d c(0.0, 0.03, 0.09), size(0.07, 0.1, 0.18);
  const SuperquadricShape s =
      fit_shape(shapes::box(c, shapes::yaw_rotation(-0.35), size, view(GetParam(), 12)));
  expect_sizes(s, 0.5 * size);
  EXPECT_LT(s.e1, 0.3);
  EXPECT_LT(s.e2, 0.3);
  EXPECT_LT((s.center - c).norm(), kCentreTol);
}

// Upright and lying: flat ends (e1 small) and a round section (e2 ~ 1) about the superquadric's
// z, which lies along the cylinder's axis (within 10 deg).
TEST_P(NoiseLevels, CylinderHasFlatEndsAndRoundSection) {
  struct Case {
    Eigen::Vector3d centre, axis;
    double r, h;
  };
  for (const Case& k : {Case{{0.0, 0.0, 0.065}, {0, 0, 1}, 0.033, 0.13},
                        Case{{0.02, 0.0, 0.032}, {1, -0.4, 0}, 0.032, 0.16}}) {
    const SuperquadricShape s =
        fit_shape(shapes::cylinder(k.centre, k.axis, k.r, k.h, view(GetParam(), 13)));
    expect_sizes(s, {k.r, k.r, 0.5 * k.h});
    EXPECT_LT(s.e1, 0.3);
    EXPECT_NEAR(s.e2, 1.0, 0.3);
    EXPECT_GT(std::abs(s.rotation.col(2).dot(k.axis.normalized())), std::cos(10.0 * M_PI / 180));
    EXPECT_LT((s.center - k.centre).norm(), kCentreTol);
  }
}

INSTANTIATE_TEST_SUITE_P(Superquadric, NoiseLevels, ::testing::Values(0.0, 0.001));

// A wide flat tin (43 mm radius, 33 mm high) and a wide flat box: the short axis is found.
TEST(SuperquadricFit, WideObjects) {
  const SuperquadricShape tin =
      fit_shape(shapes::cylinder({0, 0, 0.0165}, {0, 0, 1}, 0.043, 0.033, view(0.0005, 14)));
  expect_sizes(tin, {0.043, 0.043, 0.0165});
  const SuperquadricShape flat = fit_shape(
      shapes::box({0, 0, 0.02}, shapes::yaw_rotation(0.2), {0.16, 0.1, 0.04}, view(0.0005, 15)));
  expect_sizes(flat, {0.08, 0.05, 0.02});
}

// A marker (10 mm radius, 14 cm long) lying on the table: length and the visible width hold; the
// unseen depth behind it is pinned only by the prior and comes out larger (up to 21 mm at
// 0.5 mm noise on the development seed), which still fits a gripper.
TEST(SuperquadricFit, ThinObject) {
  const SuperquadricShape s =
      fit_shape(shapes::cylinder({0, 0, 0.01}, {1, 0, 0}, 0.01, 0.14, view(0.0005, 16)));
  const Eigen::Vector3d a = sorted(s.semi_axes);
  EXPECT_NEAR(a[2], 0.07, 0.01);
  EXPECT_NEAR(a[0], 0.01, 0.004);
  EXPECT_LT(a[1], 0.03);
}

TEST(SuperquadricFit, DegenerateClustersFailWithAReason) {
  const auto sq = make_superquadric(nlohmann::json::object());
  struct Case {
    const char* name;
    Cluster cluster;
    Status::Code code;
  };
  Cluster few = shapes::sphere({0, 0, 0.04}, 0.04);
  few.points.resize(12);
  const Case cases[] = {
      {"empty", shapes::empty_cluster(), Status::Code::kDegenerate},
      {"12 points", few, Status::Code::kDegenerate},
      {"line", shapes::collinear(), Status::Code::kDegenerate},
      {"plane", shapes::coplanar(), Status::Code::kDegenerate},
      {"nan", shapes::with_nan(shapes::sphere({0, 0, 0.04}, 0.04)), Status::Code::kInvalidInput},
      // 3 mm: every semi-axis would be bounded by 1.2 x 3 mm, below size_min (5 mm).
      {"tiny", shapes::sphere({0, 0, 0.003}, 0.003, view(0.0, 1)), Status::Code::kDegenerate},
  };
  for (const Case& c : cases) {
    const FitResult r = sq->fit(c.cluster, {});
    EXPECT_EQ(r.status.code, c.code) << c.name << ": " << r.status.message;
    EXPECT_FALSE(r.status.message.empty()) << c.name;
    EXPECT_TRUE(r.model.params.empty()) << c.name;
  }
}

TEST(SuperquadricConfig, RulesBetweenKeysAreRefused) {
  EXPECT_THROW(make_superquadric({{"size_min", 0.1}, {"size_max", 0.05}}), ConfigError);
  EXPECT_THROW(make_superquadric({{"exponent_min", 1.0}, {"exponent_max", 0.5}}), ConfigError);
  EXPECT_THROW(make_superquadric({{"view_direction", {0, 0, 0}}}), ConfigError);
  EXPECT_THROW(make_superquadric({{"band", {0.5, 0.2}}}), ConfigError);
  EXPECT_NO_THROW(make_superquadric({{"residual", "inside_outside"}}));
}

// The inside-outside residual of Solina and Bajcsy recovers a box too.
TEST(SuperquadricFit, InsideOutsideResidual) {
  const auto sq = make_superquadric({{"residual", "inside_outside"}});
  const Eigen::Vector3d size(0.07, 0.1, 0.18);
  const FitResult r =
      sq->fit(shapes::box({0, 0, 0.09}, shapes::yaw_rotation(0.3), size, view(0.0005, 17)), {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  SuperquadricShape s;
  ASSERT_TRUE(plugin_support::superquadric_from_model(r.model, s));
  expect_sizes(s, 0.5 * size);
}

// ---- superquadric_axes ------------------------------------------------------------------------

GraspSet grasps_of(const Cluster& c, const Cluster& support_points, const RobotAdapter& robot) {
  const FitResult r = make_superquadric(nlohmann::json::object())->fit(c, {});
  EXPECT_TRUE(r.status.ok()) << r.status.message;
  return make_superquadric_axes(nlohmann::json::object())->generate(r.model, support_points, robot);
}

// Every grasp closes on a width the gripper spans; axes wider than Omega are missing as such.
TEST(SuperquadricAxes, GraspsFitTheGripper) {
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const Cluster objects[] = {
      shapes::ellipsoid({0, 0, 0.03}, shapes::yaw_rotation(0.3), {0.05, 0.035, 0.03}),
      shapes::cylinder({0, 0, 0.06}, {0, 0, 1}, 0.035, 0.12),
      shapes::box({0, 0, 0.025}, shapes::yaw_rotation(0.2), {0.14, 0.06, 0.05}),
  };
  for (const Cluster& c : objects) {
    const GraspSet set = grasps_of(c, c, *robot);
    std::string why;
    for (const MissingGrasp& m : set.missing) why += m.label + ": " + m.message + "\n";
    ASSERT_FALSE(set.grasps.empty()) << why;
    for (const Grasp& g : set.grasps) {
      EXPECT_TRUE(g.fits_gripper) << g.label;
      EXPECT_LE(g.object_width, robot->max_opening()) << g.label;
      EXPECT_GE(g.object_width, robot->min_opening()) << g.label;
      EXPECT_GE(g.score, 0.0);
      EXPECT_LE(g.score, 1.0);
    }
    for (std::size_t i = 1; i < set.grasps.size(); ++i) {
      EXPECT_GE(set.grasps[i - 1].score, set.grasps[i].score);
    }
  }
  // A flat box 16 x 10 x 4 cm: both horizontal axes exceed Omega (85 mm), the 4 cm one is
  // vertical; no grasp, and every group says why: four too wide, two degenerate.
  const Cluster flat_box = shapes::box({0, 0, 0.02}, shapes::yaw_rotation(0.2), {0.16, 0.1, 0.04});
  const GraspSet flat = grasps_of(flat_box, flat_box, *robot);
  EXPECT_TRUE(flat.grasps.empty());
  int wide = 0, degenerate = 0;
  for (const MissingGrasp& m : flat.missing) {
    wide += m.reason == MissingGraspReason::kWiderThanGripper;
    degenerate += m.reason == MissingGraspReason::kDegenerateGeometry;
  }
  EXPECT_EQ(wide, 4);
  EXPECT_EQ(degenerate, 2);
}

// The score counts points at the fingers: the same model with the points taken away scores 0.
TEST(SuperquadricAxes, ScoreCountsPointsAtTheFingers) {
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const Cluster c = shapes::cylinder({0, 0, 0.06}, {0, 0, 1}, 0.035, 0.12);
  const GraspSet full = grasps_of(c, c, *robot);
  ASSERT_FALSE(full.grasps.empty());
  EXPECT_GT(full.grasps.front().score, 0.25);
  Cluster bare;
  bare.points = {{0.0, 0.0, 0.0}};  // the table point alone: none in a contact region
  const GraspSet none = grasps_of(c, bare, *robot);
  ASSERT_FALSE(none.grasps.empty());
  for (const Grasp& g : none.grasps) EXPECT_EQ(g.score, 0.0) << g.label;
}

}  // namespace
}  // namespace primgrasp
