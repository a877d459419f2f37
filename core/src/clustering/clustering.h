// Clustering stage (Sec. III): the points above the support plane inside the workspace box,
// grouped by Euclidean cluster extraction.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "primgrasp/cloud.h"
#include "primgrasp/options.h"
#include "primgrasp/types.h"

namespace primgrasp::internal {

// Indices into `cloud` of the points that may belong to objects: finite, with base-frame x and
// y inside the workspace box, and -- when `plane.found` -- height above the plane (signed
// distance, camera frame) inside [workspace.min.z, workspace.max.z]. Without a plane there is no
// height limit (the base frame's z is then not a height above a support).
std::vector<int> workspace_points(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                                  const SupportPlane& plane, const WorkspaceOptions& workspace);
// The same into `out` (cleared first): a buffer reused across frames.
void workspace_points(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                      const SupportPlane& plane, const WorkspaceOptions& workspace,
                      std::vector<int>& out);

// Euclidean clusters of cloud[candidates] (pcl::EuclideanClusterExtraction), each a sorted
// list of input indices; ordered by decreasing size (ties: in the order of their first
// candidate). Into `clusters` (each entry's vector reused), or returned.
void euclidean_clusters(const PointCloud& cloud, const std::vector<int>& candidates,
                        const ClusteringOptions& options, std::vector<std::vector<int>>& clusters);
std::vector<std::vector<int>> euclidean_clusters(const PointCloud& cloud,
                                                 const std::vector<int>& candidates,
                                                 const ClusteringOptions& options);

}  // namespace primgrasp::internal
