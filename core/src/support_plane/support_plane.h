// Support plane stage (Sec. III): RANSAC plane hypotheses, least-squares refinement on the
// inliers, and an acceptance test on the inliers' count and extent.
#pragma once

#include "primgrasp/cloud.h"
#include "primgrasp/options.h"
#include "primgrasp/types.h"

namespace primgrasp::internal {

// Extent of the refined inliers in the plane, metres: sides of their bounding rectangle along
// the principal axes in the plane (longer first).
struct PlaneExtent {
  double longer = 0.0;
  double shorter = 0.0;
};

struct SupportPlaneResult {
  SupportPlane plane;                 // camera frame; found == false when rejected or absent
  PlaneExtent extent;                 // of the largest plane, also when it was rejected
  std::size_t candidate_inliers = 0;  // inliers of the largest plane, also when rejected
  std::string reason;                 // why no plane was accepted; empty when found
};

// The support plane of the cloud's finite points: the largest plane when it has at least
// options.min_inliers inliers, its shorter in-plane extent is >= options.min_extent and no
// points are seen below it. Else (options.cropped_min_extent > 0: a cloud cropped to a
// workspace box) the next planes are searched: a narrower table patch, or the plane under a
// large face with points below it that lies at most `max_height` (m, the workspace's top above
// the support) under that face's centroid (docs/segmentation.md). The normal points toward the
// camera origin (offset > 0). Never throws on data.
SupportPlaneResult find_support_plane(const PointCloud& cloud, const SupportPlaneOptions& options,
                                      double max_height);

}  // namespace primgrasp::internal
