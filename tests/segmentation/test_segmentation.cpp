// segment_scene on real scenes (support plane, base frame, clusters) and on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "frame/frame.h"
#include "primgrasp/config.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "euclidean_segmenter.h"
#include "segmentation/segmentation.h"

namespace fs = std::filesystem;
using primgrasp::Cluster;
using primgrasp::DeploymentConfig;
using primgrasp::InputError;
using primgrasp::PointCloud;
using primgrasp::internal::segment_scene;

namespace {

const fs::path kScenes = fs::path(PRIMGRASP_SHARED_DATA_DIR) / "scenes";

// The paper's clustering, the default segmenter (plugins/segmenters/euclidean).
const primgrasp::Segmenter& euclidean() {
  static const primgrasp::EuclideanSegmenter segmenter;
  return segmenter;
}

#define LOAD_OR_SKIP(var, rel)                                                        \
  const fs::path var##_path = kScenes / (rel);                                        \
  if (!fs::exists(var##_path)) GTEST_SKIP() << "shared data missing: " << var##_path; \
  const PointCloud var = primgrasp::load_cloud(var##_path.string())

Eigen::Vector3d extent(const Cluster& c) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& p : c.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return hi - lo;
}

void print_timings(const char* name, const primgrasp::internal::SceneSegmentation& s) {
  std::printf("[timing] %s:", name);
  for (const auto& t : s.timings) std::printf(" %s=%.1fms", t.stage.c_str(), t.ms);
  std::printf("\n");
}

void expect_well_formed(const primgrasp::internal::SceneSegmentation& s, const PointCloud& cloud) {
  for (std::size_t k = 0; k < s.clusters.size(); ++k) {
    const Cluster& c = s.clusters[k];
    EXPECT_EQ(c.id, static_cast<int>(k));
    if (k > 0) {
      EXPECT_LE(c.points.size(), s.clusters[k - 1].points.size());
    }
    ASSERT_EQ(c.indices.size(), c.points.size());
    ASSERT_EQ(c.normals.size(), c.points.size());
    const Eigen::Vector3d sensor = s.camera_to_base.topRightCorner<3, 1>();
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      ASSERT_TRUE(c.points[i].allFinite());
      ASSERT_NEAR(c.normals[i].norm(), 1.0, 1e-6);
      ASSERT_GE(c.normals[i].dot(sensor - c.points[i]), 0.0) << "normal faces the sensor";
      ASSERT_GE(c.indices[i], 0);
      ASSERT_LT(static_cast<std::size_t>(c.indices[i]), cloud.size());
    }
  }
  const std::vector<std::string> stages{"validate",   "support_plane",   "frame",
                                        "clustering", "outlier_removal", "smoothing"};
  ASSERT_EQ(s.timings.size(), stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) EXPECT_EQ(s.timings[i].stage, stages[i]);
}

Eigen::Vector3d to_base(const Eigen::Matrix4d& t, const Eigen::Vector3f& p) {
  return t.topLeftCorner<3, 3>() * p.cast<double>() + t.topRightCorner<3, 1>();
}

}  // namespace

TEST(Frame, FromPlaneIsRightHandedWithCameraAbovePlane) {
  // A camera 1.2 m above a plane, optical axis pitched 40 deg down (camera frame: y down).
  const double pitch = 40.0 * M_PI / 180.0;
  primgrasp::SupportPlane plane;
  plane.found = true;
  plane.normal = Eigen::Vector3d(0, -std::cos(pitch), -std::sin(pitch));  // "up" in camera frame
  plane.offset = 1.2;  // camera origin 1.2 m on the normal's side
  const Eigen::Matrix4d t = primgrasp::internal::frame_from_plane(plane);
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  EXPECT_NEAR((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_TRUE((r * plane.normal).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  const Eigen::Vector3d origin = t.topRightCorner<3, 1>();
  EXPECT_TRUE(origin.isApprox(Eigen::Vector3d(0, 0, 1.2), 1e-12));
  // The optical axis points away from the sensor: -Y in the base frame, and downward.
  const Eigen::Vector3d axis = r * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(axis.x(), 0.0, 1e-12);
  EXPECT_LT(axis.y(), 0.0);
  EXPECT_LT(axis.z(), 0.0);
}

TEST(Frame, CameraAxesAndModes) {
  const Eigen::Matrix4d t = primgrasp::internal::camera_axes_frame();
  const Eigen::Matrix3d r = t.topLeftCorner<3, 3>();
  EXPECT_TRUE((r * -Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((r * -Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  primgrasp::FrameOptions opt;
  primgrasp::SupportPlane none;
  EXPECT_EQ(primgrasp::internal::compute_frame(none, opt).source, "camera_axes");
  opt.has_camera_to_base = true;
  opt.camera_to_base(0, 3) = 0.5;
  const auto f = primgrasp::internal::compute_frame(none, opt);
  EXPECT_EQ(f.source, "camera_to_base");
  EXPECT_EQ(f.camera_to_base(0, 3), 0.5);
}

TEST(SegmentScene, MugSceneTableAtZeroAndMugIsOneCluster) {
  LOAD_OR_SKIP(cloud, "pcl/table_scene_mug_stereo_textured.pcd");
  const DeploymentConfig config;
  const auto s = segment_scene(cloud, config, euclidean());
  print_timings("mug", s);
  expect_well_formed(s, cloud);
  ASSERT_TRUE(s.support_plane.found);
  EXPECT_EQ(s.frame_source, "support_plane");
  // Table at z = 0: stereo noise on the table is a few mm, RANSAC's band is +-10 mm; the
  // least-squares refinement centres the band, so median |z| and mean z stay within 5 mm.
  std::vector<double> z;
  double mean = 0.0;
  for (int i : s.support_plane.inliers) {
    z.push_back(std::abs(to_base(s.camera_to_base, cloud.points[i]).z()));
    mean += to_base(s.camera_to_base, cloud.points[i]).z();
  }
  mean /= static_cast<double>(z.size());
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  std::printf("[mug] table inliers %zu, median |z| %.2f mm, mean z %.2f mm, clusters %zu\n",
              z.size(), 1e3 * z[z.size() / 2], 1e3 * mean, s.clusters.size());
  EXPECT_LT(z[z.size() / 2], 0.005);
  EXPECT_LT(std::abs(mean), 0.005);
  // The mug: measured 134 x 83 x 103 mm (x: body plus handle, y: body, z: height). Bounds of
  // +-15 mm around the mug's size: a split mug (body and handle apart) or a mug merged with the
  // table or clutter would fall outside them.
  int mugs = 0;
  for (const Cluster& c : s.clusters) {
    const Eigen::Vector3d e = extent(c);
    std::printf("[mug] cluster %d: %zu points, extent %.0f x %.0f x %.0f mm\n", c.id,
                c.points.size(), 1e3 * e.x(), 1e3 * e.y(), 1e3 * e.z());
    const double wide = std::max(e.x(), e.y()), narrow = std::min(e.x(), e.y());
    if (e.z() > 0.085 && e.z() < 0.12 && wide > 0.11 && wide < 0.15 && narrow > 0.07 &&
        narrow < 0.10) {
      ++mugs;
      EXPECT_GT(c.points.size(), 5000u) << "a 640x480 stereo view of a mug at ~0.6 m";
    }
  }
  EXPECT_EQ(mugs, 1);
}

TEST(SegmentScene, KrylonHasNoSupportPlane) {
  LOAD_OR_SKIP(cloud, "gpd/krylon.pcd");
  DeploymentConfig config;
  const auto s = segment_scene(cloud, config, euclidean());
  EXPECT_FALSE(s.support_plane.found);
  EXPECT_EQ(s.frame_source, "camera_axes");
  ASSERT_EQ(s.clusters.size(), 1u);
  expect_well_formed(s, cloud);
  // Radius outlier removal and MLS keep nearly all of a clean object scan.
  EXPECT_GT(s.clusters[0].points.size(), cloud.size() * 9 / 10);
  config.support_plane.requirement = primgrasp::SupportPlaneOptions::Requirement::kRequired;
  try {
    segment_scene(cloud, config, euclidean());
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("support plane"), std::string::npos) << e.what();
  }
}

TEST(SegmentScene, FloorSceneFindsPlaneAndObjects) {
  LOAD_OR_SKIP(cloud, "pcl/milk_cartoon_all_small_clorox.pcd");
  const auto s = segment_scene(cloud, DeploymentConfig{}, euclidean());
  print_timings("milk", s);
  ASSERT_TRUE(s.support_plane.found);
  EXPECT_EQ(s.frame_source, "support_plane");
  // Milk carton (~250 mm tall) and two bottles (~200-255 mm): three large, tall clusters.
  int tall = 0;
  for (const Cluster& c : s.clusters) {
    const Eigen::Vector3d e = extent(c);
    if (c.points.size() > 5000 && e.z() > 0.15 && e.z() < 0.30) ++tall;
  }
  EXPECT_EQ(tall, 3);
}

TEST(SegmentScene, BadInputThrowsOneLine) {
  const DeploymentConfig config;
  const auto expect_error = [&](const PointCloud& c, const std::string& needle) {
    try {
      segment_scene(c, config, euclidean());
      ADD_FAILURE() << "no InputError for " << needle;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_NE(msg.find(needle), std::string::npos) << msg;
    }
  };
  PointCloud empty;
  expect_error(empty, "empty");
  PointCloud nans;
  nans.points.assign(100, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  nans.width = 100;
  expect_error(nans, "finite");
  PointCloud inf;
  inf.points.assign(10, Eigen::Vector3f(0.1f, 0.2f, 1.0f));
  inf.points[7].y() = std::numeric_limits<float>::infinity();
  inf.width = 10;
  expect_error(inf, "point 7");
}

// mOSD: table = labels 1..9, object id = label / 10, 0 = invalid (DATA.md).
TEST(SegmentScene, MosdObjectsMatchClusters) {
  const fs::path dir = kScenes / "mosd";
  if (!fs::exists(dir)) GTEST_SKIP() << "shared data missing: " << dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  DeploymentConfig config;
  // Matching is over input indices, which MLS does not change (it only moves points and drops
  // those with < 3 neighbours, which outlier removal already dropped); skipping it keeps the
  // test fast.
  config.smoothing.enabled = false;
  const double touch = config.clustering.tolerance;
  int evaluated = 0, matched = 0;
  for (const fs::path& f : files) {
    const PointCloud cloud = primgrasp::load_cloud(f.string());
    ASSERT_EQ(cloud.labels.size(), cloud.size());
    const int number = std::stoi(f.stem().string().substr(5));
    const bool stacked = number >= 17 && number <= 24;
    const auto s = segment_scene(cloud, config, euclidean());
    // Support plane against the table labels.
    std::set<int> inl(s.support_plane.inliers.begin(), s.support_plane.inliers.end());
    std::size_t table = 0, tp = 0;
    std::map<int, std::vector<int>> objects;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const std::uint32_t l = cloud.labels[i];
      if (l >= 1 && l <= 9) {
        ++table;
        if (inl.count(static_cast<int>(i))) ++tp;
      } else if (l >= 10) {
        objects[static_cast<int>(l / 10)].push_back(static_cast<int>(i));
      }
    }
    const double precision = inl.empty() ? 0.0 : static_cast<double>(tp) / inl.size();
    const double recall = table == 0 ? 0.0 : static_cast<double>(tp) / table;
    std::printf("[mosd] %s: plane %s precision %.3f recall %.3f, %zu objects, %zu clusters\n",
                f.filename().c_str(), s.support_plane.found ? "found" : "NOT found", precision,
                recall, objects.size(), s.clusters.size());
    // Sanity only: the table is most of what the plane holds and most of the table is in it.
    EXPECT_TRUE(s.support_plane.found) << f;
    EXPECT_GT(precision, 0.5) << f;
    EXPECT_GT(recall, 0.5) << f;

    // "Touching": another object's point within the clustering tolerance (ground truth only).
    auto all = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<int> owner;
    for (const auto& [id, idx] : objects) {
      for (int i : idx) {
        const auto& p = cloud.points[i];
        all->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
        owner.push_back(id);
      }
    }
    pcl::search::KdTree<pcl::PointXYZ> tree(false);
    if (!all->empty()) tree.setInputCloud(all);
    std::set<int> touching;
    pcl::Indices nn;
    std::vector<float> d2;
    for (std::size_t k = 0; k < all->size(); ++k) {
      if (touching.count(owner[k])) continue;
      tree.radiusSearch((*all)[k], touch, nn, d2);
      for (int j : nn) {
        if (owner[j] != owner[k]) {
          touching.insert(owner[k]);
          touching.insert(owner[j]);
          break;
        }
      }
    }
    for (const auto& [id, idx] : objects) {
      // Best IoU over clusters, over input-cloud indices.
      const std::set<int> gt(idx.begin(), idx.end());
      double best = 0.0;
      for (const Cluster& c : s.clusters) {
        std::size_t inter = 0;
        for (int i : c.indices) inter += gt.count(i);
        const double iou =
            static_cast<double>(inter) / static_cast<double>(gt.size() + c.indices.size() - inter);
        best = std::max(best, iou);
      }
      // Objects below the clustering minimum cannot be a cluster by design.
      const bool small = static_cast<int>(idx.size()) < config.clustering.min_points;
      const bool counted = !stacked && !touching.count(id) && !small;
      std::printf("[mosd]   object %d: %zu points, best IoU %.3f%s%s%s\n", id, idx.size(), best,
                  stacked ? " (stacked)" : "", touching.count(id) ? " (touching)" : "",
                  small ? " (small)" : "");
      if (counted) {
        ++evaluated;
        matched += best >= 0.5 ? 1 : 0;
      }
    }
  }
  std::printf("[mosd] matched %d of %d isolated objects\n", matched, evaluated);
  ASSERT_GT(evaluated, 0);
  EXPECT_GE(matched, 0.9 * evaluated);
}
