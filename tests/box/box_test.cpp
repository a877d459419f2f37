// The box primitive (Sec. IV-B-3, Table IV) on synthetic 2.5D views of boxes with exact ground
// truth: planes per visible face, the oriented box, the grasps, degenerate clusters.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "box.h"
#include "box_internal.h"
#include "common/support_clearance.h"
#include "parallel_gripper.h"
#include "primgrasp/error.h"
#include "box_paper.h"
#include "primgrasp/grasp_strategy.h"
#include "plugin_config_errors.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

using testing::SampleOptions;

constexpr double kDeg = M_PI / 180.0;

// A visible face of the ground-truth box: its outward normal, the centroid and number of the
// points the sampler keeps on it (the same grid and visibility test as sample_box, no noise).
struct Face {
  Eigen::Vector3d normal, centroid, center;
  Eigen::Vector3d u, v;  // in-plane axes, half extents hu, hv
  double hu = 0, hv = 0;
  int points = 0;
};

std::vector<Face> visible_faces(const Eigen::Vector3d& center, const Eigen::Matrix3d& rotation,
                                const Eigen::Vector3d& size, const SampleOptions& o) {
  std::vector<Face> faces;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    const int n1 = std::max(2, static_cast<int>(size[a1] / o.spacing));
    const int n2 = std::max(2, static_cast<int>(size[a2] / o.spacing));
    for (int side = -1; side <= 1; side += 2) {
      Face f;
      f.normal = side * rotation.col(axis);
      f.center = center + side * size[axis] / 2 * rotation.col(axis);
      f.u = rotation.col(a1);
      f.v = rotation.col(a2);
      f.hu = size[a1] / 2;
      f.hv = size[a2] / 2;
      f.centroid.setZero();
      for (int i = 0; i <= n1; ++i) {
        for (int j = 0; j <= n2; ++j) {
          Eigen::Vector3d local = Eigen::Vector3d::Zero();
          local[axis] = side * size[axis] / 2;
          local[a1] = -size[a1] / 2 + size[a1] * i / n1;
          local[a2] = -size[a2] / 2 + size[a2] * j / n2;
          const Eigen::Vector3d p = center + rotation * local;
          if (f.normal.dot((o.view - p).normalized()) <= 0.05) continue;
          f.centroid += p;
          ++f.points;
        }
      }
      if (f.points > 0) {
        f.centroid /= f.points;
        faces.push_back(f);
      }
    }
  }
  return faces;
}

struct BoxCase {
  const char* name;
  Eigen::Vector3d size;  // full extents along the box's x, y, z
  double yaw_deg;
  double x;  // position of the centre along the base X; the box stands on z = 0
  double noise;
};

// Readable in test listings (ctest names), instead of the bytes of the struct.
void PrintTo(const BoxCase& c, std::ostream* os) {
  *os << c.name << " " << c.size.transpose() << " m, yaw " << c.yaw_deg << " deg, x " << c.x
      << " m, noise " << c.noise << " m";
}

std::string case_name(const ::testing::TestParamInfo<BoxCase>& info) {
  std::string yaw = std::to_string(static_cast<int>(info.param.yaw_deg));
  if (yaw[0] == '-') yaw = "m" + yaw.substr(1);
  return std::string(info.param.name) + "_yaw" + yaw + (info.param.x != 0.0 ? "_offset" : "");
}

struct Scene {
  Eigen::Vector3d center;
  Eigen::Matrix3d rotation;
  SampleOptions options;
  Cluster cluster;
  std::vector<Face> faces;
};

Scene make_scene(const BoxCase& c) {
  Scene s;
  s.center = {c.x, 0.0, c.size.z() / 2};
  s.rotation = testing::yaw_rotation(c.yaw_deg * kDeg);
  s.options.noise = c.noise;
  s.cluster = testing::sample_box(s.center, s.rotation, c.size, s.options);
  s.faces = visible_faces(s.center, s.rotation, c.size, s.options);
  return s;
}

std::vector<Eigen::Vector3d> plane_normals(const PrimitiveModel& m) {
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < static_cast<int>(m.scalar("num_planes")); ++i)
    out.push_back(m.vec3("plane_" + std::to_string(i) + "_normal"));
  return out;
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0));
}

class BoxViews : public ::testing::TestWithParam<BoxCase> {
 protected:
  std::unique_ptr<Primitive> box_ = make_box(nlohmann::json::object());
  std::unique_ptr<GraspStrategy> grasps_ = make_box_paper(nlohmann::json::object());
  // A MICO-like gripper: Omega = 0.17 m opens around every test box's thin side.
  std::unique_ptr<RobotAdapter> robot_ = make_parallel_gripper({{"max_opening", 0.17}});
};

// Each face holding at least 10% of the cluster (twice the plugin's 5% minimum) is found, with
// its outward normal within 3 degrees (least squares over >= hundreds of points with <= 1 mm
// noise; the residual tilt comes from the adjacent face's edge strip inside the 5 mm slab), and
// its centroid within 5 mm of the face's plane and inside its rectangle (+5 mm).
TEST_P(BoxViews, EachVisibleFaceIsAPlane) {
  const Scene s = make_scene(GetParam());
  const FitResult r = box_->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const PrimitiveModel& m = r.model;
  EXPECT_EQ(m.type, "box");
  const int k = static_cast<int>(m.scalar("num_planes"));
  ASSERT_GE(k, 1);
  const double n = static_cast<double>(s.cluster.points.size());
  for (const Face& f : s.faces) {
    if (f.points < 0.10 * n) continue;
    bool found = false;
    for (int i = 0; i < k; ++i) {
      const std::string p = "plane_" + std::to_string(i) + "_";
      if (angle(m.vec3(p + "normal"), f.normal) > 3.0 * kDeg) continue;
      found = true;
      const Eigen::Vector3d d = m.vec3(p + "centroid") - f.center;
      EXPECT_LT(std::abs(d.dot(f.normal)), 0.005) << "plane " << i;
      EXPECT_LT(std::abs(d.dot(f.u)), f.hu + 0.005) << "plane " << i;
      EXPECT_LT(std::abs(d.dot(f.v)), f.hv + 0.005) << "plane " << i;
    }
    EXPECT_TRUE(found) << "face with normal " << f.normal.transpose() << " (" << f.points
                       << " points) not found";
  }
  // And no plane that is not a face: every normal within 3 degrees of a visible face's.
  for (const Eigen::Vector3d& nrm : plane_normals(m)) {
    double best = M_PI;
    for (const Face& f : s.faces) best = std::min(best, angle(nrm, f.normal));
    EXPECT_LT(best, 3.0 * kDeg) << "spurious plane with normal " << nrm.transpose();
  }
  // Parameters as documented: unit v0 _|_ v1, RMSE of the order of the sensor noise.
  EXPECT_NEAR(m.vec3("v0").norm(), 1.0, 1e-9);
  EXPECT_NEAR(m.vec3("v1").norm(), 1.0, 1e-9);
  EXPECT_NEAR(m.vec3("v0").dot(m.vec3("v1")), 0.0, 1e-9);
  EXPECT_LT(m.rmse, 3.0 * GetParam().noise);
  EXPECT_GE(m.inliers.size(), 0.9 * n);  // rho = 10%
}

// The oriented box holds every point, and is tight: the true box (grown by 3 sigma of noise on
// each side) also bounds the points, so the (approximately) optimal box is no larger (+5% for
// CGAL's approximate optimum); the hull of the visible faces (front + top span at least half
// the box) bounds it from below. Its extents are not the box's: the tightest boxes of a 2.5D
// view are not unique (docs/primitives-box.md).
TEST_P(BoxViews, OrientedBoxIsTight) {
  const BoxCase& c = GetParam();
  const Scene s = make_scene(c);
  const FitResult r = box_->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Eigen::Vector3d ext = r.model.vec3("obb_extents");
  const Eigen::Vector3d center = r.model.vec3("obb_center");
  const std::vector<double>* axes = r.model.find("obb_axes");
  ASSERT_NE(axes, nullptr);
  ASSERT_EQ(axes->size(), 9u);
  Eigen::Matrix3d a;
  for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = (*axes)[i];
  EXPECT_LT((a * a.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-9);
  EXPECT_NEAR(a.determinant(), 1.0, 1e-9);
  for (const Eigen::Vector3d& p : s.cluster.points) {
    const Eigen::Vector3d local = a * (p - center);
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::abs(local[i]), ext[i] / 2 + 1e-9);
  }
  const double volume = ext.prod();
  const double grown = (c.size + Eigen::Vector3d::Constant(6 * c.noise)).prod();
  EXPECT_LE(volume, 1.05 * grown);
  EXPECT_GE(volume, 0.5 * c.size.prod());
}

// The oriented box is the true box: it has a face on the largest fitted plane, whose normal is
// within 1 degree of the face's on these views (docs/primitives-box.md; EachVisibleFaceIsAPlane
// asserts a looser 3), and the other two axes follow from the projected outline, so every axis
// is within 1 degree of a true axis. Each extent is the true size plus the noise at both ends
// (the extreme points of thousands of samples lie within 4 sigma) plus what a 1 degree tilt adds
// across the box's largest size (sin 1 deg * max size); the centre is within half of that.
// CGAL's optimal box was 10-45 degrees off on views like these (the tightest box of a 2.5D view
// is not unique).
TEST_P(BoxViews, OrientedBoxIsTheTrueBox) {
  const BoxCase& c = GetParam();
  const Scene s = make_scene(c);
  const FitResult r = box_->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const Eigen::Vector3d ext = r.model.vec3("obb_extents");
  const std::vector<double>* axes = r.model.find("obb_axes");
  ASSERT_NE(axes, nullptr);
  const double slack = 8 * c.noise + std::sin(1 * kDeg) * c.size.maxCoeff();
  double worst_angle = 0, worst_extent = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d row((*axes)[3 * i], (*axes)[3 * i + 1], (*axes)[3 * i + 2]);
    int best = 0;
    for (int j = 1; j < 3; ++j)
      if (std::abs(row.dot(s.rotation.col(j))) > std::abs(row.dot(s.rotation.col(best)))) best = j;
    const double a = std::acos(std::min(1.0, std::abs(row.dot(s.rotation.col(best)))));
    worst_angle = std::max(worst_angle, a);
    worst_extent = std::max(worst_extent, std::abs(ext[i] - c.size[best]));
    EXPECT_LT(a, 1 * kDeg) << "axis " << i;
    EXPECT_NEAR(ext[i], c.size[best], slack) << "axis " << i;
  }
  EXPECT_LT((r.model.vec3("obb_center") - s.center).norm(), slack / 2);
  std::printf("[obb] %s yaw %.0f x %.2f: worst axis %.2f deg, worst extent %.1f mm (slack %.1f)\n",
              c.name, c.yaw_deg, c.x, worst_angle / kDeg, 1000 * worst_extent, 1000 * slack);
}

// A compared fit completed later (Primitive::complete) gets the box a full fit computes.
TEST_P(BoxViews, CompleteGivesTheFullFitsBox) {
  const Scene s = make_scene(GetParam());
  FitContext compared{7};
  compared.for_comparison = true;
  FitResult a = box_->fit(s.cluster, compared);
  const FitResult b = box_->fit(s.cluster, {7});
  ASSERT_TRUE(a.status.ok() && b.status.ok());
  EXPECT_EQ(a.model.find("obb_axes"), nullptr);
  ASSERT_TRUE(box_->complete(a.model, s.cluster, compared).ok());
  ASSERT_EQ(a.model.params.size(), b.model.params.size());
  for (std::size_t i = 0; i < a.model.params.size(); ++i) {
    EXPECT_EQ(a.model.params[i].name, b.model.params[i].name);
    EXPECT_EQ(a.model.params[i].values, b.model.params[i].values) << a.model.params[i].name;
  }
}

// Table IV: a Top grasp on the face along z_hat, a Side grasp on each face along +-v1;
// g_p = p_c, approach = -n_p, g1 -> g2 along v0 (orthogonalised against the approach).
TEST_P(BoxViews, GraspsFollowTableIV) {
  const BoxCase& c = GetParam();
  const Scene s = make_scene(c);
  const FitResult r = box_->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const std::vector<Grasp> grasps = grasps_->generate(r.model, s.cluster, *robot_).grasps;
  const Eigen::Vector3d v0 = r.model.vec3("v0"), v1 = r.model.vec3("v1");

  int tops = 0, sides = 0;
  std::vector<std::string> labels;
  for (const Grasp& g : grasps) {
    labels.push_back(g.label);
    const Eigen::Vector3d closing = (g.g2 - g.g1).normalized();
    EXPECT_NEAR((g.g2 - g.g1).norm(), robot_->max_opening(), 1e-9);
    const Eigen::Vector3d approach = (g.g_p_offset - g.g_p).normalized();
    EXPECT_NEAR(closing.dot(approach), 0.0, 1e-9);
    // Closing is v0 made orthogonal to the approach, unless v0 is within 30 deg of it.
    const Eigen::Vector3d v0_perp = (v0 - v0.dot(approach) * approach);
    if (v0_perp.norm() >= 0.5) {
      EXPECT_NEAR(std::abs(closing.dot(v0_perp.normalized())), 1.0, 1e-9);
    }
    // The width between the fingers is the box's extent along the closing direction (within
    // 3 mm: 3 sigma of noise on either side).
    double width = 0.0;
    for (int i = 0; i < 3; ++i) width += c.size[i] * std::abs(closing.dot(s.rotation.col(i)));
    EXPECT_NEAR(g.object_width, width, 6 * c.noise + 1e-3) << g.label;
    // g_p is the centroid of a visible face, approached against its normal; on a low box raised
    // along z until the hand clears the table (docs/primitives.md, "Clear of the table").
    const Face* face = nullptr;
    for (const Face& f : s.faces)
      if (angle(-approach, f.normal) < 3.0 * kDeg) face = &f;
    ASSERT_NE(face, nullptr) << g.label << " approaches along no face normal";
    Eigen::Vector3d off = g.g_p - face->centroid;
    const double bottom = plugin_support::hand_bottom(robot_->hand_volume(), g.pose);
    if (off.z() > 0.01 && std::abs(bottom - plugin_support::kSupportClearance) < 1e-6) off.z() = 0;
    EXPECT_LT(off.norm(), 0.01) << g.label;
    if (g.kind == GraspKind::kTop) {
      ++tops;
      EXPECT_EQ(g.label, "top");
      EXPECT_LT(angle(face->normal, Eigen::Vector3d::UnitZ()), 1e-9);
    } else {
      ++sides;
      EXPECT_EQ(g.kind, GraspKind::kSide);
      EXPECT_GE(std::abs(face->normal.dot(v1)), std::cos(25.0 * kDeg) - 0.03) << g.label;
    }
  }
  // The top face is always seen from the paper's sensor (0.75 m above the table).
  EXPECT_EQ(tops, 1);
  // A side grasp exactly where a side face (not the top) with a normal along +-v1 is seen with
  // enough points to be a plane; 2 degrees of slack for the fitted normal either way.
  const double n = static_cast<double>(s.cluster.points.size());
  int expected_sides = 0, maybe_sides = 0;
  for (const Face& f : s.faces) {
    if (f.normal.z() > 0.5 || f.points < 0.05 * n) continue;
    const double a = std::acos(std::min(1.0, std::abs(f.normal.dot(v1))));
    if (f.points >= 0.10 * n && a < 23.0 * kDeg)
      ++expected_sides;
    else if (a < 27.0 * kDeg)
      ++maybe_sides;
  }
  EXPECT_GE(sides, expected_sides);
  EXPECT_LE(sides, expected_sides + maybe_sides);
  std::sort(labels.begin(), labels.end());
  EXPECT_TRUE(std::adjacent_find(labels.begin(), labels.end()) == labels.end())
      << "two grasps with one label";
}

TEST_P(BoxViews, Deterministic) {
  const Scene s = make_scene(GetParam());
  const FitResult a = box_->fit(s.cluster, {7});
  const FitResult b = box_->fit(s.cluster, {7});
  ASSERT_TRUE(a.status.ok());
  ASSERT_TRUE(b.status.ok());
  ASSERT_EQ(a.model.params.size(), b.model.params.size());
  for (std::size_t i = 0; i < a.model.params.size(); ++i) {
    EXPECT_EQ(a.model.params[i].name, b.model.params[i].name);
    EXPECT_EQ(a.model.params[i].values, b.model.params[i].values) << a.model.params[i].name;
  }
  EXPECT_EQ(a.model.inliers, b.model.inliers);
  EXPECT_EQ(a.model.rmse, b.model.rmse);
}

// The point budget (plane.max_points, default 2000) against every point: RANSAC then sees a
// subsample, but the least squares and the inliers use every point, so the same faces come out
// (normals within 1 degree, centroids within 2 mm, as another seed gives). The oriented box's
// rectangle, found on the subsample, has the same axes within 1 degree and volume within 2%
// (its extents are over every point either way; the subsample's outline misses at most a grid
// step or two of each edge).
TEST_P(BoxViews, PointBudgetKeepsTheFaces) {
  const Scene s = make_scene(GetParam());
  const auto all_points = make_box({{"plane", {{"max_points", 0}}}});
  const FitResult a = box_->fit(s.cluster, {7});
  const FitResult b = all_points->fit(s.cluster, {7});
  ASSERT_TRUE(a.status.ok()) << a.status.message;
  ASSERT_TRUE(b.status.ok()) << b.status.message;
  const std::vector<Eigen::Vector3d> na = plane_normals(a.model), nb = plane_normals(b.model);
  ASSERT_EQ(na.size(), nb.size());
  for (std::size_t i = 0; i < na.size(); ++i) {
    const std::string c = "plane_" + std::to_string(i) + "_centroid";
    EXPECT_LE(angle(na[i], nb[i]) / kDeg, 1.0) << i;
    EXPECT_LE((a.model.vec3(c) - b.model.vec3(c)).norm(), 0.002) << i;
  }
  const double va = a.model.vec3("obb_extents").prod(), vb = b.model.vec3("obb_extents").prod();
  EXPECT_NEAR(va, vb, 0.02 * vb);
  const std::vector<double>& xa = *a.model.find("obb_axes");
  const std::vector<double>& xb = *b.model.find("obb_axes");
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d ra(xa[3 * i], xa[3 * i + 1], xa[3 * i + 2]);
    double best = 0;
    for (int j = 0; j < 3; ++j)
      best = std::max(best,
                      std::abs(ra.dot(Eigen::Vector3d(xb[3 * j], xb[3 * j + 1], xb[3 * j + 2]))));
    EXPECT_GT(best, std::cos(1.0 * kDeg)) << "axis " << i;
  }
}

// Another seed draws other RANSAC samples but, after the least-squares refinement, the same
// faces: the same number of planes, normals within 1 degree, centroids within 2 mm.
TEST_P(BoxViews, SeedOnlyChangesTheSamples) {
  const Scene s = make_scene(GetParam());
  const FitResult a = box_->fit(s.cluster, {1});
  const FitResult b = box_->fit(s.cluster, {2024});
  ASSERT_TRUE(a.status.ok());
  ASSERT_TRUE(b.status.ok());
  const int k = static_cast<int>(a.model.scalar("num_planes"));
  ASSERT_EQ(k, static_cast<int>(b.model.scalar("num_planes")));
  for (int i = 0; i < k; ++i) {
    const std::string p = "plane_" + std::to_string(i) + "_";
    bool matched = false;
    for (int j = 0; j < k; ++j) {
      const std::string q = "plane_" + std::to_string(j) + "_";
      if (angle(a.model.vec3(p + "normal"), b.model.vec3(q + "normal")) < 1.0 * kDeg &&
          (a.model.vec3(p + "centroid") - b.model.vec3(q + "centroid")).norm() < 0.002)
        matched = true;
    }
    EXPECT_TRUE(matched) << "plane " << i;
  }
}

// The paper's objects (YCB-like sizes) at its pose offsets; the offset cases put the box
// 12-25 cm to the side of the sensor, so that one of its side faces is seen as well.
const BoxCase kCases[] = {
    {"cereal", {0.19, 0.07, 0.28}, 0, 0.0, 0.0005},
    {"cereal", {0.19, 0.07, 0.28}, 0, 0.25, 0.001},
    {"cereal", {0.19, 0.07, 0.28}, 45, 0.0, 0.0005},
    {"cereal", {0.19, 0.07, 0.28}, -45, 0.0, 0.001},
    {"cereal", {0.19, 0.07, 0.28}, 90, 0.0, 0.0005},
    {"sugar", {0.09, 0.05, 0.176}, 0, 0.12, 0.0005},
    {"sugar", {0.09, 0.05, 0.176}, 45, 0.0, 0.001},
    {"sugar", {0.09, 0.05, 0.176}, -45, 0.0, 0.0005},
    {"sugar", {0.09, 0.05, 0.176}, 90, 0.0, 0.001},
    {"gelatin", {0.09, 0.07, 0.03}, 0, 0.0, 0.0005},
    {"gelatin", {0.09, 0.07, 0.03}, 45, 0.0, 0.001},
    {"gelatin", {0.09, 0.07, 0.03}, -45, 0.0, 0.0005},
    {"gelatin", {0.09, 0.07, 0.03}, 90, 0.0, 0.001},
};
INSTANTIATE_TEST_SUITE_P(PaperBoxes, BoxViews, ::testing::ValuesIn(kCases), case_name);

// A flat box (gelatin, 3 cm tall) on the table: the default top grasp rises until the fingertips
// clear the table (docs/primitives.md, "Clear of the table"); clear_support: false keeps Table
// IV's g_p at the top face's centroid, with the tips below the table.
TEST(BoxTableIV, ClearSupportOffKeepsTheTopFacesCentroid) {
  const BoxCase c{"gelatin", {0.09, 0.07, 0.03}, 0, 0.0, 0.0005};
  const Scene s = make_scene(c);
  auto robot = make_parallel_gripper(nlohmann::json::object());
  auto top_of = [&](const nlohmann::json& config) {
    auto box = make_box(nlohmann::json::object());
    const FitResult r = box->fit(s.cluster, {});
    EXPECT_TRUE(r.status.ok()) << r.status.message;
    for (const Grasp& g : make_box_paper(config)->generate(r.model, s.cluster, *robot).grasps) {
      if (g.label == "top") return g;
    }
    ADD_FAILURE() << "no top grasp";
    return Grasp{};
  };
  const Grasp paper = top_of({{"clear_support", false}});
  const Grasp raised = top_of(nlohmann::json::object());
  EXPECT_NEAR(paper.g_p.z(), 0.03, 0.003);
  EXPECT_LT(plugin_support::hand_bottom(robot->hand_volume(), paper.pose), 0.0);
  EXPECT_NEAR(plugin_support::hand_bottom(robot->hand_volume(), raised.pose),
              plugin_support::kSupportClearance, 1e-6);
  EXPECT_NEAR(raised.g_p.x(), paper.g_p.x(), 1e-9);  // only up
  EXPECT_NEAR(raised.g_p.y(), paper.g_p.y(), 1e-9);
  EXPECT_THROW(make_box_paper({{"clear_support", "no"}}), ConfigError);
}

// The cereal box upright, 25 cm to the side: PCA gives v0 near its depth and v1 near its width
// (within 15 degrees: the visible side face tilts them by 10, docs/primitives-box.md); Table IV
// then puts a Side grasp on the seen side face (normal -X) and the Top grasp on the top face,
// both closing near the 7 cm depth.
TEST(BoxTableIV, CerealBoxSideAndTop) {
  const BoxCase c{"cereal", {0.19, 0.07, 0.28}, 0, 0.25, 0.0005};
  const Scene s = make_scene(c);
  auto box = make_box({});
  auto robot = make_parallel_gripper({{"max_opening", 0.17}});
  const FitResult r = box->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_GT(std::abs(r.model.vec3("v0").y()), std::cos(15 * kDeg));
  EXPECT_GT(std::abs(r.model.vec3("v1").x()), std::cos(15 * kDeg));
  const std::vector<Grasp> grasps = make_box_paper({})->generate(r.model, s.cluster, *robot).grasps;
  ASSERT_EQ(grasps.size(), 2u);
  for (const Grasp& g : grasps) {
    const Eigen::Vector3d closing = (g.g2 - g.g1).normalized();
    EXPECT_GT(std::abs(closing.y()), std::cos(15 * kDeg)) << g.label;
    EXPECT_TRUE(g.fits_gripper);
  }
  const Grasp& side = grasps[0].label == "side" ? grasps[0] : grasps[1];
  const Grasp& top = grasps[0].label == "top" ? grasps[0] : grasps[1];
  ASSERT_EQ(side.label, "side");
  ASSERT_EQ(top.label, "top");
  // The side face at x = 0.25 - 0.095, approached along +X; the top face at z = 0.28.
  EXPECT_NEAR(side.g_p.x(), 0.155, 0.003);
  EXPECT_NEAR(side.g_p.z(), 0.14, 0.01);
  EXPECT_GT((side.g_p_offset - side.g_p).normalized().x(), std::cos(3 * kDeg));
  EXPECT_NEAR(top.g_p.z(), 0.28, 0.003);
  EXPECT_NEAR(top.g_p.x(), 0.25, 0.01);
  EXPECT_LT((top.g_p_offset - top.g_p).normalized().z(), -std::cos(3 * kDeg));
}

// Two opposite faces along v1 (a sheet of each, as when both sides of a box are seen) give
// side_left (the face toward -X) and side_right.
TEST(BoxTableIV, OppositeFacesAreLeftAndRight) {
  PrimitiveModel m;
  m.type = "box";
  m.set("centroid", Eigen::Vector3d(0, 0, 0.1));
  m.set("v0", Eigen::Vector3d(0, 1, 0));
  m.set("v1", Eigen::Vector3d(1, 0, 0));
  m.set("obb_center", Eigen::Vector3d(0, 0, 0.1));
  m.set("obb_axes", std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.set("obb_extents", Eigen::Vector3d(0.1, 0.05, 0.2));
  m.set("num_planes", std::vector<double>{3});
  m.set("plane_0_centroid", Eigen::Vector3d(0.05, 0, 0.1));
  m.set("plane_0_normal", Eigen::Vector3d(1, 0, 0));
  m.set("plane_0_points", std::vector<double>{500});
  m.set("plane_1_centroid", Eigen::Vector3d(-0.05, 0, 0.1));
  m.set("plane_1_normal", Eigen::Vector3d(-1, 0, 0));
  m.set("plane_1_points", std::vector<double>{400});
  m.set("plane_2_centroid", Eigen::Vector3d(0, 0.025, 0.1));  // front: along v0, no grasp
  m.set("plane_2_normal", Eigen::Vector3d(0, 1, 0));
  m.set("plane_2_points", std::vector<double>{900});
  auto box = make_box({});
  auto robot = make_parallel_gripper({{"max_opening", 0.17}});
  const GraspSet set = make_box_paper({})->generate(m, Cluster{}, *robot);
  const std::vector<Grasp>& grasps = set.grasps;
  // No face points up: the Top group is missing, and says so.
  ASSERT_EQ(set.missing.size(), 1u);
  EXPECT_EQ(set.missing[0].label, "top");
  EXPECT_EQ(set.missing[0].reason, MissingGraspReason::kFaceNotFound);
  EXPECT_NE(set.missing[0].message.find("of +Z (3 faces fitted)"), std::string::npos)
      << set.missing[0].message;
  ASSERT_EQ(grasps.size(), 2u);
  EXPECT_EQ(grasps[0].label, "side_left");
  EXPECT_NEAR(grasps[0].g_p.x(), -0.05, 1e-12);
  EXPECT_EQ(grasps[1].label, "side_right");
  EXPECT_NEAR(grasps[1].g_p.x(), 0.05, 1e-12);
  for (const Grasp& g : grasps) EXPECT_NEAR(g.object_width, 0.05, 1e-12);
  // A model without the documented parameters gives no grasp rather than a crash.
  EXPECT_TRUE(make_box_paper({})->generate(PrimitiveModel{}, Cluster{}, *robot).grasps.empty());
}

// A flat box seen from above has v0 ~ z_hat: the Top grasp cannot close along v0 and closes
// along v1 (the next thinnest direction) instead.
TEST(BoxTableIV, FlatBoxTopGraspClosesAcrossItsWidth) {
  const Scene s = make_scene({"flat", {0.20, 0.12, 0.02}, 0, 0.0, 0.0005});
  auto box = make_box({});
  auto robot = make_parallel_gripper({{"max_opening", 0.17}});
  const FitResult r = box->fit(s.cluster, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_GT(std::abs(r.model.vec3("v0").z()), std::cos(30 * kDeg));
  const std::vector<Grasp> grasps = make_box_paper({})->generate(r.model, s.cluster, *robot).grasps;
  const auto top =
      std::find_if(grasps.begin(), grasps.end(), [](const Grasp& g) { return g.label == "top"; });
  ASSERT_NE(top, grasps.end());
  const Eigen::Vector3d closing = (top->g2 - top->g1).normalized();
  EXPECT_GT(std::abs(closing.y()), std::cos(5 * kDeg));
  EXPECT_NEAR(top->object_width, 0.12, 0.005);
}

// Noiseless faces of a box turned about an oblique axis, its largest face's normal given
// exactly: the rectangle of the projection is exact (rotating calipers), so are the axes and
// the extents (to rounding). A normal that is not finite falls back to CGAL's box, which still
// holds every point and is no smaller than the box's own volume.
TEST(BoxOrientedBox, ExactOnANoiselessBoxAndCgalFallback) {
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d size(0.19, 0.07, 0.28), center(0.1, -0.2, 0.3);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 19; ++i)  // the 19 x 28 face at local y = +0.035 and the 19 x 7 top
    for (int j = 0; j <= 28; ++j)
      pts.push_back(center + rot * Eigen::Vector3d(-0.095 + 0.01 * i, 0.035, -0.14 + 0.01 * j));
  for (int i = 0; i <= 19; ++i)
    for (int j = 0; j <= 7; ++j)
      pts.push_back(center + rot * Eigen::Vector3d(-0.095 + 0.01 * i, -0.035 + 0.01 * j, 0.14));
  box::OrientedBox b;
  ASSERT_TRUE(box::oriented_box(pts, 0, rot.col(1), 0, b).ok());
  // Rows by decreasing extent: the box's z (0.28), x (0.19), y (0.07).
  const int order[3] = {2, 0, 1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::abs(b.axes.row(i).dot(rot.col(order[i]))), 1.0, 1e-12) << i;
    EXPECT_NEAR(b.extents[i], size[order[i]], 1e-12) << i;
  }
  EXPECT_NEAR((b.axes * b.axes.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-12);
  EXPECT_LT((b.center - center).norm(), 1e-12);

  box::OrientedBox f;
  ASSERT_TRUE(box::oriented_box(pts, 0, Eigen::Vector3d::Constant(kNaN), 3, f).ok());
  EXPECT_NEAR(f.axes.determinant(), 1.0, 1e-9);
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector3d local = f.axes * (p - f.center);
    for (int i = 0; i < 3; ++i) ASSERT_LE(std::abs(local[i]), f.extents[i] / 2 + 1e-9);
  }
  EXPECT_GE(f.extents.prod(), size.prod() * (1 - 1e-9));
  // Too few points: a one-line error, no box.
  const Status few = box::oriented_box({pts[0], pts[1], pts[2]}, 0, rot.col(1), 0, f);
  EXPECT_EQ(few.code, Status::Code::kDegenerate);
}

// The rectangle (CGAL's hull and rotating calipers) against brute force on 20,000 random point
// sets: every pair of points gives a direction, and the rectangle along it encloses them all,
// so the smallest of those is the optimum (one of its sides lies on a hull edge). Sets: uniform
// in a square, on the sides of a turned rectangle (ties between edges, collinear points), on a
// small integer grid (duplicates, collinear hull points), thin slivers. Exactly collinear sets
// have no rectangle. Tolerance: 1e-9 of the area, rounding of the corners' constructions.
TEST(BoxOrientedBox, RectangleMatchesBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto extents_along = [](const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& e) {
    const Eigen::Vector2d f(-e.y(), e.x());
    double lo_e = 1e300, hi_e = -1e300, lo_f = 1e300, hi_f = -1e300;
    for (const Eigen::Vector2d& p : pts) {
      lo_e = std::min(lo_e, e.dot(p)), hi_e = std::max(hi_e, e.dot(p));
      lo_f = std::min(lo_f, f.dot(p)), hi_f = std::max(hi_f, f.dot(p));
    }
    return (hi_e - lo_e) * (hi_f - lo_f);
  };
  int checked = 0, degenerate = 0;
  double worst = 0.0;  // largest relative excess of the area along e over the optimum
  for (int t = 0; t < 20000; ++t) {
    const int kind = t % 4;
    const int n = 3 + static_cast<int>(rng() % 28);
    std::vector<Eigen::Vector2d> pts;
    const double a = M_PI * unit(rng), c = std::cos(a), s = std::sin(a);
    for (int i = 0; i < n; ++i) {
      Eigen::Vector2d p(unit(rng), unit(rng));
      if (kind == 1) {  // on the sides of a 2 x 0.6 rectangle turned by a
        const double along = unit(rng);
        const int side = static_cast<int>(rng() % 4);
        p = side == 0   ? Eigen::Vector2d(along, 0.3)
            : side == 1 ? Eigen::Vector2d(along, -0.3)
            : side == 2 ? Eigen::Vector2d(1.0, 0.3 * along)
                        : Eigen::Vector2d(-1.0, 0.3 * along);
        p = Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
      } else if (kind == 2) {  // a 5 x 5 integer grid
        p = Eigen::Vector2d(static_cast<double>(rng() % 5), static_cast<double>(rng() % 5));
      } else if (kind == 3) {  // a sliver 1000 times longer than wide
        p = Eigen::Vector2d(c * p.x() - s * 1e-3 * p.y(), s * p.x() + c * 1e-3 * p.y());
      }
      pts.push_back(p);
    }
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Eigen::Vector2d d = pts[j] - pts[i];
        if (d.norm() > 0.0) best = std::min(best, extents_along(pts, d.normalized()));
      }
    Eigen::Vector2d e;
    double area = 0.0;
    const bool ok = box::min_area_rectangle(pts, e, area);
    if (!(best > 1e-12)) {  // collinear to rounding (all on one side, or on one grid line)
      if (ok) {
        EXPECT_LE(area, 1e-12) << t;
      }
      if (kind == 2) {
        EXPECT_FALSE(ok) << t;  // integers: exactly collinear, no rectangle
      }
      ++degenerate;
      continue;
    }
    ASSERT_TRUE(ok) << t << " best " << best;
    ASSERT_NEAR(e.norm(), 1.0, 1e-12) << t;
    EXPECT_NEAR(area, best, 1e-9 * best) << t;
    EXPECT_NEAR(extents_along(pts, e), best, 1e-9 * best) << t;
    worst = std::max(worst, std::abs(extents_along(pts, e) - best) / best);
    ++checked;
  }
  EXPECT_GT(checked, 19000);
  EXPECT_GT(degenerate, 10);  // the degenerate branch was taken
  std::printf("rectangle vs brute force: %d sets, %d collinear, worst relative area %.2g\n",
              checked, degenerate, worst);
  // Collinear (exactly: y = 2x on integers), a single repeated point, too few points.
  Eigen::Vector2d e;
  double area = 0.0;
  EXPECT_FALSE(box::min_area_rectangle({{0, 0}, {1, 2}, {3, 6}, {2, 4}}, e, area));
  EXPECT_FALSE(box::min_area_rectangle({{1, 1}, {1, 1}, {1, 1}}, e, area));
  EXPECT_FALSE(box::min_area_rectangle({{0, 0}, {1, 0}}, e, area));
  EXPECT_FALSE(box::min_area_rectangle({}, e, area));
}

// A single face (only the top of a box is seen): one plane, its normal toward the sensor.
TEST(BoxDegenerate, SingleFaceIsOnePlane) {
  Cluster c;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.0005);
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 40; ++j) c.points.emplace_back(0.002 * i, 0.002 * j, 0.1 + noise(rng));
  auto box = make_box({});
  const FitResult r = box->fit(c, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.model.scalar("num_planes"), 1.0);
  EXPECT_GT(r.model.vec3("plane_0_normal").z(), std::cos(2 * kDeg));
  EXPECT_EQ(r.model.inliers.size(), c.points.size());
}

TEST(BoxDegenerate, TooFewEmptyCollinearBlobNonFinite) {
  auto box = make_box({});
  auto expect_fail = [&](const Cluster& c, Status::Code code, const char* what) {
    FitResult r;
    EXPECT_NO_THROW(r = box->fit(c, {})) << what;
    EXPECT_FALSE(r.status.ok()) << what;
    EXPECT_EQ(r.status.code, code) << what << ": " << r.status.message;
    EXPECT_FALSE(r.status.message.empty()) << what;
    EXPECT_EQ(r.status.message.find('\n'), std::string::npos) << what;
  };
  expect_fail(Cluster{}, Status::Code::kDegenerate, "empty");
  Cluster few;
  for (int i = 0; i < 9; ++i) few.points.emplace_back(0.01 * i, 0.01 * (i % 3), 0.1);
  expect_fail(few, Status::Code::kDegenerate, "9 points");

  std::mt19937_64 rng(5);
  std::normal_distribution<double> mm(0.0, 0.0005);
  Cluster line;
  for (int i = 0; i < 200; ++i) line.points.emplace_back(0.001 * i, mm(rng), 0.1 + mm(rng));
  expect_fail(line, Status::Code::kDegenerate, "collinear");

  // A 3 cm Gaussian blob: any 5 mm slab holds ~13% of it, so planes are found, but six of them
  // leave far more than rho = 10% of the points unexplained.
  Cluster blob;
  std::normal_distribution<double> cm3(0.0, 0.03);
  for (int i = 0; i < 3000; ++i) blob.points.emplace_back(cm3(rng), cm3(rng), 0.2 + cm3(rng));
  expect_fail(blob, Status::Code::kNoModel, "blob");

  Cluster nan = testing::sample_box({0, 0, 0.1}, Eigen::Matrix3d::Identity(), {0.1, 0.05, 0.2});
  nan.points[10].x() = kNaN;
  expect_fail(nan, Status::Code::kInvalidInput, "non-finite");
}

TEST(BoxConfig, DefaultsSchemaAndErrors) {
  const nlohmann::json schema = nlohmann::json::parse(box_schema());
  EXPECT_EQ(schema.at("additionalProperties"), false);
  const nlohmann::json d = box_defaults();
  // Every schema default is the one box_defaults() fills in.
  for (const auto& item : schema.at("properties").items()) {
    ASSERT_TRUE(d.contains(item.key())) << item.key();
    if (item.key() == "plane") {
      for (const auto& sub : item.value().at("properties").items())
        EXPECT_EQ(d["plane"][sub.key()], sub.value().at("default")) << sub.key();
    } else {
      EXPECT_EQ(d[item.key()], item.value().at("default")) << item.key();
    }
  }
  EXPECT_DOUBLE_EQ(d["band"][0].get<double>(), 0.40);          // Table I
  EXPECT_DOUBLE_EQ(d["remaining_ratio"].get<double>(), 0.10);  // rho, Sec. IV-B-3
  auto box = make_box({{"band", {0.5, 1.0}}});
  EXPECT_DOUBLE_EQ(box->band().lo, 0.5);
  EXPECT_DOUBLE_EQ(make_box({})->band().lo, 0.40);
  EXPECT_EQ(make_box({})->type(), "box");

  // The band's lo < hi and the types: the factory.
  EXPECT_THROW(make_box({{"band", {0.9, 0.4}}}), ConfigError);
  EXPECT_THROW(make_box({{"plane", {{"max_iterations", 2.5}}}}), ConfigError);
  EXPECT_NO_THROW(make_box({{"plane", {{"max_points", 0}}}}));  // 0: every point
  // The ranges and the keys: the schema, where the subtree is loaded.
  const std::string head = "primitives: [box]\nbox:\n";
  for (const char* bad :
       {"  remaining_ratio: 0.0\n", "  direction_tolerance_deg: 50\n",
        "  plane:\n    distance_threshold: -1\n", "  plane:\n    max_points: -1\n",
        "  plane:\n    threshold: 0.01\n", "  radius: 1\n"}) {
    const std::string e = testing::config_error(head + bad, box_descriptor());
    EXPECT_EQ(e.rfind("`box.", 0), 0u) << bad << ": " << e;
    EXPECT_NE(e.find("at deploy.yaml:"), std::string::npos) << e;
  }
  try {
    make_box({{"max_planes", "six"}});
    ADD_FAILURE() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("box.max_planes"), std::string::npos) << e.what();
  }
}

TEST(BoxPlugin, Descriptor) {
  const PluginDescriptor* d = box_descriptor();
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->abi_version, kPluginAbiVersion);
  EXPECT_EQ(d->kind, PluginKind::kPrimitive);
  EXPECT_STREQ(d->name, "box");
  EXPECT_STREQ(d->config_schema, box_schema());
  ASSERT_NE(d->make_primitive, nullptr);
  EXPECT_EQ(d->make_primitive(nlohmann::json::object())->type(), "box");
}

}  // namespace
}  // namespace primgrasp
