#include "clustering/clustering.h"

#include <algorithm>

#include <cmath>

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
  out.reserve(cloud.size());  // at its bound once: a first frame does not regrow it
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

}  // namespace primgrasp::internal
