// knn_normals.h -- normals of a cluster from the principal axes of each point's k nearest
// neighbours, for clusters that come without normals. Internal to the cylinder plugin.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/point_grid.h"

namespace primgrasp::cylinder_detail {

// Buffers of knn_normals, reused across calls: they allocate only to grow.
struct KnnScratch {
  std::vector<float> xyz;
  PointGrid grid;
  std::vector<std::pair<float, int>> knn;
};

// Per point of `points` (metres, any frame), into `normals` (resized to match): the unit
// eigenvector of the smallest eigenvalue of the covariance of its min(k, n) nearest points,
// itself included (PointGrid::nearest_k, a k-d tree's answers), turned so that it points toward
// the frame's origin or across it. This is what pcl::NormalEstimation computes with
// setKSearch(k) and its default viewpoint, up to rounding and points at the same distance as the
// k-th. A point with fewer than 3 neighbours (n < 3 or k < 3) gets NaN. The sign carries no
// meaning for the cylinder fit: every use of a normal there is sign-free.
void knn_normals(const std::vector<Eigen::Vector3d>& points, int k, KnnScratch& scratch,
                 std::vector<Eigen::Vector3f>& normals);

}  // namespace primgrasp::cylinder_detail
