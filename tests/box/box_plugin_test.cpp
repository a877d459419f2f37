// The box plugin through the core: loaded from pg_primitive_box.so by the registry, configured
// from YAML against its own schema.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "primgrasp/config.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

const std::string kPluginDir = std::string(PRIMGRASP_BINARY_DIR) + "/lib/primgrasp/plugins";

TEST(BoxPluginModule, LoadsAndFits) {
  const PluginInfo info = PluginRegistry::inspect(kPluginDir + "/pg_primitive_box.so");
  EXPECT_EQ(info.kind, PluginKind::kPrimitive);
  EXPECT_EQ(info.name, "box");
  EXPECT_EQ(info.abi_version, kPluginAbiVersion);

  PluginRegistry registry;
  registry.add_search_path(kPluginDir);
  const DeploymentConfig config = load_config_string(
      "primitives: [box]\nbox:\n  plane:\n    distance_threshold: 0.004\n", "box.yaml", registry);
  const nlohmann::json& sub = config.plugin_configs.at("box");
  // The schema's defaults are filled in around the one key given.
  EXPECT_DOUBLE_EQ(sub.at("plane").at("distance_threshold").get<double>(), 0.004);
  EXPECT_EQ(sub.at("plane").at("max_iterations").get<int>(), 1000);
  EXPECT_DOUBLE_EQ(sub.at("remaining_ratio").get<double>(), 0.10);

  const std::shared_ptr<Primitive> box = registry.create_primitive("box", sub);
  EXPECT_DOUBLE_EQ(box->band().lo, 0.40);
  const Cluster c =
      testing::sample_box({0.0, 0.0, 0.088}, testing::yaw_rotation(M_PI / 4), {0.09, 0.05, 0.176});
  const FitResult r = box->fit(c, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_EQ(r.model.type, "box");
  EXPECT_EQ(r.model.scalar("num_planes"), 3.0);  // front, side and top faces
}

TEST(BoxPluginModule, SchemaRejectsUnknownAndBadKeys) {
  PluginRegistry registry;
  registry.add_search_path(kPluginDir);
  for (const char* yaml : {"primitives: [box]\nbox:\n  radius: 0.1\n",
                           "primitives: [box]\nbox:\n  plane:\n    max_iterations: 0\n",
                           "primitives: [box]\nbox_paper:\n  direction_tolerance_deg: 60\n"}) {
    try {
      load_config_string(yaml, "bad.yaml", registry);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const ConfigError& e) {
      // The message names the box subtree.
      EXPECT_NE(std::string(e.what()).find("box"), std::string::npos) << e.what();
    }
  }
}

// A real Kinect view of a milk carton (object only, camera frame, the camera looking down). In
// the camera-axes frame (docs/frames.md) the fit must succeed, explain >= 90% of the points
// (rho), and find the two walls (the largest planes) at right angles within 10 degrees (a
// carton's slightly bulged faces, Kinect depth noise ~2 mm). A carton is not a box: its gable
// roof is a slanted face, which shares an edge direction with one wall and so is at right
// angles to the other -- every plane must be at right angles (within 10 deg) to some other one.
TEST(BoxRealData, MilkCartonFacesAreOrthogonal) {
  const std::string path = std::string(PRIMGRASP_SHARED_DATA_DIR) + "/scenes/pcl/milk_color.pcd";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "missing " << path;
  const PointCloud cloud = load_cloud(path);
  Cluster c;
  for (const Eigen::Vector3f& p : cloud.points) {
    if (!p.allFinite()) continue;
    c.points.emplace_back(-p.x(), -p.z(),
                          -p.y());  // camera axes: X = -X_cam, Y = -Z_cam, Z = -Y_cam
  }
  ASSERT_GT(c.points.size(), 1000u);
  auto registry = std::make_unique<PluginRegistry>();
  registry->add_search_path(kPluginDir);
  const std::shared_ptr<Primitive> box =
      registry->create_primitive("box", nlohmann::json::object());
  const FitResult r = box->fit(c, {});
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  const int k = static_cast<int>(r.model.scalar("num_planes"));
  std::cout << "milk carton: " << c.points.size() << " points, " << k << " planes, rmse "
            << r.model.rmse * 1000 << " mm\n";
  for (int i = 0; i < k; ++i) {
    const std::string p = "plane_" + std::to_string(i) + "_";
    std::cout << "  plane " << i << ": " << r.model.scalar(p + "points") << " points, normal "
              << r.model.vec3(p + "normal").transpose() << ", centroid "
              << r.model.vec3(p + "centroid").transpose() << "\n";
  }
  ASSERT_GE(k, 2);
  EXPECT_LT(r.model.rmse, 0.005);  // below the inlier threshold
  EXPECT_GE(r.model.inliers.size(), 0.9 * c.points.size());
  auto angle_deg = [&](int i, int j) {
    const Eigen::Vector3d a = r.model.vec3("plane_" + std::to_string(i) + "_normal");
    const Eigen::Vector3d b = r.model.vec3("plane_" + std::to_string(j) + "_normal");
    return std::acos(std::min(1.0, std::abs(a.dot(b)))) * 180.0 / M_PI;
  };
  EXPECT_GT(angle_deg(0, 1), 80.0);
  for (int i = 0; i < k; ++i) {
    double best = 0.0;
    for (int j = 0; j < k; ++j)
      if (j != i) best = std::max(best, angle_deg(i, j));
    EXPECT_GT(best, 80.0) << "plane " << i << " is at right angles to no other plane";
  }
}

}  // namespace
}  // namespace primgrasp
