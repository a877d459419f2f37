// Clustering stage (Sec. III): the points above the support plane inside the workspace box, the
// input of the segmenter plugin (primgrasp/segmenter.h) that groups them into objects.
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

}  // namespace primgrasp::internal
