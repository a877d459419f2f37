// Clouds cropped to a workspace box before the detector, leaving a table patch narrower than
// support_plane.min_extent or a large box's face as the largest plane: the support is still
// found (support_plane.cropped_min_extent), a box's face is not taken for it, and the objects
// come out as in the whole cloud; a whole table with a wall and the floor below it stays the
// support. Synthetic scenes from the virtual sensor, and mOSD scenes from ../shared/data
// (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/io.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"

namespace fs = std::filesystem;
using primgrasp::Detection;
using primgrasp::PointCloud;

namespace {

Eigen::Vector3d to_base(const Eigen::Matrix4d& t, const Eigen::Vector3f& p) {
  return t.topLeftCorner<3, 3>() * p.cast<double>() + t.topRightCorner<3, 1>();
}

// The finite points whose base-frame x, y lie within `margin` of the labelled objects' (labels
// >= 10) x-y bounding box: an unorganized cloud, labels kept, as a crop box before a detector
// leaves it.
PointCloud crop_around_objects(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                               double margin) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] < 10 || !cloud.points[i].allFinite()) continue;
    const Eigen::Vector2d q = to_base(camera_to_base, cloud.points[i]).head<2>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  lo.array() -= margin;
  hi.array() += margin;
  PointCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    const Eigen::Vector2d q = to_base(camera_to_base, cloud.points[i]).head<2>();
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
    out.points.push_back(cloud.points[i]);
    out.labels.push_back(cloud.labels[i]);
  }
  out.width = static_cast<std::uint32_t>(out.points.size());
  return out;
}

Detection detect(const PointCloud& cloud, const std::string& yaml = "{}\n") {
  primgrasp::PluginRegistry registry;
  const auto config = primgrasp::load_config_string(yaml, "deploy.yaml", registry);
  return primgrasp::Detector(config, registry).detect(cloud);
}

// Labelled objects (id = label / 10) matched by a detected object at IoU >= 0.5.
int objects_found(const PointCloud& cloud, const Detection& d) {
  std::map<int, std::vector<int>> objects;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] >= 10) objects[static_cast<int>(cloud.labels[i] / 10)].push_back(int(i));
  }
  std::vector<int> owner(cloud.size(), -1);
  for (std::size_t c = 0; c < d.objects.size(); ++c) {
    for (int i : d.objects[c].indices) owner[static_cast<std::size_t>(i)] = static_cast<int>(c);
  }
  int found = 0;
  for (const auto& entry : objects) {
    std::vector<int> inter(d.objects.size(), 0);
    for (int i : entry.second) {
      if (owner[static_cast<std::size_t>(i)] >= 0) ++inter[owner[static_cast<std::size_t>(i)]];
    }
    for (std::size_t c = 0; c < d.objects.size(); ++c) {
      const double uni = double(entry.second.size() + d.objects[c].indices.size()) - inter[c];
      if (inter[c] > 0.5 * uni) {
        ++found;
        break;
      }
    }
  }
  return found;
}

// The two planes agree: normals within 1 degree, offsets within 8 mm (a patch of a real table
// is not flat to better than the inlier distance, 1 cm; mOSD's crops differ by up to 6.7 mm).
bool same_plane(const primgrasp::SupportPlane& a, const primgrasp::SupportPlane& b) {
  if (!a.found || !b.found) return false;
  const double deg = std::acos(std::min(1.0, a.normal.dot(b.normal))) * 180.0 / M_PI;
  return deg < 1.0 && std::abs(a.offset - b.offset) < 0.008;
}

// A cropped cloud against its whole cloud: without the cropped search the table is not found
// (no plane, or an object's face taken for it), with it the plane is the whole cloud's and as
// many objects are found as in the whole cloud. Returns the crop's detection.
Detection expect_cropped_like_whole(const PointCloud& whole, const Detection& full,
                                    const PointCloud& cropped, const std::string& what) {
  const Detection off = detect(cropped, "support_plane: {cropped_min_extent: 0}\n");
  EXPECT_FALSE(same_plane(off.support_plane, full.support_plane))
      << what << ": the crop does not need the cropped search";
  const Detection d = detect(cropped);
  EXPECT_TRUE(same_plane(d.support_plane, full.support_plane))
      << what << ": normal " << d.support_plane.normal.transpose() << " offset "
      << d.support_plane.offset << ", whole cloud " << full.support_plane.normal.transpose()
      << " offset " << full.support_plane.offset;
  const int found = objects_found(cropped, d), whole_found = objects_found(whole, full);
  std::printf(
      "[cropped] %s: %zu of %zu points kept, plane found without the search: %s, "
      "objects found %d (whole cloud %d)\n",
      what.c_str(), cropped.size(), whole.size(), off.support_plane.found ? "yes" : "no", found,
      whole_found);
  EXPECT_EQ(found, whole_found) << what;
  return d;
}

// Synthetic scenes with Kinect noise: a box and a can 8 cm apart; one box whose top face is
// larger than the table left around it but narrower than min_extent; one box whose top face is
// wider than min_extent, the largest plane of the crop.
const char* const kTwoObjects = R"(seed: 5
sensor: {noise: kinect, look_at: [0, 0]}
table: {size: [1.2, 0.8], center: [0, 0]}
objects:
  - {type: box, size: [0.08, 0.06, 0.14], position: [-0.07, 0.0]}
  - {type: cylinder, radius: 0.035, height: 0.12, position: [0.07, 0.01]}
)";
const char* const kLargeBox = R"(seed: 6
sensor: {noise: kinect, look_at: [0, 0]}
table: {size: [1.2, 0.8], center: [0, 0]}
objects:
  - {type: box, size: [0.24, 0.20, 0.09], position: [0.0, 0.0]}
)";
const char* const kWideBox = R"(seed: 7
sensor: {noise: kinect, look_at: [0, 0]}
table: {size: [1.2, 0.8], center: [0, 0]}
objects:
  - {type: box, size: [0.34, 0.30, 0.08], position: [0.0, 0.0]}
  - {type: cylinder, radius: 0.03, height: 0.10, position: [0.0, 0.22]}
)";

struct Cropped {
  PointCloud whole, cropped;
  Detection whole_detection;
};

Cropped render_and_crop(const char* scene, double margin) {
  Cropped c;
  c.whole = primgrasp::render_scene_string(scene, "scene.yaml").cloud;
  c.whole_detection = detect(c.whole);
  c.cropped = crop_around_objects(c.whole, c.whole_detection.camera_to_base, margin);
  return c;
}

// The scene's `objects` labelled objects are found in the whole cloud and in the crop, and the
// crop gives no other cluster (the table patch is not one).
void check_synthetic(const char* scene, double margin, int objects, const std::string& what) {
  const Cropped c = render_and_crop(scene, margin);
  EXPECT_EQ(objects_found(c.whole, c.whole_detection), objects) << what << ": whole cloud";
  const Detection d = expect_cropped_like_whole(c.whole, c.whole_detection, c.cropped, what);
  EXPECT_EQ(objects_found(c.cropped, d), objects) << what;
  EXPECT_EQ(d.objects.size(), static_cast<std::size_t>(objects)) << what;
}

TEST(CroppedCloud, TablePatchNarrowerThanMinExtentIsStillTheSupport) {
  check_synthetic(kTwoObjects, 0.03, 2, "box and can");
}

TEST(CroppedCloud, BoxTopFaceLargerThanTheTablePatchIsNotTheSupport) {
  check_synthetic(kLargeBox, 0.035, 1, "large box");
}

// The box's top face (0.34 x 0.30 m) is the crop's largest plane and wider than min_extent; the
// table patch and the box's sides are seen below it.
TEST(CroppedCloud, BoxTopFaceWiderThanMinExtentIsNotTheSupport) {
  check_synthetic(kWideBox, 0.03, 2, "wide box");
}

// mOSD scenes cropped 3 cm around their labelled objects, so that the table patch is narrower
// than min_extent (boxes, occluded) or a large box's face is the largest plane (learn10, learn20):
// the same table plane and as many objects found as in the whole cloud.
TEST(CroppedCloud, MosdScenesCroppedAroundTheirObjectsKeepTheirObjects) {
  const fs::path dir = fs::path(PRIMGRASP_SHARED_DATA_DIR) / "scenes" / "mosd";
  for (const char* name :
       {"learn7.pcd", "learn9.pcd", "learn10.pcd", "learn16.pcd", "learn20.pcd", "learn30.pcd"}) {
    const fs::path file = dir / name;
    if (!fs::exists(file)) GTEST_SKIP() << "shared data missing: " << file;
    const PointCloud whole = primgrasp::load_cloud(file.string());
    const Detection full = detect(whole);
    expect_cropped_like_whole(whole, full, crop_around_objects(whole, full.camera_to_base, 0.03),
                              name);
  }
}

// A whole table (1.0 x 0.8 m) with points seen below it: a wall behind it (0.5 m from its
// centre, from 0.25 m below to 0.15 m above it) and the floor 0.72 m below, in front of the wall.
// Neither is taken for the support: the wall faces less up than the table, the floor lies
// farther below than the workspace's top (0.6 m). 5 mm grids, camera 0.7 m behind and above.
PointCloud table_with_wall_and_floor(bool wall) {
  const Eigen::Vector3d eye(0.0, -0.7, 0.7);
  const Eigen::Vector3d z = (-eye).normalized(), x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d y = z.cross(x);  // image down
  PointCloud c;
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - eye;
    c.points.emplace_back(float(q.dot(x)), float(q.dot(y)), float(q.dot(z)));
  };
  for (double u = -0.5; u < 0.5; u += 0.005) {
    for (double v = -0.4; v < 0.4; v += 0.005) add({u, v, 0.0});     // table
    for (double v = 0.37; v < 0.49; v += 0.005) add({u, v, -0.72});  // floor
    if (!wall) continue;
    for (double h = -0.25; h < 0.15; h += 0.005) add({u, 0.5, h});  // wall
  }
  c.width = static_cast<std::uint32_t>(c.points.size());
  return c;
}

TEST(CroppedCloud, WholeTableWithWallAndFloorBelowItStaysTheSupport) {
  for (bool wall : {true, false}) {
    const Detection d = detect(table_with_wall_and_floor(wall));
    ASSERT_TRUE(d.support_plane.found) << "wall " << wall;
    // The table's normal in the camera frame: base +z.
    const Eigen::Vector3d eye(0.0, -0.7, 0.7), z = (-eye).normalized();
    const Eigen::Vector3d up(0.0, z.cross(Eigen::Vector3d::UnitX()).dot(Eigen::Vector3d::UnitZ()),
                             z.dot(Eigen::Vector3d::UnitZ()));
    EXPECT_GT(d.support_plane.normal.dot(up), std::cos(M_PI / 180.0)) << "wall " << wall;
    EXPECT_NEAR(d.support_plane.offset, 0.7, 1e-3) << "wall " << wall;  // the camera's height
  }
}

}  // namespace
