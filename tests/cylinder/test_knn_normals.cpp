// The cylinder's normals for a cluster without normals (knn_normals.h) against
// pcl::NormalEstimation with the same k, the estimate they replace.
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include "knn_normals.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

using cylinder_detail::knn_normals;
using cylinder_detail::KnnScratch;

std::vector<Eigen::Vector3f> pcl_normals(const std::vector<Eigen::Vector3d>& points, int k) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const Eigen::Vector3d& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                   static_cast<float>(p.z())));
  }
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(cloud);
  estimation.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimation.setKSearch(k);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  std::vector<Eigen::Vector3f> out;
  for (const pcl::Normal& n : normals) out.push_back(n.getNormalVector3fMap());
  return out;
}

// Per point the angle between the two estimates, radians; their signs compared too.
void expect_same_normals(const std::vector<Eigen::Vector3d>& points, int k) {
  const std::vector<Eigen::Vector3f> reference = pcl_normals(points, k);
  KnnScratch scratch;
  std::vector<Eigen::Vector3f> ours;
  knn_normals(points, k, scratch, ours);
  ASSERT_EQ(ours.size(), points.size());
  // PCL's closed-form 3x3 eigensolver in float against Eigen's in double: on these clusters
  // the two agree to about 1e-4 rad; a point whose k-th neighbour ties with the (k+1)-th (the
  // sampling grid makes exact ties possible) may take another neighbour and differ by more, so
  // at most 1 % of the points may, and none by more than 5 degrees.
  std::size_t far = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(ours[i].allFinite()) << i;
    ASSERT_NEAR(ours[i].norm(), 1.0f, 1e-5f) << i;
    EXPECT_GE(ours[i].dot(reference[i]), 0.0f) << "point " << i << ": opposite signs";
    const double angle = std::acos(std::min(1.0, std::abs(double{ours[i].dot(reference[i])})));
    if (angle > 1e-3) ++far;
    worst = std::max(worst, angle);
  }
  std::printf("[figures] %zu points, %zu over 1e-3 rad, worst %.2g rad\n", points.size(), far,
              worst);
  EXPECT_LE(far, points.size() / 100) << "worst " << worst << " rad";
  EXPECT_LT(worst, 5.0 * M_PI / 180.0);
}

TEST(KnnNormals, AsPclNormalEstimationOnACan) {
  testing::SampleOptions o;
  o.noise = 0.001;
  const Cluster can = testing::sample_cylinder(Eigen::Vector3d(0.05, 0.7, 0.06),
                                               Eigen::Vector3d::UnitZ(), 0.034, 0.12, o);
  ASSERT_GT(can.points.size(), 500u);
  expect_same_normals(can.points, 20);
}

TEST(KnnNormals, AsPclNormalEstimationOnABoxAndAFewPoints) {
  testing::SampleOptions o;
  o.noise = 0.0005;
  const Cluster box = testing::sample_box(Eigen::Vector3d(-0.1, 0.8, 0.05),
                                          testing::yaw_rotation(30.0 * M_PI / 180.0),
                                          Eigen::Vector3d(0.15, 0.08, 0.1), o);
  expect_same_normals(box.points, 20);
  // Fewer points than k: every point's neighbours are all the points.
  const std::vector<Eigen::Vector3d> few(box.points.begin(), box.points.begin() + 12);
  expect_same_normals(few, 11);
}

TEST(KnnNormals, FewerThanThreeNeighboursAreNaN) {
  KnnScratch scratch;
  std::vector<Eigen::Vector3f> normals;
  knn_normals({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.01, 0, 1)}, 20, scratch, normals);
  ASSERT_EQ(normals.size(), 2u);
  EXPECT_FALSE(normals[0].allFinite());
  knn_normals({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.01, 0, 1), Eigen::Vector3d(0, 0.01, 1)},
              2, scratch, normals);
  EXPECT_FALSE(normals[2].allFinite());
  knn_normals({}, 20, scratch, normals);
  EXPECT_TRUE(normals.empty());
  // Three points of a plane z = 1 seen from the origin: the normal points back at it.
  knn_normals({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.01, 0, 1), Eigen::Vector3d(0, 0.01, 1)},
              3, scratch, normals);
  for (const Eigen::Vector3f& n : normals) EXPECT_NEAR(n.z(), -1.0f, 1e-6f);
}

}  // namespace
}  // namespace primgrasp
