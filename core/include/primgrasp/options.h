// primgrasp/options.h -- the parameters of each pipeline stage, as plain structs.
//
// Defaults are the paper's where it gives a value (cited), otherwise the values a PCL user
// following the paper would pick; docs/config.md lists every key with its meaning. The YAML
// config (schemas/config.schema.json) maps one-to-one onto these structs.
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "primgrasp/export.h"

namespace primgrasp {

// How input coordinates are mapped to the base frame (docs/frames.md).
struct FrameOptions {
  enum class Mode { kSupportPlane, kCameraToBase };
  Mode mode = Mode::kSupportPlane;
  // Used in kCameraToBase mode, and in kSupportPlane mode when no plane is found.
  bool has_camera_to_base = false;
  Eigen::Matrix4d camera_to_base = Eigen::Matrix4d::Identity();
};

// Support plane by RANSAC with a least-squares refinement (Sec. III).
struct SupportPlaneOptions {
  enum class Requirement { kOptional, kRequired };
  Requirement requirement = Requirement::kOptional;  // `required`: no plane is an input error
  double distance_threshold = 0.01;                  // m, RANSAC inlier distance
  int max_iterations = 1000;
  // Hypotheses are scored on an even subsample of at most this many finite points (0: all);
  // the least-squares refinement and the inliers use every point (docs/segmentation.md).
  int ransac_points = 20000;
  int min_inliers = 2000;    // fewer inliers: no support plane
  double min_extent = 0.25;  // m, smallest side of the inliers' extent in the plane
  // m; the largest plane is searched past when it is narrower than min_extent (a cloud cropped
  // to the workspace), or when more than 2 % of the finite points lie below it (a large box's
  // top or front face): then the first of the next planes at least this wide, with at most 2 %
  // of the points below it (and, in the second case, under the largest plane) is the support;
  // the largest plane stays when none qualifies (docs/segmentation.md). 0: off, the largest
  // plane is the support whenever it has min_inliers and min_extent.
  double cropped_min_extent = 0.10;
  std::uint64_t seed = 42;
};

// Box in the base frame holding the points that may belong to objects.
struct WorkspaceOptions {
  Eigen::Vector3d min = Eigen::Vector3d(-2.0, -2.0, 0.008);  // z: height above the plane, m
  Eigen::Vector3d max = Eigen::Vector3d(2.0, 2.0, 0.6);
};

// Euclidean clustering of the points above the plane (Sec. III).
struct ClusteringOptions {
  double tolerance = 0.02;  // m
  int min_points = 200;
  int max_points = 250000;
};

// Radius outlier removal per cluster (Sec. III).
struct OutlierRemovalOptions {
  bool enabled = true;
  double radius = 0.01;  // m
  int min_neighbors = 5;
};

// Moving Least Squares smoothing per cluster (Sec. III).
struct SmoothingOptions {
  bool enabled = true;
  double search_radius = 0.02;  // m
  int polynomial_order = 2;
  // m; > 0: one local surface per voxel of this side, and each point projected on its voxel's
  // surface; 0: one surface per point on all points (PCL's MLS).
  double support_spacing = 0.003;
  // m; with support_spacing > 0, the surfaces are fitted on the centroids of voxels of this side,
  // each weighted by its point count; 0: on the support_spacing voxels' centroids.
  double neighbor_spacing = 0.004;
};

// Primitive selection by surface variation (Sec. IV-A).
struct SelectionOptions {
  int neighbors = 30;            // N of Eq. (1)-(2); with a radius, the fewest neighbours used
  double flat_threshold = 0.01;  // delta of Eq. (5): sigma <= delta counts as flat
  double edge_quantile = 0.75;   // points above this quantile of sigma are edges (footnote 4)
  int min_points = 30;           // fewer points: no primitive
  // Neighbourhood radius = radius_factor * the cluster's middle principal standard deviation, so
  // it scales with the object (docs/primitives.md, chosen on synthetic objects); 0: N = neighbors.
  double radius_factor = 1.25;
  int max_points = 2000;  // larger clusters are voxel-reduced to at most this many
  // Sigma (Eq. 4) is computed at most at this many points of the reduced cluster, evenly spread
  // over it, each with all its neighbours among the reduced points; Delta (Eq. 5) is counted
  // over them (docs/primitives.md, "Query points"); 0: at every reduced point.
  int queries = 1000;
  // kPaper: the primitive whose Table I band contains Delta. kCompare (docs/primitives.md): the
  // band's primitive and those of the adjacent bands are fitted; the one whose solid explains
  // the most points (within fit_tolerance of its surface) wins if it beats the band's choice by
  // more than fit_margin; the band's choice wins ties.
  enum class Method { kPaper, kCompare };
  Method method = Method::kCompare;
  double fit_tolerance = 0.005;  // m, a point within this of a model's surface is explained
  double fit_margin = 0.05;      // fraction of the cluster an alternative must win by
};

// The grasps' collision check (docs/frames.md, "Collision check"): each grasp's hand volume
// (RobotAdapter::hand_volume), swept along the approach from the pre-grasp to the grasp, against
// the support plane and the scene points outside the grasped object's closing region.
struct CollisionOptions {
  bool enabled = true;
  // kKeep: every grasp stays, marked; kDrop: a colliding grasp is left out of the output.
  enum class Action { kKeep, kDrop };
  Action action = Action::kKeep;
  double margin = 0.01;  // m, the hand's boxes grown by this (chosen on development scenes)
  int min_points = 3;    // fewer scene points inside the volume do not count (sensor noise)
};

}  // namespace primgrasp
