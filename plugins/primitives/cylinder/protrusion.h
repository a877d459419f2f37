// protrusion.h -- model-free protrusion (handle) detection next to a fitted cylinder
// (Sec. IV-B-2, Fig. 4 right). Internal to the cylinder plugin.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "cylinder.h"

namespace primgrasp::cylinder_detail {

struct Protrusion {
  bool found = false;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // c_pr: unit, orthogonal to the axis
  std::vector<int> points;                              // indices into the cluster
};

// Candidates: points that are not inliers, whose distance to the axis lies in
// (radius + min_gap, radius + max_reach] and whose projection on the axis, measured from
// `center`, lies in [t_min, t_max]. They are clustered by Euclidean distance; the biggest
// cluster with at least min_points points is the protrusion.
// Into `out` (its points' vector reused).
void find_protrusion(const std::vector<Eigen::Vector3d>& points, const std::vector<char>& is_inlier,
                     const Eigen::Vector3d& center, const Eigen::Vector3d& axis, double radius,
                     double t_min, double t_max, const CylinderOptions::Protrusion& options,
                     Protrusion& out);

}  // namespace primgrasp::cylinder_detail
