// Cylinder plugin: fit accuracy on 2.5D views, protrusions, Table III, degenerate input, config.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>

#include "cylinder.h"
#include "cylinder_residuals.h"
#include "jacobian_check.h"
#include "plugin_config_errors.h"
#include "parallel_gripper.h"
#include "primgrasp/error.h"
#include "cylinder_paper.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/registry.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

using testing::HandleSpec;
using testing::sample_cylinder;
using testing::SampleOptions;
using testing::yaw_rotation;

constexpr double kDeg = M_PI / 180.0;
// Tolerances of the brief, for Kinect-like sampling (2 mm) and noise (0.5-1 mm sigma):
constexpr double kAxisTolDeg = 3.0;     // a 2.5D view shows half the circumference
constexpr double kRadiusTol = 0.003;    // 3 sigma of 1 mm noise
constexpr double kHeightTol = 0.01;     // the rim of a 2.5D view is sampled at 2 mm spacing
constexpr double kHandleTolDeg = 15.0;  // a handle seen from one side is lopsided
// c_c is the mean of the inliers' axial positions: each end errs by at most kHeightTol.
constexpr double kCenterTol = kHeightTol;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}
// Angle between two lines (sign-free).
double line_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(std::abs(a.normalized().dot(b.normalized())), 0.0, 1.0)) / kDeg;
}

std::set<std::string> labels(const std::vector<Grasp>& grasps) {
  std::set<std::string> out;
  for (const Grasp& g : grasps) out.insert(g.label);
  return out;
}

const Grasp* find_label(const std::vector<Grasp>& grasps, const std::string& label) {
  for (const Grasp& g : grasps) {
    if (g.label == label) return &g;
  }
  return nullptr;
}

void expect_all_finite(const PrimitiveModel& m) {
  for (const NamedParam& p : m.params) {
    for (double v : p.values) EXPECT_TRUE(std::isfinite(v)) << p.name;
  }
  EXPECT_TRUE(std::isfinite(m.rmse));
}

void expect_grasp_sane(const Grasp& g, double omega) {
  EXPECT_TRUE(g.g_p.allFinite() && g.g1.allFinite() && g.g2.allFinite() && g.pose.allFinite())
      << g.label;
  EXPECT_NEAR((g.g2 - g.g1).norm(), omega, 1e-9) << g.label;  // g_{1,2} = g'_p -/+ Omega/2 c
  const Eigen::Matrix3d r = g.pose.topLeftCorner<3, 3>();
  EXPECT_TRUE((r.transpose() * r).isIdentity(1e-9)) << g.label;
  EXPECT_NEAR(r.determinant(), 1.0, 1e-9) << g.label;
}

// Worst errors over a test's cases, printed for docs/primitives-cylinder.md.
struct Worst {
  double axis_deg = 0, radius = 0, height = 0, center = 0, handle_deg = 0, rmse = 0;
  void print(const char* name) const {
    std::printf(
        "[figures] %s: axis %.2f deg, radius %.2f mm, height %.2f mm, c_c %.2f mm, "
        "handle %.2f deg, rmse %.2f mm\n",
        name, axis_deg, 1e3 * radius, 1e3 * height, 1e3 * center, handle_deg, 1e3 * rmse);
  }
};

struct Fixture : ::testing::Test {
  std::unique_ptr<Primitive> cylinder = make_cylinder(nlohmann::json::object());
  std::unique_ptr<GraspStrategy> strategy = make_cylinder_paper(nlohmann::json::object());
  std::unique_ptr<RobotAdapter> robot = make_parallel_gripper(nlohmann::json::object());
  FitContext context;
};

// The paper's test poses: yaw offsets 0, 45, -45, 90 degrees, two noise levels.
struct Pose {
  double yaw_deg;
  double noise;
};
const Pose kPoses[] = {{0, 0.0005}, {45, 0.0005}, {-45, 0.0005}, {90, 0.0005},
                       {0, 0.001},  {45, 0.001},  {-45, 0.001},  {90, 0.001}};

// Cans and glasses of the paper's size range: diameters 6.8-10 cm.
struct Shape {
  double r, h;
};
const Shape kShapes[] = {{0.034, 0.12}, {0.04, 0.10}, {0.05, 0.15}};

using CylinderTest = Fixture;

TEST_F(CylinderTest, UprightCanParameters) {
  Worst w;
  for (const Shape& s : kShapes) {
    for (const Pose& pose : kPoses) {
      SampleOptions o;
      o.noise = pose.noise;
      o.seed = 7;
      // An upright can is symmetric about Z: the yaw places it at another bearing instead.
      const Eigen::Vector3d center =
          yaw_rotation(pose.yaw_deg * kDeg) * Eigen::Vector3d(0.1, 0, 0) +
          Eigen::Vector3d(0, 0, s.h / 2);
      const Cluster c = sample_cylinder(center, Eigen::Vector3d::UnitZ(), s.r, s.h, o);
      const FitResult fit = cylinder->fit(c, context);
      SCOPED_TRACE("r=" + std::to_string(s.r) + " yaw=" + std::to_string(pose.yaw_deg) +
                   " noise=" + std::to_string(pose.noise));
      ASSERT_TRUE(fit.status.ok()) << fit.status.message;
      const PrimitiveModel& m = fit.model;
      EXPECT_EQ(m.type, "cylinder");
      expect_all_finite(m);
      EXPECT_LE(angle_deg(m.vec3("axis"), Eigen::Vector3d::UnitZ()), kAxisTolDeg);  // up
      EXPECT_NEAR(m.scalar("radius"), s.r, kRadiusTol);
      EXPECT_NEAR(m.scalar("height"), s.h, kHeightTol);
      EXPECT_LE((m.vec3("point") - center).norm(), kCenterTol);
      w.axis_deg = std::max(w.axis_deg, angle_deg(m.vec3("axis"), Eigen::Vector3d::UnitZ()));
      w.radius = std::max(w.radius, std::abs(m.scalar("radius") - s.r));
      w.height = std::max(w.height, std::abs(m.scalar("height") - s.h));
      w.center = std::max(w.center, (m.vec3("point") - center).norm());
      w.rmse = std::max(w.rmse, m.rmse);
      EXPECT_EQ(m.scalar("upright"), 1.0);
      EXPECT_EQ(m.scalar("protrusion"), 0.0);  // a plain can
      EXPECT_TRUE(m.vec3("protrusion_direction").isZero());
      EXPECT_TRUE(m.find("protrusion_points")->empty());
      EXPECT_LT(m.rmse, 2 * pose.noise + 0.0005);  // noise plus sampling of the surface
      EXPECT_GE(m.inliers.size(), 0.4 * c.points.size());
    }
  }
  w.print("upright cans");
}

TEST_F(CylinderTest, LateralCanParameters) {
  Worst w;
  for (const Shape& s : kShapes) {
    for (const Pose& pose : kPoses) {
      SampleOptions o;
      o.noise = pose.noise;
      o.seed = 11;
      const Eigen::Vector3d axis = yaw_rotation(pose.yaw_deg * kDeg) * Eigen::Vector3d::UnitX();
      const Eigen::Vector3d center(-0.01, 0.02, s.r);  // lying on the table
      const Cluster c = sample_cylinder(center, axis, s.r, s.h, o);
      const FitResult fit = cylinder->fit(c, context);
      SCOPED_TRACE("r=" + std::to_string(s.r) + " yaw=" + std::to_string(pose.yaw_deg) +
                   " noise=" + std::to_string(pose.noise));
      ASSERT_TRUE(fit.status.ok()) << fit.status.message;
      const PrimitiveModel& m = fit.model;
      expect_all_finite(m);
      const Eigen::Vector3d a = m.vec3("axis");
      EXPECT_LE(line_angle_deg(a, axis), kAxisTolDeg);
      EXPECT_GE(a.x(), -std::sin(kAxisTolDeg * kDeg));  // documented sign: horizontal part to +X
      EXPECT_NEAR(m.scalar("radius"), s.r, kRadiusTol);
      EXPECT_NEAR(m.scalar("height"), s.h, kHeightTol);
      EXPECT_LE((m.vec3("point") - center).norm(), kCenterTol);
      w.axis_deg = std::max(w.axis_deg, line_angle_deg(a, axis));
      w.radius = std::max(w.radius, std::abs(m.scalar("radius") - s.r));
      w.height = std::max(w.height, std::abs(m.scalar("height") - s.h));
      w.center = std::max(w.center, (m.vec3("point") - center).norm());
      w.rmse = std::max(w.rmse, m.rmse);
      EXPECT_EQ(m.scalar("upright"), 0.0);
      EXPECT_EQ(m.scalar("protrusion"), 0.0);
    }
  }
  w.print("lateral cans");
}

// A mug: Ø8 cm, 10 cm high, a handle reaching 3 cm out.
Cluster mug(double handle_yaw_deg, double noise, std::uint64_t seed = 3) {
  SampleOptions o;
  o.noise = noise;
  o.seed = seed;
  HandleSpec h;
  h.enabled = true;
  h.direction = yaw_rotation(handle_yaw_deg * kDeg) * Eigen::Vector3d::UnitX();
  return sample_cylinder({0.0, 0.0, 0.05}, Eigen::Vector3d::UnitZ(), 0.04, 0.10, o, h);
}

// A tapered tub with a lid (radius r_bot at the base to r_top at the lid, height h, upright),
// 2.5D from the paper's view: the wall's normals lean by the taper.
Cluster sample_tapered_tub(const Eigen::Vector2d& xy, double r_bot, double r_top, double h,
                           const SampleOptions& o) {
  std::mt19937_64 rng(o.seed);
  Cluster c;
  const double lean = std::atan2(r_top - r_bot, h);
  const int n_t = static_cast<int>(h / o.spacing);
  for (int i = 0; i <= n_t; ++i) {
    const double z = h * i / n_t, r = r_bot + (r_top - r_bot) * z / h;
    const int n_phi = static_cast<int>(2 * M_PI * r / o.spacing);
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2 * M_PI * j / n_phi;
      const Eigen::Vector3d radial(std::cos(phi), std::sin(phi), 0.0);
      const Eigen::Vector3d n = std::cos(lean) * radial - std::sin(lean) * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d p = Eigen::Vector3d(xy.x(), xy.y(), z) + r * radial;
      testing::detail::add_if_visible(p, n, o, rng, c);
    }
  }
  const int n_r = static_cast<int>(r_top / o.spacing);
  for (int i = 0; i <= n_r; ++i) {
    const double rr = r_top * i / n_r;
    const int n_phi = std::max(1, static_cast<int>(2 * M_PI * rr / o.spacing));
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2 * M_PI * j / n_phi;
      testing::detail::add_if_visible(
          Eigen::Vector3d(xy.x() + rr * std::cos(phi), xy.y() + rr * std::sin(phi), h),
          Eigen::Vector3d::UnitZ(), o, rng, c);
    }
  }
  return c;
}

// The cap's axis (primitives-cylinder.md, Fit step 5b): on a short tapered wall seen from one side
// the wall-only axis leans toward the visible side and the lid falls off the cap; the cap's axis
// hypothesis keeps the lid on the solid. The closed solid then explains >= 90% of the cluster
// (the lid is ~half of it; the wall, tapered 9.5 deg, lies within the 5 mm tolerance over most
// of its 60 mm) and the axis is within the 3 deg of the other cylinder tests.
TEST_F(CylinderTest, TaperedTubKeepsItsLidOnTheCap) {
  for (const double noise : {0.0005, 0.001}) {
    SampleOptions o;
    o.noise = noise;
    o.seed = 11;
    const Cluster c = sample_tapered_tub({0.05, -0.02}, 0.06, 0.07, 0.06, o);
    const FitResult fit = cylinder->fit(c, context);
    ASSERT_TRUE(fit.status.ok()) << fit.status.message;
    const double axis = angle_deg(fit.model.vec3("axis"), Eigen::Vector3d::UnitZ());
    const std::vector<double> d = cylinder->surface_distances(fit.model, c.points);
    ASSERT_EQ(d.size(), c.points.size());
    const auto within = std::count_if(d.begin(), d.end(), [](double v) { return v <= 0.005; });
    const double explained = static_cast<double>(within) / static_cast<double>(d.size());
    std::printf(
        "[figures] tapered tub Ø120-140 x 60, noise %.1f mm: axis %.2f deg, "
        "explained %.3f\n",
        1e3 * noise, axis, explained);
    EXPECT_LE(axis, kAxisTolDeg);
    EXPECT_GE(explained, 0.9);
  }
}

// The RANSAC sample checks (ransac.min_normal_angle_deg, max_radius_mismatch) must not lose the
// cylinders they are hardest on, each 2.5D from the paper's view with 1 mm noise and the normals
// the plugin estimates (k = 20): short wide closed tins, where the lid is most of the view (its
// pairs are the near-parallel ones the checks reject), and a thin cylinder lying and upright,
// whose normals turn fastest. Each is fitted within the tolerances of the cans above, over
// three seeds each.
TEST_F(CylinderTest, SampleChecksKeepShortWideTinsAndThinCylinders) {
  struct Case {
    const char* name;
    double r, h;
    Eigen::Vector3d axis;
  };
  const Case cases[] = {
      {"tin 120 x 50", 0.06, 0.05, Eigen::Vector3d::UnitZ()},
      {"tin 90 x 40", 0.045, 0.04, Eigen::Vector3d::UnitZ()},
      {"tin 160 x 55", 0.08, 0.055, Eigen::Vector3d::UnitZ()},
      {"thin 24 x 150 upright", 0.012, 0.15, Eigen::Vector3d::UnitZ()},
      {"thin 24 x 150 lateral", 0.012, 0.15, Eigen::Vector3d(1, 1, 0).normalized()}};
  const CylinderOptions defaults = cylinder_options(nlohmann::json::object());
  ASSERT_GT(defaults.min_normal_angle_deg, 0.0);  // the checks are on by default
  ASSERT_GT(defaults.max_radius_mismatch, 0.0);
  for (const Case& k : cases) {
    for (const std::uint64_t seed : {3u, 17u, 29u}) {
      SampleOptions o;
      o.noise = 0.001;
      o.seed = seed;
      const bool upright = k.axis.z() > 0.5;
      const Eigen::Vector3d center(0.02, -0.03, upright ? k.h / 2 : k.r);
      const Cluster c = sample_cylinder(center, k.axis, k.r, k.h, o);
      FitContext ctx;
      ctx.seed = seed;
      const FitResult fit = cylinder->fit(c, ctx);
      SCOPED_TRACE(std::string(k.name) + " seed " + std::to_string(seed));
      ASSERT_TRUE(fit.status.ok()) << fit.status.message;
      const double axis = line_angle_deg(fit.model.vec3("axis"), k.axis);
      const double radius = fit.model.scalar("radius") - k.r;
      std::printf("[figures] %s, seed %d: axis %.2f deg, radius %+.2f mm\n", k.name,
                  static_cast<int>(seed), axis, 1e3 * radius);
      EXPECT_LE(axis, kAxisTolDeg);
      EXPECT_LE(std::abs(radius), kRadiusTol);
    }
  }
}

// What the sample checks reject, pair by pair: two points of a plane patch (normals 2 deg apart:
// PCL gives a cylinder of radius ~0.06 m lying under the plane), two points side by side on
// opposite sides of a thin cylinder (opposite normals), and a lid point with a wall point of an
// upright cylinder (PCL's cylinder through them puts the lid point ~70 mm from its axis, the wall
// point ~20 mm); not two wall points of that cylinder 40 deg apart with normals 3 deg off (the
// noise of real MLS normals). With the checks off (0), PCL's hypotheses of the plane pair and of
// the lid and wall pair are scored.
TEST(CylinderSampleChecks, RejectPlanesOppositeNormalsAndMixedSurfaces) {
  const CylinderOptions on = cylinder_options(nlohmann::json::object());
  CylinderOptions off = on;
  off.min_normal_angle_deg = 0.0;
  off.max_radius_mismatch = 0.0;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitY()) * up;
  const Eigen::Vector3d a(0.0, 0.0, 0.1), b(0.002, 0.003, 0.1);
  using cylinder_detail::sample_gives_hypothesis;
  EXPECT_FALSE(sample_gives_hypothesis(a, up, b, tilted, on));
  EXPECT_TRUE(sample_gives_hypothesis(a, up, b, tilted, off));
  // Opposite sides of a thin (r 12 mm) upright cylinder, 1 mm apart in height.
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d x_off = Eigen::AngleAxisd(2 * kDeg, up) * x;
  EXPECT_FALSE(sample_gives_hypothesis({0.012, 0.0, 0.05}, x, {-0.012, 0.0, 0.051}, -x_off, on));
  // An upright cylinder r 40 mm about the Z axis, its lid at z = 0.1.
  const double r = 0.04;
  const auto wall = [&](double phi_deg, double z, double off_deg) {
    const Eigen::Vector3d radial(std::cos(phi_deg * kDeg), std::sin(phi_deg * kDeg), 0.0);
    const Eigen::Vector3d n = Eigen::AngleAxisd(off_deg * kDeg, up.cross(radial)) * radial;
    return std::make_pair(Eigen::Vector3d(r * radial + z * up), n);
  };
  const auto [w1, n1] = wall(0.0, 0.03, 3.0);
  const auto [w2, n2] = wall(40.0, 0.07, -3.0);
  EXPECT_TRUE(sample_gives_hypothesis(w1, n1, w2, n2, on));
  const Eigen::Vector3d lid(0.02, 0.005, 0.1);
  EXPECT_FALSE(sample_gives_hypothesis(lid, up, w1, n1, on));
  EXPECT_TRUE(sample_gives_hypothesis(lid, up, w1, n1, off));
}

TEST_F(CylinderTest, MugHandleIsAProtrusion) {
  Worst w;
  for (const Pose& pose : kPoses) {
    SCOPED_TRACE("yaw=" + std::to_string(pose.yaw_deg) + " noise=" + std::to_string(pose.noise));
    const Cluster c = mug(pose.yaw_deg, pose.noise);
    const FitResult fit = cylinder->fit(c, context);
    ASSERT_TRUE(fit.status.ok()) << fit.status.message;
    const PrimitiveModel& m = fit.model;
    expect_all_finite(m);
    EXPECT_LE(angle_deg(m.vec3("axis"), Eigen::Vector3d::UnitZ()), kAxisTolDeg);
    EXPECT_NEAR(m.scalar("radius"), 0.04, kRadiusTol);
    EXPECT_NEAR(m.scalar("height"), 0.10, kHeightTol);
    ASSERT_EQ(m.scalar("protrusion"), 1.0);
    const Eigen::Vector3d handle = yaw_rotation(pose.yaw_deg * kDeg) * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d dir = m.vec3("protrusion_direction");
    EXPECT_NEAR(dir.norm(), 1.0, 1e-9);
    EXPECT_NEAR(dir.dot(m.vec3("axis")), 0.0, 1e-9);
    EXPECT_LE(angle_deg(dir, handle), kHandleTolDeg);
    w.axis_deg = std::max(w.axis_deg, angle_deg(m.vec3("axis"), Eigen::Vector3d::UnitZ()));
    w.radius = std::max(w.radius, std::abs(m.scalar("radius") - 0.04));
    w.height = std::max(w.height, std::abs(m.scalar("height") - 0.10));
    w.center = std::max(w.center, (m.vec3("point") - Eigen::Vector3d(0, 0, 0.05)).norm());
    w.handle_deg = std::max(w.handle_deg, angle_deg(dir, handle));
    w.rmse = std::max(w.rmse, m.rmse);
    // The protrusion points are handle points: outside the body.
    const std::vector<double>& pts = *m.find("protrusion_points");
    ASSERT_GE(pts.size(), 30u);
    for (double idx : pts) {
      const Eigen::Vector3d p = c.points.at(static_cast<std::size_t>(idx));
      EXPECT_GT(std::hypot(p.x(), p.y()), 0.04) << idx;
    }
  }
  w.print("mugs");
}

TEST_F(CylinderTest, GraspsLateralIsTopOnly) {
  const Eigen::Vector3d axis = yaw_rotation(30 * kDeg) * Eigen::Vector3d::UnitX();
  const Cluster c = sample_cylinder({0, 0, 0.034}, axis, 0.034, 0.12);
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
  ASSERT_EQ(labels(g), (std::set<std::string>{"top"}));
  const Grasp& top = g.front();
  EXPECT_EQ(top.kind, GraspKind::kTop);
  expect_grasp_sane(top, robot->max_opening());
  const Eigen::Vector3d c_c = fit.model.vec3("point");
  EXPECT_TRUE(top.g_p.isApprox(c_c + fit.model.scalar("radius") * Eigen::Vector3d::UnitZ(), 1e-9));
  // The fingers close across the axis, horizontally (c_perp of Table III).
  const Eigen::Vector3d closing = (top.g2 - top.g1).normalized();
  EXPECT_LE(90.0 - line_angle_deg(closing, axis), kAxisTolDeg);
  EXPECT_NEAR(closing.z(), 0.0, 1e-9);
  EXPECT_NEAR(top.object_width, 2 * fit.model.scalar("radius"), 1e-12);
  EXPECT_TRUE(top.fits_gripper);
}

TEST_F(CylinderTest, GraspsUprightAreSideAndTop) {
  const Cluster c = sample_cylinder({0.01, 0, 0.06}, Eigen::Vector3d::UnitZ(), 0.034, 0.12);
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
  ASSERT_EQ(labels(g), (std::set<std::string>{"side", "top"}));
  const Eigen::Vector3d c_c = fit.model.vec3("point");
  const double r = fit.model.scalar("radius"), h = fit.model.scalar("height");
  const Grasp* side = find_label(g, "side");
  const Grasp* top = find_label(g, "top");
  EXPECT_EQ(side->kind, GraspKind::kSide);
  EXPECT_EQ(top->kind, GraspKind::kTop);
  EXPECT_TRUE(side->g_p.isApprox(c_c + r * Eigen::Vector3d::UnitY(), 1e-9));
  EXPECT_TRUE(top->g_p.isApprox(c_c + h / 2 * Eigen::Vector3d::UnitZ(), 1e-9));
  for (const Grasp* x : {side, top}) {
    expect_grasp_sane(*x, robot->max_opening());
    EXPECT_TRUE((x->g2 - x->g1).normalized().isApprox(Eigen::Vector3d::UnitX(), 1e-9));
    EXPECT_NEAR(x->object_width, 2 * r, 1e-12);
    EXPECT_TRUE(x->fits_gripper);
  }
  // The side grasp's fingers reach into the object: g'_p = g_p - offset * y_hat.
  EXPECT_LT(side->g_p_offset.y(), side->g_p.y());
}

TEST_F(CylinderTest, GraspsMugSideIsAwayFromHandle) {
  for (double yaw : {0.0, 45.0, -45.0, 90.0, 135.0}) {
    SCOPED_TRACE("handle yaw=" + std::to_string(yaw));
    const Cluster c = mug(yaw, 0.0005);
    const FitResult fit = cylinder->fit(c, context);
    ASSERT_TRUE(fit.status.ok()) << fit.status.message;
    const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
    ASSERT_EQ(labels(g), (std::set<std::string>{"side_opposite_protrusion", "top"}));
    const Grasp* side = find_label(g, "side_opposite_protrusion");
    EXPECT_EQ(side->kind, GraspKind::kSide);
    expect_grasp_sane(*side, robot->max_opening());
    const Eigen::Vector3d handle = yaw_rotation(yaw * kDeg) * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d c_c = fit.model.vec3("point");
    // g_p on the far side from the handle, on the surface.
    const Eigen::Vector3d off = side->g_p - c_c;
    EXPECT_NEAR(off.norm(), fit.model.scalar("radius"), 1e-9);
    EXPECT_GE(angle_deg(off, handle), 180.0 - kHandleTolDeg);
    // The closing direction is horizontal and across the handle direction.
    const Eigen::Vector3d closing = (side->g2 - side->g1).normalized();
    EXPECT_NEAR(closing.dot(fit.model.vec3("protrusion_direction")), 0.0, 1e-9);
    EXPECT_LE(line_angle_deg(closing, Eigen::Vector3d::UnitZ()), 90.0);
    EXPECT_GE(line_angle_deg(closing, Eigen::Vector3d::UnitZ()), 90.0 - kAxisTolDeg);
  }
}

// A plastic bowl, Ø12 cm > Omega = 8.5 cm: open at the top, so the top cap is dropped.
Cluster bowl(const Eigen::Vector3d& axis, const Eigen::Vector3d& center) {
  const Cluster full = sample_cylinder(center, axis, 0.06, 0.07);
  Cluster c;
  for (const Eigen::Vector3d& p : full.points) {
    if ((p - center).dot(axis) > 0.035 - 0.002) continue;  // the cap plane, with 4 sigma noise
    c.points.push_back(p);
    c.indices.push_back(static_cast<int>(c.indices.size()));
  }
  return c;
}

// A fit whose c_c + c_h / 2 lies 4 cm above the object (a bowl's shell fits a cylinder badly):
// the pinch still holds the rim, the cluster's highest point, not the air above it.
TEST_F(CylinderTest, APinchHoldsTheRimWhereTheFitsTopIsOff) {
  const Cluster c = bowl(Eigen::Vector3d::UnitZ(), {0, 0, 0.035});
  FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const Eigen::Vector3d c_c = fit.model.vec3("point");
  fit.model.set("point", Eigen::Vector3d(c_c + Eigen::Vector3d(0, 0, 0.04)), ParamType::kPoint);
  const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
  ASSERT_EQ(labels(g), (std::set<std::string>{"pinch"}));
  EXPECT_NEAR(g.front().g_p.z(), 0.07, 0.005);  // the rim, 4 sigma of noise
}

TEST_F(CylinderTest, GraspsWideUprightIsPinch) {
  const Cluster c = bowl(Eigen::Vector3d::UnitZ(), {0, 0, 0.035});
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  EXPECT_NEAR(fit.model.scalar("radius"), 0.06, kRadiusTol);
  ASSERT_GT(fit.model.scalar("radius"), robot->max_opening() / 2);
  const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
  ASSERT_EQ(labels(g), (std::set<std::string>{"pinch"}));
  const Grasp& pinch = g.front();
  EXPECT_EQ(pinch.kind, GraspKind::kPinch);
  expect_grasp_sane(pinch, robot->max_opening());
  // Table III's c_c + c_r y + c_h/2 z, not above the cluster's highest point (the rim).
  const Eigen::Vector3d c_c = fit.model.vec3("point");
  Eigen::Vector3d expected = c_c + fit.model.scalar("radius") * Eigen::Vector3d::UnitY() +
                             fit.model.scalar("height") / 2 * Eigen::Vector3d::UnitZ();
  double rim = -1.0;
  for (const Eigen::Vector3d& p : c.points) rim = std::max(rim, p.z());
  expected.z() = std::min(expected.z(), rim);
  EXPECT_TRUE(pinch.g_p.isApprox(expected, 1e-9));
  EXPECT_NEAR(pinch.g_p.z(), 0.07, 0.005);  // the rim, 4 sigma of noise
  EXPECT_TRUE((pinch.g2 - pinch.g1).normalized().isApprox(Eigen::Vector3d::UnitY(), 1e-9));
  EXPECT_NEAR(pinch.object_width, 0.01, 1e-12);  // the default pinch_wall
  EXPECT_TRUE(pinch.fits_gripper);
}

// The wide upright cylinder's Side and Top are not made, and the set says why, with figures.
TEST_F(CylinderTest, WideUprightSaysWhySideAndTopAreMissing) {
  const Cluster c = bowl(Eigen::Vector3d::UnitZ(), {0, 0, 0.035});
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const GraspSet set = strategy->generate(fit.model, c, *robot);
  ASSERT_EQ(set.missing.size(), 2u);
  char diameter[16];
  std::snprintf(diameter, sizeof diameter, "%.3f m", 2 * fit.model.scalar("radius"));
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(set.missing[i].label, i == 0 ? "side" : "top");
    EXPECT_EQ(set.missing[i].reason, MissingGraspReason::kWiderThanGripper);
    EXPECT_NE(set.missing[i].message.find(std::string("diameter ") + diameter), std::string::npos)
        << set.missing[i].message;
    EXPECT_NE(set.missing[i].message.find("Omega 0.085 m"), std::string::npos);
  }
  // Within Omega every group of the upright row is made: nothing missing.
  const Cluster narrow = sample_cylinder({0.01, 0, 0.06}, Eigen::Vector3d::UnitZ(), 0.034, 0.12);
  const FitResult ok = cylinder->fit(narrow, context);
  ASSERT_TRUE(ok.status.ok()) << ok.status.message;
  EXPECT_TRUE(strategy->generate(ok.model, narrow, *robot).missing.empty());
}

TEST_F(CylinderTest, GraspsWideLateralTopDoesNotFit) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  const Cluster c = sample_cylinder({0, 0, 0.06}, axis, 0.06, 0.15);
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const std::vector<Grasp> g = strategy->generate(fit.model, c, *robot).grasps;
  ASSERT_EQ(labels(g), (std::set<std::string>{"top"}));
  EXPECT_FALSE(g.front().fits_gripper);
}

TEST_F(CylinderTest, DegenerateClusters) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.0005);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  Cluster empty;
  Cluster three;
  three.points = {{0, 0, 0}, {0.01, 0, 0}, {0, 0.01, 0}};
  Cluster collinear, coplanar, blob, gauss_blob, non_finite;
  for (int i = 0; i < 200; ++i) collinear.points.push_back({0.001 * i, 0.0005 * i, 0.1});
  for (int i = 0; i < 50; ++i) {
    for (int j = 0; j < 50; ++j) {
      coplanar.points.push_back({-0.05 + 0.002 * i, -0.05 + 0.002 * j, 0.1 + noise(rng)});
    }
  }
  std::normal_distribution<double> g(0.0, 0.02);
  for (int i = 0; i < 2000; ++i) {
    blob.points.push_back({u(rng), u(rng), 0.05 + u(rng)});
    gauss_blob.points.push_back({g(rng), g(rng), 0.05 + g(rng)});
  }
  non_finite.points = coplanar.points;
  non_finite.points[10].x() = kNaN;
  const std::pair<const char*, const Cluster*> cases[] = {
      {"empty", &empty},          {"three", &three}, {"collinear", &collinear},
      {"coplanar", &coplanar},    {"blob", &blob},   {"gauss_blob", &gauss_blob},
      {"non_finite", &non_finite}};
  for (const auto& [name, cluster] : cases) {
    const FitResult fit = cylinder->fit(*cluster, context);
    EXPECT_FALSE(fit.status.ok()) << name;
    EXPECT_FALSE(fit.status.message.empty()) << name;
    std::printf("%s: %s\n", name, fit.status.message.c_str());
  }
  EXPECT_EQ(cylinder->fit(empty, context).status.code, Status::Code::kInvalidInput);
  EXPECT_EQ(cylinder->fit(three, context).status.code, Status::Code::kDegenerate);
  EXPECT_EQ(cylinder->fit(collinear, context).status.code, Status::Code::kDegenerate);
  EXPECT_EQ(cylinder->fit(non_finite, context).status.code, Status::Code::kInvalidInput);
}

TEST_F(CylinderTest, StrategyRejectsUnusableModel) {
  PrimitiveModel m;
  m.type = "cylinder";
  m.set("axis", Eigen::Vector3d(kNaN, 0, 1));
  m.set("point", Eigen::Vector3d::Zero());
  m.set("radius", std::vector<double>{0.03});
  m.set("height", std::vector<double>{0.1});
  m.set("upright", std::vector<double>{1});
  const GraspSet set = strategy->generate(m, Cluster{}, *robot);
  EXPECT_TRUE(set.grasps.empty());
  ASSERT_EQ(set.missing.size(), 3u);  // side, top, pinch
  for (const MissingGrasp& g : set.missing) {
    EXPECT_EQ(g.reason, MissingGraspReason::kInvalidModel) << g.label;
  }
}

TEST_F(CylinderTest, Deterministic) {
  const Cluster c = mug(45, 0.001);
  const FitResult a = cylinder->fit(c, context);
  const FitResult b = cylinder->fit(c, context);
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  ASSERT_EQ(a.model.params.size(), b.model.params.size());
  for (std::size_t i = 0; i < a.model.params.size(); ++i) {
    EXPECT_EQ(a.model.params[i].name, b.model.params[i].name);
    EXPECT_EQ(a.model.params[i].values, b.model.params[i].values) << a.model.params[i].name;
  }
  EXPECT_EQ(a.model.inliers, b.model.inliers);
  EXPECT_EQ(a.model.rmse, b.model.rmse);
  // Another seed draws other RANSAC samples but must reach the same cylinder.
  FitContext other;
  other.seed = 12345;
  const FitResult d = cylinder->fit(c, other);
  ASSERT_TRUE(d.status.ok());
  EXPECT_NEAR(d.model.scalar("radius"), a.model.scalar("radius"), 0.001);
}

// The point budget (ransac.max_points, default 2000): on a mug sampled at 1 mm (~12000 points)
// the budgeted fit agrees with the fit on every point far inside the brief's tolerances against
// the truth (radius 0.5 mm, axis 1 deg, height 2 mm, handle 5 deg), and its final inliers are
// counted over the whole cluster (more than the budget, within 2% of the all-points fit's).
TEST_F(CylinderTest, PointBudgetKeepsTheFit) {
  SampleOptions o;
  o.spacing = 0.001;
  o.noise = 0.001;
  o.seed = 5;
  HandleSpec h;
  h.enabled = true;
  h.direction = yaw_rotation(30 * kDeg) * Eigen::Vector3d::UnitX();
  const Cluster c = sample_cylinder({0.0, 0.0, 0.05}, Eigen::Vector3d::UnitZ(), 0.04, 0.10, o, h);
  ASSERT_GT(c.points.size(), 8000u);
  const auto all_points = make_cylinder({{"ransac", {{"max_points", 0}}}});
  const FitResult budget = cylinder->fit(c, context);
  const FitResult full = all_points->fit(c, context);
  ASSERT_TRUE(budget.status.ok()) << budget.status.message;
  ASSERT_TRUE(full.status.ok()) << full.status.message;
  const PrimitiveModel& b = budget.model;
  const PrimitiveModel& f = full.model;
  EXPECT_NEAR(b.scalar("radius"), f.scalar("radius"), 0.0005);
  EXPECT_LE(line_angle_deg(b.vec3("axis"), f.vec3("axis")), 1.0);
  EXPECT_NEAR(b.scalar("height"), f.scalar("height"), 0.002);
  ASSERT_EQ(b.scalar("protrusion"), 1.0);
  ASSERT_EQ(f.scalar("protrusion"), 1.0);
  EXPECT_LE(angle_deg(b.vec3("protrusion_direction"), f.vec3("protrusion_direction")), 5.0);
  EXPECT_GT(b.inliers.size(), 2000u);
  EXPECT_NEAR(static_cast<double>(b.inliers.size()), static_cast<double>(f.inliers.size()),
              0.02 * static_cast<double>(f.inliers.size()));
  EXPECT_THROW(make_cylinder({{"ransac", {{"max_points", 2.5}}}}), ConfigError);  // a type
  EXPECT_EQ(
      testing::config_error("primitives: [cylinder]\ncylinder:\n  ransac:\n    max_points: -1\n",
                            cylinder_descriptor()),
      "`cylinder.ransac.max_points`: expected an integer >= 0 and <= 1000000, got -1, at "
      "deploy.yaml:4");
}

// The plugin's RANSAC inlier count (cylinder_fit.cpp) must count exactly what PCL's does, or
// the fits would change with the speed-up: noisy normals (about 5 deg) so that many points sit
// near the normal term's limit, hypotheses around the truth (where the decisions are close) and
// far from it, and the normal weights 0, 0.01, 0.1 (the default) and 1.
TEST(CylinderRansacCount, CountsExactlyWhatPclCounts) {
  SampleOptions o;
  o.noise = 0.001;
  o.seed = 11;
  const Cluster c = sample_cylinder({0.0, 0.0, 0.06}, Eigen::Vector3d::UnitZ(), 0.035, 0.12, o);
  std::mt19937 rng(3);
  std::normal_distribution<double> tilt(0.0, 0.08);  // rad per component
  std::vector<Eigen::Vector3d> normals;
  for (const Eigen::Vector3d& p : c.points) {
    const Eigen::Vector3d radial(p.x(), p.y(), 0.0);
    normals.push_back(
        (radial.normalized() + Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng))).normalized());
  }
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<float>> hypotheses;
  for (int k = 0; k < 200; ++k) {
    const double spread = k < 100 ? 0.02 : 1.0;  // near the truth, then anywhere
    const Eigen::Vector3d point(0.01 * spread * u(rng), 0.01 * spread * u(rng), 0.06 * u(rng));
    const Eigen::Vector3d axis =
        (Eigen::Vector3d::UnitZ() + spread * Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
    const double radius = 0.035 + 0.004 * spread * u(rng);
    hypotheses.push_back({static_cast<float>(point.x()), static_cast<float>(point.y()),
                          static_cast<float>(point.z()), static_cast<float>(axis.x()),
                          static_cast<float>(axis.y()), static_cast<float>(axis.z()),
                          static_cast<float>(radius)});
  }
  for (const double weight : {0.0, 0.01, 0.1, 1.0}) {
    std::vector<std::size_t> counts;
    EXPECT_TRUE(cylinder_detail::fast_count_matches_pcl(c.points, normals, hypotheses, weight,
                                                        0.005, &counts))
        << "normal weight " << weight;
    // Not vacuous: near the truth many points count (at weight 1 only near-perfect normals).
    const std::size_t best = *std::max_element(counts.begin(), counts.end());
    EXPECT_GT(best, weight < 1.0 ? c.points.size() / 10 : 0u) << "normal weight " << weight;
    // RANSAC's bounded count: the same decisions in the given order and in reverse (the best
    // found last), and not vacuous: some counts are left unfinished.
    for (const bool reversed : {false, true}) {
      auto order = hypotheses;
      if (reversed) std::reverse(order.begin(), order.end());
      std::size_t unfinished = 0;
      EXPECT_TRUE(cylinder_detail::bounded_count_keeps_ransac_decisions(c.points, normals, order,
                                                                        weight, 0.005, &unfinished))
          << "normal weight " << weight << (reversed ? ", reversed" : "");
      if (weight < 1.0) {
        EXPECT_GT(unfinished, 0u) << "normal weight " << weight;
      }
    }
  }
}

// The residuals of the LM refinement (cylinder_residuals.h): their analytic derivatives over the
// chart against central differences (h = 1e-7: they err by about 1e-8 here, rounding / h
// dominating), away from the chart's start, on points inside and outside the Huber scale, with
// the radius free and fixed; the padding rows are zero.
TEST(CylinderResidualsTest, JacobianMatchesFiniteDifferences) {
  const std::vector<Eigen::Vector3d> points = {
      {0.036, 0.0, 0.02}, {-0.02, 0.03, 0.09}, {0.0, -0.05, 0.0}, {0.01, 0.0, 0.04}};
  const std::vector<int> indices = {0, 1, 2, 3};
  const double huber = 0.005;
  const cylinder_detail::CylinderChart chart({0.001, -0.002, 0.01},
                                             Eigen::Vector3d(0.05, -0.02, 1.0).normalized());
  const cylinder_detail::CylinderResiduals<true> free_radius(chart, points, indices, huber, 6);
  const std::vector<double> r = testing::expect_jacobian_matches_central_differences(
      free_radius, {0.002, -0.001, 0.03, -0.05, 0.035});
  ASSERT_EQ(r.size(), 6u);
  // Points 2 and 3 lie beyond the Huber scale: their residuals are the robust ones.
  EXPECT_GT(std::abs(r[2]), huber);
  EXPECT_GT(std::abs(r[3]), huber);
  EXPECT_EQ(r[4], 0.0);
  EXPECT_EQ(r[5], 0.0);
  // Point 0's unrobustified residual, from the chart's cylinder.
  const double x[5] = {0.002, -0.001, 0.03, -0.05, 0.035};
  const Eigen::Vector3d a = chart.direction(x).normalized();
  const Eigen::Vector3d d = points[0] - chart.point(x);
  EXPECT_NEAR(r[0], (d - d.dot(a) * a).norm() - 0.035, 1e-12);

  const cylinder_detail::CylinderResiduals<false> fixed_radius(chart, points, indices, huber, 4,
                                                               0.035);
  const std::vector<double> rf = testing::expect_jacobian_matches_central_differences(
      fixed_radius, {0.002, -0.001, 0.03, -0.05});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rf[i], r[i]) << i;
}

// The chart's start is the cylinder it was made from, and it reaches the axes around it.
TEST(CylinderResidualsTest, ChartStartsAtItsCylinder) {
  const Eigen::Vector3d c0(0.1, 0.2, 0.3), a0 = Eigen::Vector3d(1, 2, 3).normalized();
  const cylinder_detail::CylinderChart chart(c0, a0);
  const double zero[4] = {0, 0, 0, 0};
  EXPECT_EQ(chart.point(zero), c0);
  EXPECT_NEAR((chart.direction(zero).normalized() - a0).norm(), 0.0, 1e-15);
  EXPECT_NEAR(chart.b1.dot(a0), 0.0, 1e-15);
  EXPECT_NEAR(chart.b2.dot(a0), 0.0, 1e-15);
  EXPECT_NEAR(chart.b1.dot(chart.b2), 0.0, 1e-15);
  // An axis 60 deg from a0 is x2 = tan(60 deg) along b1.
  const double tilted[4] = {0, 0, std::tan(M_PI / 3), 0};
  EXPECT_NEAR(std::acos(chart.direction(tilted).normalized().dot(a0)), M_PI / 3, 1e-12);
}

// A can wider than radius_max: the free LM's radius leaves the bounds, so the refinement is the
// axis' solve with the radius fixed at the bound: the radius is radius_max exactly, and the axis
// still upright within the parameter tests' tolerance.
TEST(CylinderFitBounds, RadiusStaysWithinConfiguredBounds) {
  const auto cylinder = make_cylinder({{"radius_max", 0.045}, {"min_inlier_ratio", 0.01}});
  const Cluster c = sample_cylinder({0.0, 0.0, 0.06}, Eigen::Vector3d::UnitZ(), 0.05, 0.12);
  const FitResult fit = cylinder->fit(c, FitContext{});
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  EXPECT_EQ(fit.model.scalar("radius"), 0.045);
  const double tilt = angle_deg(fit.model.vec3("axis"), Eigen::Vector3d::UnitZ());
  std::printf("radius %.1f mm, axis %.2f deg from the true one\n", 1e3 * fit.model.scalar("radius"),
              tilt);
  EXPECT_LE(tilt, kAxisTolDeg);
}

TEST_F(CylinderTest, SuppliedNormalsAreUsed) {
  // Exact normals from the ground truth: radial on the wall, along the axis on the caps.
  const double r = 0.034, h = 0.12;
  const Eigen::Vector3d center(0, 0, h / 2);
  Cluster c = sample_cylinder(center, Eigen::Vector3d::UnitZ(), r, h);
  for (const Eigen::Vector3d& p : c.points) {
    const Eigen::Vector3d d = p - center;
    const Eigen::Vector3d radial(d.x(), d.y(), 0.0);
    c.normals.push_back(radial.norm() > r - 0.0015 ? radial.normalized()
                                                   : Eigen::Vector3d(0, 0, d.z() > 0 ? 1 : -1));
  }
  const FitResult fit = cylinder->fit(c, context);
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  EXPECT_NEAR(fit.model.scalar("radius"), r, kRadiusTol);
  EXPECT_LE(angle_deg(fit.model.vec3("axis"), Eigen::Vector3d::UnitZ()), kAxisTolDeg);
}

TEST(CylinderConfig, SchemaDefaultsMatchOptions) {
  const nlohmann::json schema_doc = nlohmann::json::parse(cylinder_schema());
  valijson::Schema schema;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema_doc);
  parser.populateSchema(schema_adapter, schema);
  valijson::Validator validator;
  const nlohmann::json defaults = cylinder_defaults();
  valijson::adapters::NlohmannJsonAdapter doc(defaults);
  EXPECT_TRUE(validator.validate(schema, doc, nullptr)) << defaults.dump();
  const nlohmann::json bad = {{"radius_max", -1}};
  valijson::adapters::NlohmannJsonAdapter bad_doc(bad);
  EXPECT_FALSE(validator.validate(schema, bad_doc, nullptr));
  const nlohmann::json unknown = {{"radius", 0.1}};
  valijson::adapters::NlohmannJsonAdapter unknown_doc(unknown);
  EXPECT_FALSE(validator.validate(schema, unknown_doc, nullptr));  // additionalProperties false

  // The schema's defaults are the options' defaults (one set of numbers, two spellings).
  const CylinderOptions from_schema = cylinder_options(defaults);
  const CylinderOptions d;
  EXPECT_EQ(from_schema.band.lo, d.band.lo);
  EXPECT_EQ(from_schema.band.hi, d.band.hi);
  EXPECT_EQ(from_schema.radius_min, d.radius_min);
  EXPECT_EQ(from_schema.radius_max, d.radius_max);
  EXPECT_EQ(from_schema.distance_threshold, d.distance_threshold);
  EXPECT_EQ(from_schema.normal_distance_weight, d.normal_distance_weight);
  EXPECT_EQ(from_schema.max_iterations, d.max_iterations);
  EXPECT_EQ(from_schema.min_normal_angle_deg, d.min_normal_angle_deg);
  EXPECT_EQ(from_schema.max_radius_mismatch, d.max_radius_mismatch);
  EXPECT_EQ(from_schema.max_points, d.max_points);
  EXPECT_EQ(from_schema.min_inlier_ratio, d.min_inlier_ratio);
  EXPECT_EQ(from_schema.min_arc_deg, d.min_arc_deg);
  EXPECT_EQ(from_schema.normal_neighbors, d.normal_neighbors);
  EXPECT_EQ(from_schema.upright_max_tilt_deg, d.upright_max_tilt_deg);
  EXPECT_EQ(from_schema.protrusion.min_gap, d.protrusion.min_gap);
  EXPECT_EQ(from_schema.protrusion.max_reach, d.protrusion.max_reach);
  EXPECT_EQ(from_schema.protrusion.cluster_tolerance, d.protrusion.cluster_tolerance);
  EXPECT_EQ(from_schema.protrusion.min_points, d.protrusion.min_points);
  // The paper's values (Table I band) and the brief's.
  EXPECT_EQ(d.band.lo, 0.10);
  EXPECT_EQ(d.band.hi, 0.40);
}

// The rules between keys, and a value of the wrong type, are the factory's; the ranges are the
// schema's, refused where the subtree is loaded (with the file and line).
TEST(CylinderConfig, BadValuesThrowConfigError) {
  const nlohmann::json bad[] = {
      {{"radius_min", 0.2}},    // above radius_max
      {{"radius_max", "big"}},  // type
      {{"band", {0.5, 0.2}}},   // lo > hi
      {{"protrusion", {{"min_gap", 0.1}, {"max_reach", 0.05}}}},
      {{"protrusion", 3}},
  };
  for (const nlohmann::json& j : bad) {
    try {
      make_cylinder(j);
      ADD_FAILURE() << "accepted " << j.dump();
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("`cylinder."), std::string::npos) << e.what();
    }
  }
  const std::string head = "primitives: [cylinder]\ncylinder:\n";
  EXPECT_EQ(
      testing::config_error(head + "  ransac:\n    max_iterations: 0\n", cylinder_descriptor()),
      "`cylinder.ransac.max_iterations`: expected an integer >= 1 and <= 1000000, got 0, at "
      "deploy.yaml:4");
  EXPECT_EQ(testing::config_error(head + "  ransac:\n    normal_distance_weight: 2\n",
                                  cylinder_descriptor()),
            "`cylinder.ransac.normal_distance_weight`: expected a number >= 0 and <= 1, got 2, at "
            "deploy.yaml:4");
  EXPECT_EQ(testing::config_error(head + "  protrusion:\n    min_gap: 0.1\n    max_reach: 0.05\n",
                                  cylinder_descriptor()),
            "`cylinder.protrusion.max_reach`: expected a number > protrusion.min_gap (0.1), got "
            "0.05");
}

TEST(CylinderConfig, DescriptorAndFactory) {
  const PluginDescriptor* d = cylinder_descriptor();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->abi_version, kPluginAbiVersion);
  EXPECT_EQ(d->kind, PluginKind::kPrimitive);
  EXPECT_STREQ(d->name, "cylinder");
  ASSERT_NE(d->make_primitive, nullptr);
  EXPECT_NO_THROW(nlohmann::json::parse(d->config_schema));
  const auto p = d->make_primitive(cylinder_defaults({{"band", {0.1, 0.5}}}));
  EXPECT_EQ(p->type(), "cylinder");
  EXPECT_EQ(p->band().lo, 0.1);
  EXPECT_EQ(p->band().hi, 0.5);
}

// The built module through the registry: the path a deployment takes.
TEST(CylinderConfig, LoadsAsPlugin) {
  const std::string dir = std::string(PRIMGRASP_BINARY_DIR) + "/lib/primgrasp/plugins";
  if (!std::filesystem::exists(dir + "/pg_primitive_cylinder.so")) {
    GTEST_SKIP() << "pg_primitive_cylinder.so not built in " << dir;
  }
  PluginRegistry registry;
  registry.add_search_path(dir);
  const PluginInfo info = registry.find(PluginKind::kPrimitive, "cylinder");
  EXPECT_EQ(info.name, "cylinder");
  const std::shared_ptr<Primitive> p = registry.create_primitive("cylinder", cylinder_defaults());
  ASSERT_NE(p, nullptr);
  const Cluster c = sample_cylinder({0, 0, 0.06}, Eigen::Vector3d::UnitZ(), 0.034, 0.12);
  const FitResult fit = p->fit(c, FitContext{});
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  EXPECT_NEAR(fit.model.scalar("radius"), 0.034, kRadiusTol);
  const auto robot = make_parallel_gripper(nlohmann::json::object());
  const auto strategy = make_cylinder_paper(nlohmann::json::object());
  EXPECT_EQ(strategy->generate(fit.model, c, *robot).grasps.size(), 2u);  // side, top
}

}  // namespace
}  // namespace primgrasp
