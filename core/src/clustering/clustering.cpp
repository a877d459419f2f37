#include "clustering/clustering.h"

#include <algorithm>

#include <cmath>

#include "primgrasp/euclidean_components.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp::internal {

std::vector<int> workspace_points(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                                  const SupportPlane& plane, const WorkspaceOptions& workspace) {
  std::vector<int> out;
  workspace_points(cloud, camera_to_base, plane, workspace, out);
  return out;
}

void workspace_points(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                      const SupportPlane& plane, const WorkspaceOptions& workspace,
                      std::vector<int>& out) {
  out.clear();
  const Eigen::Matrix3d r = camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = camera_to_base.topRightCorner<3, 1>();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& pf = cloud.points[i];
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    // The height first: it rejects the table (most of the frame) at the cost of one dot product.
    if (plane.found) {
      const double h = plane.normal.dot(p) + plane.offset;
      if (h < workspace.min.z() || h > workspace.max.z()) continue;
    }
    const Eigen::Vector2d b = r.topRows<2>() * p + t.head<2>();
    if (b.x() < workspace.min.x() || b.x() > workspace.max.x() || b.y() < workspace.min.y() ||
        b.y() > workspace.max.y()) {
      continue;
    }
    out.push_back(static_cast<int>(i));
  }
}

namespace {
// Kept per thread across frames.
struct ClusteringScratch {
  std::vector<float> xyz;
  std::vector<int> sizes, kept, slot;
  EuclideanComponents components;
};
}  // namespace

void euclidean_clusters(const PointCloud& cloud, const std::vector<int>& candidates,
                        const ClusteringOptions& options, std::vector<std::vector<int>>& clusters) {
  if (candidates.empty()) {
    clusters.clear();
    return;
  }
  // Same components as pcl::EuclideanClusterExtraction (primgrasp/euclidean_components.h),
  // without one kd-tree radius search per point.
  ClusteringScratch& s = thread_scratch<ClusteringScratch>();
  std::vector<float>& xyz = s.xyz;
  std::vector<int>& sizes = s.sizes;
  EuclideanComponents& components = s.components;
  const std::size_t n = candidates.size();
  xyz.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Vector3f>(xyz.data() + 3 * k) =
        cloud.points[static_cast<std::size_t>(candidates[k])];
  }
  const int count = components.compute(xyz.data(), n, 3, options.tolerance);
  // Components in the order of their first candidate (PCL's seed order), sizes filtered; the
  // kept ones ranked by size, largest first, ties in that order; then each filled into its
  // rank's entry (its vector reused), so nothing is moved or sorted afterwards.
  const std::vector<int>& labels = components.labels();
  sizes.assign(static_cast<std::size_t>(count), 0);
  for (std::size_t k = 0; k < n; ++k) ++sizes[static_cast<std::size_t>(labels[k])];
  std::vector<int>& kept = s.kept;
  kept.clear();
  for (int c = 0; c < count; ++c) {
    const int size = sizes[static_cast<std::size_t>(c)];
    if (size >= options.min_points && size <= options.max_points) kept.push_back(c);
  }
  std::sort(kept.begin(), kept.end(), [&](int a, int b) {
    const int na = sizes[static_cast<std::size_t>(a)], nb = sizes[static_cast<std::size_t>(b)];
    return na > nb || (na == nb && a < b);
  });
  clusters.resize(kept.size());
  std::vector<int>& slot = s.slot;  // per component: its rank in `clusters`, or -1
  slot.assign(static_cast<std::size_t>(count), -1);
  for (std::size_t r = 0; r < kept.size(); ++r) {
    const int c = kept[r];
    slot[static_cast<std::size_t>(c)] = static_cast<int>(r);
    clusters[r].clear();
    clusters[r].reserve(static_cast<std::size_t>(sizes[static_cast<std::size_t>(c)]));
  }
  for (std::size_t k = 0; k < n; ++k) {
    const int r = slot[static_cast<std::size_t>(labels[k])];
    if (r >= 0) clusters[static_cast<std::size_t>(r)].push_back(candidates[k]);  // sorted
  }
}

std::vector<std::vector<int>> euclidean_clusters(const PointCloud& cloud,
                                                 const std::vector<int>& candidates,
                                                 const ClusteringOptions& options) {
  std::vector<std::vector<int>> clusters;
  euclidean_clusters(cloud, candidates, options, clusters);
  return clusters;
}

}  // namespace primgrasp::internal
