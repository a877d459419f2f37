// The oriented bounding box of a cluster: the smallest box with a face parallel to the largest
// fitted plane (exact: the minimum-area rectangle of the projection, by rotating calipers), CGAL's
// optimal bounding box only as a fallback (the only CGAL unit).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/optimal_bounding_box.h>

#include "box_internal.h"
#include "common/point_budget.h"

namespace primgrasp::box {
namespace {

double cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull of `pts` (sorted in place), counter-clockwise, no collinear vertices (Andrew's
// monotone chain).
void hull_2d(std::vector<Eigen::Vector2d>& pts, std::vector<Eigen::Vector2d>& hull) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  hull.clear();
  if (pts.size() < 3) {
    hull = pts;
    return;
  }
  hull.resize(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower chain
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && cross2(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point is the first
}

// Minimum-area enclosing rectangle of a convex polygon (ccw, >= 3 vertices): one of its sides
// lies on a hull edge (Freeman & Shapira 1975), found by rotating calipers in O(h). Returns the
// unit direction of that side, or false when the polygon has no area.
bool min_area_rectangle(const std::vector<Eigen::Vector2d>& hull, Eigen::Vector2d& direction,
                        double& area) {
  const std::size_t h = hull.size();
  if (h < 3) return false;
  auto next = [h](std::size_t i) { return i + 1 == h ? 0 : i + 1; };
  area = std::numeric_limits<double>::infinity();
  std::size_t right = 0, top = 0, left = 0;  // support vertices along e, along e_perp, along -e
  for (std::size_t i = 0; i < h; ++i) {
    const Eigen::Vector2d d = hull[next(i)] - hull[i];
    const double len = d.norm();
    if (!(len > 0.0)) continue;
    const Eigen::Vector2d e = d / len, f(-e.y(), e.x());  // f points into the polygon
    if (i == 0) {
      for (std::size_t j = 0; j < h; ++j) {
        if (e.dot(hull[j]) > e.dot(hull[right])) right = j;
        if (f.dot(hull[j]) > f.dot(hull[top])) top = j;
        if (e.dot(hull[j]) < e.dot(hull[left])) left = j;
      }
    } else {
      while (e.dot(hull[next(right)]) > e.dot(hull[right])) right = next(right);
      if (top == i) top = next(i);
      while (f.dot(hull[next(top)]) > f.dot(hull[top])) top = next(top);
      while (e.dot(hull[next(left)]) < e.dot(hull[left])) left = next(left);
    }
    const double a = (e.dot(hull[right]) - e.dot(hull[left])) * (f.dot(hull[top]) - f.dot(hull[i]));
    if (a < area) {
      area = a;
      direction = e;
    }
  }
  return std::isfinite(area) && area > 0.0;
}

// Eigenvector-like sign convention: the largest component positive.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return v[i] < 0.0 ? Eigen::Vector3d(-v) : v;
}

// The box of every point along `rows` (orthonormal), its rows then sorted by decreasing extent,
// the first two with canonical signs, the third their cross product (right-handed). Each new row
// is an old one times +-1, so the one pass over the points serves both.
void finish_box(const Eigen::Matrix3d& rows, const std::vector<Eigen::Vector3d>& points,
                const Eigen::Vector3d& origin, OrientedBox& box) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d local = rows * (p - origin);
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  const Eigen::Vector3d ext = hi - lo;
  int order[3] = {0, 1, 2};
  std::stable_sort(order, order + 3, [&](int a, int b) { return ext[a] > ext[b]; });
  Eigen::Matrix3d r;
  r.row(0) = canonical_sign(rows.row(order[0]).transpose()).transpose();
  r.row(1) = canonical_sign(rows.row(order[1]).transpose()).transpose();
  r.row(2) = r.row(0).cross(r.row(1));
  Eigen::Vector3d mid;
  for (int i = 0; i < 3; ++i) {
    const bool flipped = r.row(i).dot(rows.row(order[i])) < 0.0;
    box.extents[i] = ext[order[i]];
    mid[i] = (flipped ? -0.5 : 0.5) * (lo[order[i]] + hi[order[i]]);
  }
  box.axes = r;
  box.center = origin + r.transpose() * mid;
}

}  // namespace

Status cgal_oriented_box(const std::vector<Eigen::Vector3d>& search,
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
  // Make the rows exactly orthonormal.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  r = svd.matrixU() * svd.matrixV().transpose();
  finish_box(r, points, origin, box);
  return Status::Ok();
}

Status oriented_box(const std::vector<Eigen::Vector3d>& points, int max_points,
                    const Eigen::Vector3d& face_normal, std::uint64_t seed, OrientedBox& box) {
  const std::vector<int> sample = plugin_support::even_sample(points.size(), max_points);
  if (sample.size() < 4) {
    return Status::Error(Status::Code::kDegenerate, "oriented box needs at least 4 points");
  }
  const auto cgal = [&] {
    return cgal_oriented_box(plugin_support::gather(points, sample), points, seed, box);
  };
  if (!face_normal.allFinite() || !(face_normal.norm() > 0.5)) return cgal();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (int i : sample) origin += points[static_cast<std::size_t>(i)];
  origin /= static_cast<double>(sample.size());
  // The sample projected onto the face's plane; its smallest enclosing rectangle (exact) gives
  // the two in-plane axes.
  const Eigen::Vector3d n = face_normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
  std::vector<Eigen::Vector2d> projected, hull;
  projected.reserve(sample.size());
  for (int i : sample) {
    const Eigen::Vector3d q = points[static_cast<std::size_t>(i)] - origin;
    projected.emplace_back(u.dot(q), w.dot(q));
  }
  hull_2d(projected, hull);
  Eigen::Vector2d e;
  double area = 0.0;
  if (!min_area_rectangle(hull, e, area)) return cgal();  // the projection has no area
  Eigen::Matrix3d rows;
  rows.row(0) = (e.x() * u + e.y() * w).transpose();
  rows.row(1) = (-e.y() * u + e.x() * w).transpose();
  rows.row(2) = n.transpose();
  finish_box(rows, points, origin, box);
  return Status::Ok();
}

}  // namespace primgrasp::box
