// Sphere primitive: fit (RANSAC + bounded LM), Table II grasps, degenerate clusters, config.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "common/support_clearance.h"
#include "parallel_gripper.h"
#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "sphere_paper.h"
#include "jacobian_check.h"
#include "plugin_config_errors.h"
#include "sphere.h"
#include "sphere_residuals.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

using testing::SampleOptions;

// By the documented layout, which this also checks: center first, then radius.
Eigen::Vector3d center_of(const PrimitiveModel& m) {
  return {m.params.at(0).values.at(0), m.params.at(0).values.at(1), m.params.at(0).values.at(2)};
}
double radius_of(const PrimitiveModel& m) {
  return m.params.at(1).values.at(0);
}

// 3 mm: the brief's bound; 2.5D views of r >= 33 mm at <= 1 mm noise leave several hundred
// inliers, so the LM estimate is far better than that unless the fit is wrong.
constexpr double kTol = 0.003;

TEST(SphereFit, RecoversCentreAndRadiusOnViews) {
  const auto sphere = make_sphere(nlohmann::json::object());
  const Eigen::Vector3d offsets[] = {{0.0, 0.0, 0.0}, {0.2, -0.1, 0.0}, {-0.15, 0.3, 0.05}};
  double worst_c = 0.0, worst_r = 0.0;
  for (double r : {0.033, 0.036, 0.048}) {
    for (double noise : {0.0005, 0.001}) {
      for (const auto& off : offsets) {
        SampleOptions so;
        so.noise = noise;
        const Eigen::Vector3d c = off + Eigen::Vector3d(0, 0, r);
        const Cluster cl = testing::sample_sphere(c, r, so);
        const FitResult f = sphere->fit(cl, FitContext{});
        ASSERT_TRUE(f.status.ok()) << f.status.message;
        EXPECT_EQ(f.model.type, "sphere");
        ASSERT_EQ(f.model.params.size(), 2u);
        EXPECT_EQ(f.model.params[0].name, "center");
        EXPECT_EQ(f.model.params[1].name, "radius");
        EXPECT_LT((center_of(f.model) - c).norm(), kTol) << "r " << r << " noise " << noise;
        EXPECT_NEAR(radius_of(f.model), r, kTol) << "r " << r << " noise " << noise;
        // Inliers: Gaussian noise of sigma <= 1 mm lies within the 5 mm threshold.
        EXPECT_GT(f.model.inliers.size(), 0.95 * cl.points.size());
        EXPECT_LT(f.model.rmse, 2.0 * noise);  // rmse ~ noise
        worst_c = std::max(worst_c, (center_of(f.model) - c).norm());
        worst_r = std::max(worst_r, std::abs(radius_of(f.model) - r));
      }
    }
  }
  std::printf("worst centre error %.2f mm, worst radius error %.2f mm\n", worst_c * 1e3,
              worst_r * 1e3);
}

// The residuals of the LM refinement (sphere_residuals.h): analytic derivatives against central
// differences (they err by about 1e-8 at h = 1e-7), radius free and fixed; padding rows zero.
TEST(SphereResidualsTest, JacobianMatchesFiniteDifferences) {
  const std::vector<Eigen::Vector3d> points = {
      {0.04, 0.0, 0.01}, {-0.02, 0.03, 0.05}, {0.0, -0.05, 0.0}, {0.3, 0.2, -0.1}};
  const std::vector<int> indices = {0, 1, 2, 3};
  const std::vector<double> r = testing::expect_jacobian_matches_central_differences(
      sphere_detail::SphereResiduals<true>(points, indices, 5), {0.001, -0.002, 0.01, 0.04});
  ASSERT_EQ(r.size(), 5u);
  EXPECT_NEAR(r[0], Eigen::Vector3d(0.039, 0.002, 0.0).norm() - 0.04, 1e-12);
  EXPECT_EQ(r[4], 0.0);
  const std::vector<double> rf = testing::expect_jacobian_matches_central_differences(
      sphere_detail::SphereResiduals<false>(points, indices, 4, 0.04), {0.001, -0.002, 0.01});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rf[i], r[i]) << i;
}

TEST(SphereFit, DeterministicForSameSeed) {
  const auto sphere = make_sphere(nlohmann::json::object());
  SampleOptions so;
  so.noise = 0.001;
  const Cluster cl = testing::sample_sphere({0.1, 0.0, 0.04}, 0.04, so);
  const FitResult a = sphere->fit(cl, FitContext{7});
  const FitResult b = sphere->fit(cl, FitContext{7});
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  EXPECT_EQ(center_of(a.model), center_of(b.model));
  EXPECT_EQ(radius_of(a.model), radius_of(b.model));
  EXPECT_EQ(a.model.inliers, b.model.inliers);
}

TEST(SphereFit, RadiusStaysWithinConfiguredBounds) {
  // A sphere larger than radius_max: the free LM's radius leaves [radius_min, radius_max], so the
  // refinement is the centre's solve with the radius fixed at the bound, exactly; not clamped
  // afterwards: the centre is the best one for that radius, so it explains more points.
  for (const double radius_max : {0.035, 0.04}) {
    const auto sphere = make_sphere({{"radius_max", radius_max}, {"min_inlier_ratio", 0.01}});
    const Cluster cl = testing::sample_sphere({0, 0, 0.045}, 0.045, SampleOptions{});
    const FitResult f = sphere->fit(cl, FitContext{});
    ASSERT_TRUE(f.status.ok()) << f.status.message;
    EXPECT_EQ(radius_of(f.model), radius_max);
    // Clamping the free solution instead (the true centre, radius_max) explains fewer points.
    std::size_t clamped = 0;
    for (const Eigen::Vector3d& p : cl.points) {
      if (std::abs((p - Eigen::Vector3d(0, 0, 0.045)).norm() - radius_max) <= 0.005) ++clamped;
    }
    std::printf(
        "radius_max %.3f: centre %.1f mm from the true one, %zu of %zu points inliers, "
        "%zu with the radius clamped afterwards\n",
        radius_max, 1e3 * (center_of(f.model) - Eigen::Vector3d(0, 0, 0.045)).norm(),
        f.model.inliers.size(), cl.points.size(), clamped);
    EXPECT_GT(f.model.inliers.size(), clamped);
  }
}

void expect_not_ok(const Cluster& cl, const char* what) {
  const auto sphere = make_sphere(nlohmann::json::object());
  FitResult f;
  ASSERT_NO_THROW(f = sphere->fit(cl, FitContext{})) << what;
  EXPECT_FALSE(f.status.ok()) << what;
  EXPECT_FALSE(f.status.message.empty()) << what;
}

TEST(SphereFit, DegenerateClustersGiveStatusNotThrow) {
  Cluster empty;
  expect_not_ok(empty, "empty");
  Cluster few;
  for (int i = 0; i < 9; ++i) few.points.emplace_back(0.01 * i, 0.002 * i * i, 0.0);
  expect_not_ok(few, "9 points");
  Cluster line;
  for (int i = 0; i < 200; ++i) line.points.emplace_back(0.001 * i, 0.0005 * i, 0.3);
  expect_not_ok(line, "collinear");
  Cluster plane;
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) plane.points.emplace_back(0.003 * i, 0.003 * j, 0.2);
  expect_not_ok(plane, "coplanar");
  // A blob: uniform in a 10 cm cube; no sphere holds half of it within 5 mm.
  Cluster blob;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  for (int i = 0; i < 2000; ++i) blob.points.emplace_back(u(rng), u(rng), u(rng));
  expect_not_ok(blob, "blob");
  Cluster nan = testing::sample_sphere({0, 0, 0.04}, 0.04, SampleOptions{});
  nan.points[3].y() = std::nan("");
  expect_not_ok(nan, "non-finite");
}

// A bowl's shell: the lower cap of a sphere whose centre lies above the rim (R 7.7 cm, 6 cm
// deep, both surfaces of a 4 mm wall). The sphere fits it well, but it is no ball: every point
// lies below the centre, where Table II's grasps would close on air.
TEST(SphereFit, ACapBelowItsCentreIsNoBall) {
  const Eigen::Vector3d centre(0.0, 0.0, 0.077);
  Cluster cap;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double cos_rim = (0.077 - 0.06) / 0.077;
  for (int i = 0; i < 2000; ++i) {
    const double cos_t = cos_rim + (1.0 - cos_rim) * u(rng), phi = 2 * M_PI * u(rng);
    const double sin_t = std::sqrt(1.0 - cos_t * cos_t), r = i % 2 == 0 ? 0.077 : 0.073;
    cap.points.push_back(centre +
                         r * Eigen::Vector3d(sin_t * std::cos(phi), sin_t * std::sin(phi), -cos_t));
  }
  const auto sphere = make_sphere(nlohmann::json::object());
  const FitResult f = sphere->fit(cap, FitContext{});
  EXPECT_EQ(f.status.code, Status::Code::kNoModel) << f.status.message;
  EXPECT_NE(f.status.message.find("below the best sphere's centre"), std::string::npos)
      << f.status.message;
  // The same cap turned over (a dome, the top of a ball) is a sphere.
  Cluster dome;
  for (const Eigen::Vector3d& p : cap.points) dome.points.push_back(2 * centre - p);
  const FitResult g = sphere->fit(dome, FitContext{});
  ASSERT_TRUE(g.status.ok()) << g.status.message;
  EXPECT_NEAR(radius_of(g.model), 0.077, 0.005);
}

PrimitiveModel model_of(const Eigen::Vector3d& c, double r) {
  PrimitiveModel m;
  m.type = "sphere";
  m.params = {{"center", {c.x(), c.y(), c.z()}}, {"radius", {r}}};
  return m;
}

TEST(SphereGrasps, FollowTableTwo) {
  const auto sphere = make_sphere_paper(nlohmann::json::object());
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const double omega = robot->max_opening();
  const Eigen::Vector3d c(0.12, -0.05, 0.10);  // high above the table: nothing to clear
  const double r = 0.036;
  const auto grasps = sphere->generate(model_of(c, r), Cluster{}, *robot).grasps;
  ASSERT_EQ(grasps.size(), 2u);
  EXPECT_EQ(grasps[0].label, "side");
  EXPECT_EQ(grasps[0].kind, GraspKind::kSide);
  EXPECT_EQ(grasps[1].label, "top");
  EXPECT_EQ(grasps[1].kind, GraspKind::kTop);
  EXPECT_LT((grasps[0].g_p - (c + r * Eigen::Vector3d::UnitY())).norm(), 1e-12);
  EXPECT_LT((grasps[1].g_p - (c + r * Eigen::Vector3d::UnitZ())).norm(), 1e-12);
  for (const Grasp& g : grasps) {
    EXPECT_NEAR((g.g2 - g.g1).norm(), omega, 1e-9);
    EXPECT_LT((g.g2 - g.g1).normalized().cross(Eigen::Vector3d::UnitX()).norm(), 1e-9);
    EXPECT_NEAR(g.object_width, 2 * r, 1e-12);
    EXPECT_TRUE(g.fits_gripper);  // 72 mm < 85 mm
    ASSERT_TRUE(g.pose.allFinite());
    const Eigen::Matrix3d R = g.pose.topLeftCorner<3, 3>();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
  }
}

// On the table (z = 0) with an 8 cm tall palm (the MICO's): the side grasp of a 7 cm ball rises
// until the palm clears the table by kSupportClearance, 1.7 cm, within s_r / 2; that of a 4 cm
// ball would need 3.2 cm > 1 cm and stays at the equator. The 4 cm ball's top grasp stops its
// fingertips above the table.
TEST(SphereGrasps, ALowBallsGraspsRiseUntilTheHandClearsTheTable) {
  const auto sphere = make_sphere_paper(nlohmann::json::object());
  const auto robot = make_parallel_gripper({{"palm_height", 0.08}});
  const HandVolume hand = robot->hand_volume();
  const auto big = sphere->generate(model_of({0, 0, 0.035}, 0.035), Cluster{}, *robot);
  ASSERT_EQ(big.grasps.size(), 2u);
  EXPECT_NEAR(big.grasps[0].g_p.z(), 0.04 + plugin_support::kSupportClearance, 1e-9);
  EXPECT_NEAR(big.grasps[0].g_p.y(), 0.035, 1e-12);
  EXPECT_NEAR(plugin_support::hand_bottom(hand, big.grasps[0].pose),
              plugin_support::kSupportClearance, 1e-9);
  EXPECT_NEAR(big.grasps[1].g_p.z(), 0.07, 1e-12);  // its tips end 2.5 cm above the table
  const auto small = sphere->generate(model_of({0, 0, 0.02}, 0.02), Cluster{}, *robot);
  ASSERT_EQ(small.grasps.size(), 2u);
  EXPECT_NEAR(small.grasps[0].g_p.z(), 0.02, 1e-12);
  EXPECT_NEAR(plugin_support::hand_bottom(hand, small.grasps[1].pose),
              plugin_support::kSupportClearance, 1e-9);
  EXPECT_GT(small.grasps[1].g_p.z(), 0.04);
}

// clear_support: false keeps Table II's positions on the same low ball (the paper's grasps); a
// value that is not a boolean is a config error naming the key.
TEST(SphereGrasps, ClearSupportOffKeepsTableTwosPositions) {
  const auto sphere = make_sphere_paper({{"clear_support", false}});
  const auto robot = make_parallel_gripper({{"palm_height", 0.08}});
  const auto set = sphere->generate(model_of({0, 0, 0.035}, 0.035), Cluster{}, *robot);
  ASSERT_EQ(set.grasps.size(), 2u);
  EXPECT_NEAR(set.grasps[0].g_p.z(), 0.035, 1e-12);  // s_c + s_r y: the equator
  EXPECT_NEAR(set.grasps[0].g_p.y(), 0.035, 1e-12);
  EXPECT_NEAR(set.grasps[1].g_p.z(), 0.07, 1e-12);  // s_c + s_r z
  EXPECT_LT(plugin_support::hand_bottom(robot->hand_volume(), set.grasps[0].pose), 0.0);
  try {
    make_sphere_paper({{"clear_support", 1}});
    FAIL() << "clear_support: 1 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sphere_paper.clear_support"), std::string::npos)
        << e.what();
  }
}

TEST(SphereGrasps, TooWideForGripperStillReturnedButFlagged) {
  const auto sphere = make_sphere_paper(nlohmann::json::object());
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const double r = 0.6 * robot->max_opening();  // 2 r > Omega
  const auto grasps = sphere->generate(model_of({0, 0, r}, r), Cluster{}, *robot).grasps;
  ASSERT_EQ(grasps.size(), 2u);
  for (const Grasp& g : grasps) EXPECT_FALSE(g.fits_gripper);
}

TEST(SphereGrasps, InvalidModelGivesNoGrasps) {
  const auto sphere = make_sphere_paper(nlohmann::json::object());
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const GraspSet none = sphere->generate(PrimitiveModel{}, Cluster{}, *robot);
  EXPECT_TRUE(none.grasps.empty());
  ASSERT_EQ(none.missing.size(), 2u);  // side and top, each saying why
  EXPECT_EQ(none.missing[0].label, "side");
  EXPECT_EQ(none.missing[1].label, "top");
  EXPECT_EQ(none.missing[1].reason, MissingGraspReason::kInvalidModel);
  EXPECT_TRUE(
      sphere->generate(model_of({0, 0, 0}, std::nan("")), Cluster{}, *robot).grasps.empty());
}

TEST(SphereConfig, DefaultsAndErrors) {
  const auto sphere = make_sphere(nlohmann::json::object());
  EXPECT_EQ(sphere->type(), "sphere");
  EXPECT_DOUBLE_EQ(sphere->band().lo, 0.0);
  EXPECT_DOUBLE_EQ(sphere->band().hi, 0.10);
  const nlohmann::json d = sphere_defaults();
  EXPECT_DOUBLE_EQ(d["ransac"]["distance_threshold"].get<double>(), 0.005);
  EXPECT_EQ(d["ransac"]["max_iterations"].get<int>(), 1000);
  EXPECT_EQ(d["ransac"]["max_points"].get<int>(), 2000);  // the point budget
  // Rules between keys and wrongly typed values: the factory.
  EXPECT_THROW(make_sphere({{"radius_min", 0.3}}), ConfigError);  // above radius_max 0.2
  EXPECT_THROW(make_sphere({{"band", {0.2, 0.1}}}), ConfigError);
  EXPECT_THROW(make_sphere({{"ransac", {{"max_points", "all"}}}}), ConfigError);
  // Unknown keys and values out of range: the schema, where the subtree is loaded.
  const std::string head = "primitives: [sphere]\nsphere:\n";
  EXPECT_EQ(testing::config_error(head + "  radius: 0.1\n", sphere_descriptor()),
            "`sphere.radius`: unknown key (expected one of: band, min_inlier_ratio, radius_max, "
            "radius_min, ransac), at deploy.yaml:3");
  EXPECT_EQ(testing::config_error(head + "  ransac:\n    max_iterations: 0\n", sphere_descriptor()),
            "`sphere.ransac.max_iterations`: expected an integer >= 1 and <= 1000000, got 0, at "
            "deploy.yaml:4");
  EXPECT_EQ(testing::config_error(head + "  ransac:\n    max_iterations: 2000000000\n",
                                  sphere_descriptor()),
            "`sphere.ransac.max_iterations`: expected an integer >= 1 and <= 1000000, got "
            "2000000000, at deploy.yaml:4");
  EXPECT_EQ(testing::config_error(head + "  ransac:\n    max_points: -1\n", sphere_descriptor()),
            "`sphere.ransac.max_points`: expected an integer >= 0 and <= 1000000, got -1, at "
            "deploy.yaml:4");
  EXPECT_EQ(testing::config_error(head + "  radius_min: 0.3\n", sphere_descriptor()),
            "`sphere.radius_max`: expected a number > radius_min (0.3), got 0.2");
  // The schema is JSON and carries the same defaults.
  const nlohmann::json schema = nlohmann::json::parse(sphere_schema());
  EXPECT_EQ(schema["properties"]["band"]["default"], d["band"]);
  EXPECT_EQ(schema["properties"]["radius_max"]["default"], d["radius_max"]);
  const PluginDescriptor* desc = sphere_descriptor();
  EXPECT_EQ(desc->abi_version, kPluginAbiVersion);
  EXPECT_EQ(desc->kind, PluginKind::kPrimitive);
  EXPECT_STREQ(desc->name, "sphere");
  EXPECT_NE(desc->make_primitive, nullptr);
}

}  // namespace
}  // namespace primgrasp
