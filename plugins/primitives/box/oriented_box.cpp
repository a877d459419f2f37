// The oriented bounding box of a cluster, by CGAL's optimal bounding box (the only CGAL unit).
#include <exception>
#include <string>
#include <vector>

#include <limits>

#include <Eigen/Dense>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include "box_internal.h"

namespace primgrasp::box {

Status oriented_box(const std::vector<Eigen::Vector3d>& search,
                    const std::vector<Eigen::Vector3d>& points, std::uint64_t seed,
                    OrientedBox& box) {
  // Exact predicates: the convex hull step of the optimal box crashes on grid-like, coplanar
  // input with a plain double kernel.
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (search.size() < 4 || points.size() < search.size()) {
    return Status::Error(Status::Code::kDegenerate, "oriented box needs at least 4 points");
  }
  // Relative to the centroid, so that the rotation search works on a centred set.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : search) origin += p;
  origin /= static_cast<double>(search.size());
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(search.size());
  for (const Eigen::Vector3d& p : search) {
    const Eigen::Vector3d q = p - origin;
    cgal_points.emplace_back(q.x(), q.y(), q.z());
  }
  Kernel::Aff_transformation_3 rotation;
  try {
    CGAL::oriented_bounding_box(cgal_points, rotation,
                                CGAL::parameters::use_convex_hull(true).random_seed(
                                    static_cast<unsigned int>(seed & 0x7fffffffu)));
  } catch (const std::exception& e) {
    return Status::Error(Status::Code::kInternal,
                         std::string("CGAL oriented_bounding_box failed: ") + e.what());
  }
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = rotation.m(i, j);
  if (!r.allFinite()) {
    return Status::Error(Status::Code::kInternal, "CGAL oriented_bounding_box gave no rotation");
  }
  // Make the rows exactly orthonormal and right-handed.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  r = svd.matrixU() * svd.matrixV().transpose();
  if (r.determinant() < 0.0) r.row(2) = -r.row(2);

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d local = r * (p - origin);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  box.axes = r;
  box.extents = hi - lo;
  box.center = origin + r.transpose() * (0.5 * (lo + hi));
  return Status::Ok();
}

}  // namespace primgrasp::box
