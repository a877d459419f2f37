// box_internal.h -- the pieces of the box plugin, each in its own translation unit:
// plane_decomposition.cpp (PCL), oriented_box.cpp (CGAL). Its grasps (Table IV) are the
// box_paper strategy plugin's (plugins/strategies/box_paper).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/status.h"
#include "primgrasp/types.h"

namespace primgrasp::box {

struct BoxOptions {
  Band band{0.40, 1.0};               // Table I
  double distance_threshold = 0.005;  // m, RANSAC plane inlier distance
  int max_iterations = 1000;          // RANSAC iterations per plane
  int max_points = 2000;              // RANSAC on an even subsample of at most this many (0: all)
  int min_plane_points = 30;          // a plane needs max(min_plane_points,
  double min_plane_fraction = 0.05;   //   ceil(min_plane_fraction * N)) inliers
  double remaining_ratio = 0.10;      // rho (Sec. IV-B-3): stop when fewer than rho*N remain
  int max_planes = 6;                 // a box has six faces
};

struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, outward
  double offset = 0.0;                                // normal . p + offset = 0
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::vector<int> inliers;  // into Cluster::points, ascending
};

// Planes one after another by RANSAC + least squares, removing inliers each time, until fewer
// than rho*N points remain. Normals are not yet oriented. Status non-ok when no plane is found
// or the planes leave rho*N points or more unexplained. `planes` is written over the entries it
// holds (their inlier vectors reused), then cut to the planes found (those cut kept per thread
// for a later call that finds more).
Status decompose_planes(const std::vector<Eigen::Vector3d>& points, const BoxOptions& options,
                        std::uint64_t seed, std::vector<Plane>& planes);

struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // rows: unit axes, right-handed
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();   // full lengths along the rows
};

// The vertices of the convex hull of `points`, counter-clockwise from the lexicographically
// smallest (x, then y), no vertex repeated or collinear with its neighbours: the output of
// CGAL::convex_hull_2, by Andrew's monotone chain with CGAL's exact orientation predicate, in
// buffers kept per thread (CGAL's hull allocates about 35 times per call). Fewer than
// 3 vertices when the points are collinear.
void convex_hull(const std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& hull);

// The minimum-area rectangle enclosing `points` (convex_hull, then CGAL::min_rectangle_2:
// rotating calipers on the hull, exact kernel predicates): the unit direction of one of its sides
// and its area. False when the points' hull has no area (fewer than 3 distinct points, collinear).
bool min_area_rectangle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& direction,
                        double& area);

// The smallest box with a face parallel to the plane of unit normal `face_normal` (the largest
// fitted face): its in-plane axes are those of the minimum-area rectangle enclosing the point
// budget's even subsample (at most max_points, 0: all) projected onto that plane
// (min_area_rectangle), its third axis the normal. Rows sorted by decreasing extent, the
// first two with their largest component positive, the third their cross product; extents and
// centre those of every point. Falls back to cgal_oriented_box (with `seed`) when the normal is
// not finite or the projection has no area.
Status oriented_box(const std::vector<Eigen::Vector3d>& points, int max_points,
                    const Eigen::Vector3d& face_normal, std::uint64_t seed, OrientedBox& box);

// CGAL's (approximately) optimal oriented bounding box: its rotation searched on `search`
// (a subsample, or all of `points`) by CGAL's seeded genetic search, rows ordered as above,
// extents those of `points`. Non-ok status if CGAL fails.
Status cgal_oriented_box(const std::vector<Eigen::Vector3d>& search,
                         const std::vector<Eigen::Vector3d>& points, std::uint64_t seed,
                         OrientedBox& box);

}  // namespace primgrasp::box
