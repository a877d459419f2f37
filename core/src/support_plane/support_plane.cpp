#include "support_plane/support_plane.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include "primgrasp/thread_scratch.h"

namespace primgrasp::internal {
namespace {

constexpr int kCroppedPlanes = 4;  // planes tried for the support of a cropped cloud

struct PlaneScratch {
  std::vector<int> finite;        // input indices of the finite points
  std::vector<int> sample;        // input indices RANSAC scores its hypotheses on
  std::vector<int> inliers;       // input indices
  std::vector<int> remaining;     // input indices: the finite points no tried plane holds
  std::vector<int> largest;       // input indices: the largest plane's inliers
  std::vector<float> sx, sy, sz;  // the scored points' coordinates, one array per axis
};

// Sums of the points relative to a reference point, for their mean and covariance in one pass.
struct Moments {
  Eigen::Vector3d ref = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;  // the scatter's upper triangle
  std::size_t n = 0;
  void add(const Eigen::Vector3f& p) {
    if (n == 0) ref = p.cast<double>();
    const double x = p.x() - ref.x(), y = p.y() - ref.y(), z = p.z() - ref.z();
    sum += Eigen::Vector3d(x, y, z);
    xx += x * x;
    xy += x * y;
    xz += x * z;
    yy += y * y;
    yz += y * z;
    zz += z * z;
    ++n;
  }
  Eigen::Vector3d mean() const { return ref + sum / static_cast<double>(n); }
  Eigen::Matrix3d covariance() const {  // unnormalized, as the scatter matrix of the points
    Eigen::Matrix3d s2;
    s2 << xx, xy, xz, xy, yy, yz, xz, yz, zz;
    return s2 - sum * sum.transpose() / static_cast<double>(n);
  }
};

// Extent of the inliers along their principal axes in the plane: the axes from the scatter
// matrix projected on the plane (P C P, P = I - n n^T), then one pass for the bounds.
PlaneExtent in_plane_extent(const PointCloud& cloud, const std::vector<int>& idx, const Moments& m,
                            const Eigen::Vector3d& normal) {
  PlaneExtent e;
  if (idx.size() < 3) return e;
  const Eigen::Vector3d mean = m.mean();
  const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - normal * normal.transpose();
  const Eigen::Matrix3d cov = p * m.covariance() * p;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d a = es.eigenvectors().col(2);  // largest
  const Eigen::Vector3d b = normal.cross(a).normalized();
  double amin = std::numeric_limits<double>::max(), amax = -amin, bmin = amin, bmax = -amin;
  for (int i : idx) {
    const Eigen::Vector3d d = cloud.points[i].cast<double>() - mean;
    const double da = d.dot(a), db = d.dot(b);
    amin = std::min(amin, da);
    amax = std::max(amax, da);
    bmin = std::min(bmin, db);
    bmax = std::max(bmax, db);
  }
  e.longer = std::max(amax - amin, bmax - bmin);
  e.shorter = std::min(amax - amin, bmax - bmin);
  return e;
}

// Points of `from` within `threshold` of the plane n . p + d = 0: into `out` when given, and
// their moments.
void select_within(const PointCloud& cloud, const std::vector<int>& from,
                   const Eigen::Vector4f& plane, float threshold, std::vector<int>* out,
                   Moments& m) {
  if (out != nullptr) {
    out->clear();
    out->reserve(from.size());  // once, at its bound: no regrowth on a first frame
  }
  m = Moments{};
  for (int i : from) {
    const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(i)];
    if (std::abs(plane.head<3>().dot(p) + plane[3]) < threshold) {
      if (out != nullptr) out->push_back(i);
      m.add(p);
    }
  }
}

// Points (one array per axis, contiguous: the loop vectorizes) within `threshold` of the plane.
std::size_t count_within(const std::vector<float>& xs, const std::vector<float>& ys,
                         const std::vector<float>& zs, const Eigen::Vector4f& plane,
                         float threshold) {
  const float a = plane[0], b = plane[1], c = plane[2], d = plane[3];
  const std::size_t m = xs.size();
  std::size_t n = 0;
  for (std::size_t i = 0; i < m; ++i) {
    n += std::abs(a * xs[i] + b * ys[i] + c * zs[i] + d) < threshold ? 1 : 0;
  }
  return n;
}

// Least-squares plane of the points (the PCA of pcl::SampleConsensusModelPlane's
// optimizeModelCoefficients): through their centroid, normal along the smallest eigenvector.
bool fit_plane(const Moments& m, Eigen::Vector3d& n, double& d) {
  if (m.n < 3) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.covariance());
  n = es.eigenvectors().col(0);
  d = -n.dot(m.mean());
  return n.allFinite() && std::isfinite(d);
}

// The points hypotheses are scored on: an even subsample of at most ransac_points of the finite
// points (the inlier fraction of the dominant plane is estimated to about 1/sqrt(ransac_points)),
// copied into one array per axis so that the count over them vectorizes. The refinement uses
// every point.
const std::vector<int>& scored_points(const PointCloud& cloud, const std::vector<int>& from,
                                      const SupportPlaneOptions& options, PlaneScratch& s) {
  const std::vector<int>* scored = &from;
  if (options.ransac_points > 0 && from.size() > static_cast<std::size_t>(options.ransac_points)) {
    const std::size_t stride =
        (from.size() + options.ransac_points - 1) / static_cast<std::size_t>(options.ransac_points);
    s.sample.clear();
    for (std::size_t k = 0; k < from.size(); k += stride) s.sample.push_back(from[k]);
    scored = &s.sample;
  }
  const std::vector<int>& pts = *scored;
  s.sx.resize(pts.size());
  s.sy.resize(pts.size());
  s.sz.resize(pts.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(pts[k])];
    s.sx[k] = p.x();
    s.sy[k] = p.y();
    s.sz[k] = p.z();
  }
  return pts;
}

// RANSAC (Fischler & Bolles) with PCL's adaptive stopping: after the best hypothesis with inlier
// fraction w, k = log(1 - 0.99) / log(1 - w^3) iterations suffice; at most max_iterations, and
// at most 100 * max_iterations degenerate samples skipped. Returns the best hypothesis' count of
// points of `pts` (copied in s.sx, s.sy, s.sz) within `threshold`, the plane in `best`.
std::size_t ransac_plane(const PointCloud& cloud, const std::vector<int>& pts,
                         const SupportPlaneOptions& options, float threshold, const PlaneScratch& s,
                         Eigen::Vector4f& best) {
  std::mt19937 rng(static_cast<unsigned>(options.seed ^ (options.seed >> 32)));
  std::uniform_int_distribution<std::size_t> pick(0, pts.size() - 1);
  best = Eigen::Vector4f::Zero();
  std::size_t best_count = 0;
  double needed = static_cast<double>(options.max_iterations);
  int iterations = 0, skipped = 0;
  const double log_miss = std::log(1.0 - 0.99);
  while (iterations < needed && iterations < options.max_iterations &&
         skipped < 100 * options.max_iterations) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    const Eigen::Vector3f p0 = cloud.points[pts[a]], p1 = cloud.points[pts[b]],
                          p2 = cloud.points[pts[c]];
    Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
    const float len = n.norm();
    if (a == b || b == c || a == c || !(len > 1e-12f)) {
      ++skipped;
      continue;
    }
    n /= len;
    const Eigen::Vector4f plane(n.x(), n.y(), n.z(), -n.dot(p0));
    const std::size_t count = count_within(s.sx, s.sy, s.sz, plane, threshold);
    ++iterations;
    if (count > best_count) {
      best_count = count;
      best = plane;
      const double w = static_cast<double>(count) / static_cast<double>(pts.size());
      const double p_no_outlier = std::clamp(1.0 - w * w * w, 1e-12, 1.0 - 1e-12);
      needed = log_miss / std::log(p_no_outlier);
    }
  }
  return best_count;
}

// Least-squares refinement on all inliers of `best` among `from` (PCA), then the inliers again
// with the refined plane into s.inliers (their moments give the in-plane axes of the extent
// check). The plane n . p + d = 0, unit normal oriented toward the camera origin (d > 0). False
// when the fit is degenerate.
bool refine_plane(const PointCloud& cloud, const std::vector<int>& from,
                  const Eigen::Vector4f& best, float threshold, PlaneScratch& s, Eigen::Vector3d& n,
                  double& d, Moments& moments) {
  select_within(cloud, from, best, threshold, nullptr, moments);
  if (!fit_plane(moments, n, d)) return false;
  select_within(cloud, from, Eigen::Vector4f(n.x(), n.y(), n.z(), d).cast<float>(), threshold,
                &s.inliers, moments);
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(d)) return false;
  n /= norm;
  d /= norm;
  if (d < 0.0) {  // orient toward the camera origin: n . 0 + d > 0
    n = -n;
    d = -d;
  }
  return true;
}

// At most kBelowFraction of the points of `from` lie farther than `threshold` below the plane
// n . p + d = 0 (on its side away from the sensor, n . p + d < -threshold).
bool nothing_below(const PointCloud& cloud, const std::vector<int>& from, const Eigen::Vector3d& n,
                   double d, float threshold) {
  constexpr double kBelowFraction = 0.02;
  const Eigen::Vector3f nf = n.cast<float>();
  const float df = static_cast<float>(d);
  std::size_t below = 0;
  for (int i : from) below += nf.dot(cloud.points[static_cast<std::size_t>(i)]) + df < -threshold;
  return static_cast<double>(below) <= kBelowFraction * static_cast<double>(from.size());
}

// Removes the entries of `gone` (ascending) from `from` (ascending).
void remove_sorted(const std::vector<int>& gone, std::vector<int>& from) {
  std::size_t g = 0, out = 0;
  for (int i : from) {
    while (g < gone.size() && gone[g] < i) ++g;
    if (g < gone.size() && gone[g] == i) continue;
    from[out++] = i;
  }
  from.resize(out);
}

// Whether a plane can be the support under the largest plane (a face with points seen below
// it): the face's centroid lies on the plane's sensor side, more than the threshold and at most
// max_height (the tallest object the workspace holds) above it, and the plane is either
// parallel to the face (within kDegrees: a box's top face over the table) or faces at least
// kDegrees more up than it (a box's front face standing on the table). Up is the image's up
// direction, -y of the camera, a rough direction against gravity (as the `camera_axes` frame
// takes it); so a table is not exchanged for a wall behind it (a wall faces less up) nor, more
// than max_height below, for the floor.
struct Under {
  Eigen::Vector3d normal, centroid;
  double max_height = 0.0;
  bool holds(const Eigen::Vector3d& n, double d, double threshold) const {
    constexpr double kDegrees = 10.0;
    const double h = n.dot(centroid) + d;
    if (!(h > threshold && h <= max_height)) return false;
    const auto up_angle = [](const Eigen::Vector3d& v) {
      return std::acos(std::clamp(-v.y(), -1.0, 1.0));
    };
    const double tolerance = kDegrees * M_PI / 180.0;
    return std::acos(std::clamp(n.dot(normal), -1.0, 1.0)) <= tolerance ||
           up_angle(n) + tolerance <= up_angle(normal);
  }
};

// The next planes, largest first, each found by RANSAC among the points the earlier ones left
// (s.remaining, the largest plane's inliers removed first): the support is the first that has
// min_inliers, is at least cropped_min_extent across, has no more than kBelowFraction of the
// finite points farther than the threshold on its side away from the sensor (nothing under a
// table is seen, while a box's top face has the box's sides and the table below it and a front
// face the box's top and the table beside it behind it) and, when `under` is given, lies under
// the largest plane. On entry (n, d), s.inliers and `extent` are the largest plane's; on
// success they are the support's (inliers re-selected among all finite points). On failure
// (n, d) and `extent` are left as they were; s.inliers holds the last plane tried.
bool next_support(const PointCloud& cloud, const SupportPlaneOptions& options, float threshold,
                  const Under* under, PlaneScratch& s, Eigen::Vector3d& n, double& d,
                  PlaneExtent& extent) {
  s.remaining = s.finite;
  Eigen::Vector3d tried_n = n;
  double tried_d = d;
  PlaneExtent e = extent;
  for (int tried = 0; tried < kCroppedPlanes; ++tried) {
    if (tried > 0) {
      Eigen::Vector4f best;
      Moments m;
      if (s.remaining.size() < 3 ||
          ransac_plane(cloud, scored_points(cloud, s.remaining, options, s), options, threshold, s,
                       best) < 3 ||
          !refine_plane(cloud, s.remaining, best, threshold, s, tried_n, tried_d, m)) {
        return false;
      }
      e = in_plane_extent(cloud, s.inliers, m, tried_n);
    }
    if (static_cast<int>(s.inliers.size()) >= options.min_inliers &&
        e.shorter >= options.cropped_min_extent &&
        nothing_below(cloud, s.finite, tried_n, tried_d, threshold) &&
        (under == nullptr || (tried > 0 && under->holds(tried_n, tried_d, threshold)))) {
      n = tried_n;
      d = tried_d;
      Moments m;
      select_within(cloud, s.finite, Eigen::Vector4f(n.x(), n.y(), n.z(), d).cast<float>(),
                    threshold, &s.inliers, m);
      extent = in_plane_extent(cloud, s.inliers, m, n);
      return true;
    }
    remove_sorted(s.inliers, s.remaining);
  }
  return false;
}

// Of a cloud cropped to a workspace box only a patch of the table is left, and the largest plane
// may be an object's face. When it is narrower than min_extent, the support is the first of
// the planes (the largest included) next_support accepts. When it is wide enough but has points
// seen below it (a large box's top or front face, with the box's other faces and the table
// patch around it), the support is the first of the next planes under it (Under) that
// next_support accepts; when there is none, the largest plane stays the support. False: no
// support (the largest plane was too narrow and no other plane qualified).
bool cropped_support(const PointCloud& cloud, const SupportPlaneOptions& options, double max_height,
                     float threshold, PlaneScratch& s, Eigen::Vector3d& n, double& d,
                     const Moments& largest, PlaneExtent& extent) {
  if (!(options.cropped_min_extent > 0)) return extent.shorter >= options.min_extent;
  if (extent.shorter < options.min_extent) {
    return next_support(cloud, options, threshold, nullptr, s, n, d, extent);
  }
  if (nothing_below(cloud, s.finite, n, d, threshold)) return true;
  const Under under{n, largest.mean(), max_height};
  s.largest = s.inliers;  // next_support reuses s.inliers; both keep their capacity
  if (!next_support(cloud, options, threshold, &under, s, n, d, extent)) s.inliers.swap(s.largest);
  return true;
}
}  // namespace

SupportPlaneResult find_support_plane(const PointCloud& cloud, const SupportPlaneOptions& options,
                                      double max_height) {
  SupportPlaneResult r;
  PlaneScratch& s = thread_scratch<PlaneScratch>();
  s.finite.clear();
  s.finite.reserve(cloud.size());  // untouched capacity costs no page until it is used
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.points[i].allFinite()) s.finite.push_back(static_cast<int>(i));
  }
  if (s.finite.size() < 3) {
    r.reason = "fewer than 3 finite points";
    return r;
  }
  const float threshold = static_cast<float>(options.distance_threshold);
  Eigen::Vector4f best;
  if (ransac_plane(cloud, scored_points(cloud, s.finite, options, s), options, threshold, s, best) <
      3) {
    r.reason = "RANSAC found no plane";
    return r;
  }
  Moments moments;
  Eigen::Vector3d n;
  double d = 0.0;
  if (!refine_plane(cloud, s.finite, best, threshold, s, n, d, moments)) {
    r.reason = "degenerate plane fit";
    return r;
  }
  r.candidate_inliers = s.inliers.size();
  r.extent = in_plane_extent(cloud, s.inliers, moments, n);
  if (static_cast<int>(s.inliers.size()) < options.min_inliers) {
    r.reason = "largest plane has " + std::to_string(s.inliers.size()) + " inliers, fewer than " +
               std::to_string(options.min_inliers);
    return r;
  }
  if (!cropped_support(cloud, options, max_height, threshold, s, n, d, moments, r.extent)) {
    r.reason = "largest plane is " + std::to_string(r.extent.shorter) +
               " m across, less than min_extent " + std::to_string(options.min_extent);
    if (options.cropped_min_extent > 0) {
      r.reason += ", and no plane of the next " + std::to_string(kCroppedPlanes - 1) + " is " +
                  std::to_string(options.cropped_min_extent) +
                  " m across (cropped_min_extent) with no points below it";
    }
    return r;
  }
  r.candidate_inliers = s.inliers.size();
  r.plane.found = true;
  r.plane.normal = n;
  r.plane.offset = d;
  r.plane.inliers.assign(s.inliers.begin(), s.inliers.end());  // ascending: finite is
  return r;
}

}  // namespace primgrasp::internal
