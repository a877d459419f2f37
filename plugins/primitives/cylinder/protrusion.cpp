// Protrusions (Sec. IV-B-2): clusters of points just outside the cylinder surface.
#include "protrusion.h"

#include <algorithm>

#include "primgrasp/point_grid.h"

namespace primgrasp::cylinder_detail {

Protrusion find_protrusion(const std::vector<Eigen::Vector3d>& points,
                           const std::vector<char>& is_inlier, const Eigen::Vector3d& center,
                           const Eigen::Vector3d& axis, double radius, double t_min,
                           double t_max, const CylinderOptions::Protrusion& options) {
  Protrusion out;
  std::vector<int> candidates;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (is_inlier[i]) continue;
    const Eigen::Vector3d d = points[i] - center;
    const double t = d.dot(axis);
    if (t < t_min || t > t_max) continue;
    const double gap = (d - t * axis).norm() - radius;
    if (gap > options.min_gap && gap <= options.max_reach) candidates.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(candidates.size()) < options.min_points) return out;

  // Euclidean clusters of the candidates (two are linked within cluster_tolerance, as PCL's
  // EuclideanClusterExtraction links them), on a uniform grid: the biggest component of at
  // least min_points; the first found of equal size (components are grown in index order).
  std::vector<float> xyz(3 * candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    Eigen::Map<Eigen::Vector3f>(xyz.data() + 3 * k) = points[candidates[k]].cast<float>();
  }
  PointGrid grid;
  grid.build(xyz.data(), candidates.size(), 3, options.cluster_tolerance);
  std::vector<int> component(candidates.size(), -1);
  std::vector<int> biggest, current, stack;
  for (std::size_t seed = 0; seed < candidates.size(); ++seed) {
    if (component[seed] >= 0) continue;
    current.clear();
    stack.assign(1, static_cast<int>(seed));
    component[seed] = static_cast<int>(seed);
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      current.push_back(k);
      grid.for_each_within(grid.point(static_cast<std::size_t>(k)), options.cluster_tolerance,
                           [&](int j, float) {
                             if (component[static_cast<std::size_t>(j)] < 0) {
                               component[static_cast<std::size_t>(j)] = static_cast<int>(seed);
                               stack.push_back(j);
                             }
                             return true;
                           });
    }
    if (static_cast<int>(current.size()) >= options.min_points &&
        current.size() > biggest.size()) {
      biggest.swap(current);
    }
  }
  if (biggest.empty()) return out;

  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int j : biggest) {
    out.points.push_back(candidates[static_cast<std::size_t>(j)]);
    centroid += points[candidates[static_cast<std::size_t>(j)]];
  }
  centroid /= static_cast<double>(biggest.size());
  // c_pr: the part of (centroid - c_c) orthogonal to the axis.
  Eigen::Vector3d dir = centroid - center;
  dir -= dir.dot(axis) * axis;
  if (!(dir.norm() > 1e-6)) return Protrusion{};
  std::sort(out.points.begin(), out.points.end());
  out.direction = dir.normalized();
  out.found = true;
  return out;
}

}  // namespace primgrasp::cylinder_detail
