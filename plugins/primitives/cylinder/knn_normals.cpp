#include "knn_normals.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include <Eigen/Eigenvalues>

namespace primgrasp::cylinder_detail {
namespace {

// Cells of about the distance to the k-th nearest on a surface of n points spread over the
// bounding box's largest face. The answers do not depend on the cell, only the time.
double cell_side(const std::vector<float>& xyz, std::size_t n, int k) {
  Eigen::Vector3f lo = Eigen::Map<const Eigen::Vector3f>(xyz.data()), hi = lo;
  for (std::size_t i = 1; i < n; ++i) {
    const Eigen::Map<const Eigen::Vector3f> p(xyz.data() + 3 * i);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d ext = (hi - lo).cast<double>();
  std::sort(ext.data(), ext.data() + 3);
  return std::max(std::sqrt(ext[1] * ext[2] * k / (M_PI * static_cast<double>(n))), 1e-6);
}

// The normal of the points at `knn` (relative to their first, for the precision of the sums).
Eigen::Vector3f principal_normal(const std::vector<Eigen::Vector3d>& points,
                                 const std::vector<std::pair<float, int>>& knn,
                                 const Eigen::Vector3d& at) {
  const Eigen::Vector3d origin = points[static_cast<std::size_t>(knn.front().second)];
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& [d2, j] : knn) mean += points[static_cast<std::size_t>(j)] - origin;
  mean /= static_cast<double>(knn.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& [d2, j] : knn) {
    const Eigen::Vector3d r = points[static_cast<std::size_t>(j)] - origin - mean;
    cov += r * r.transpose();
  }
  Eigen::Vector3d n =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::ComputeEigenvectors)
          .eigenvectors()
          .col(0);
  if (n.dot(-at) < 0.0) n = -n;  // toward the origin, as PCL's default viewpoint
  return n.cast<float>();
}

}  // namespace

void knn_normals(const std::vector<Eigen::Vector3d>& points, int k, KnnScratch& scratch,
                 std::vector<Eigen::Vector3f>& normals) {
  const std::size_t n = points.size();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  normals.assign(n, Eigen::Vector3f::Constant(nan));
  if (n < 3 || k < 3) return;
  scratch.xyz.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Map<Eigen::Vector3f>(scratch.xyz.data() + 3 * i) = points[i].cast<float>();
  }
  scratch.grid.build(scratch.xyz.data(), n, 3, cell_side(scratch.xyz, n, k));
  for (std::size_t i = 0; i < n; ++i) {
    scratch.grid.nearest_k(scratch.grid.point(i), k, scratch.knn);
    normals[i] = principal_normal(points, scratch.knn, points[i]);
  }
}

}  // namespace primgrasp::cylinder_detail
