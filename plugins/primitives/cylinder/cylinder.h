// cylinder.h -- the cylinder primitive: fit and protrusions (Sec. IV-B-2, Fig. 4 right, Fig. 5);
// its grasps (Table III) are the cylinder_paper strategy's. docs/primitives-cylinder.md has the
// parameters and the model layout.
//
// Tests and static builds use this header directly, without the registry: link
// pg_primitive_cylinder_impl and call
//
//   auto cylinder = primgrasp::make_cylinder({{"radius_max", 0.2}});
//
// Keys left out take their defaults.
//
// Model parameters, in this order (base frame, metres):
//   "axis" [3]                 unit axis c_a; upright: axis.z > 0; lateral: its horizontal part
//                              points to +X (to +Y when it has no X part)
//   "point" [3]                c_c: the mean of the inliers projected on the axis (Fig. 5)
//   "radius" [1]               c_r
//   "height" [1]               c_h: max - min of the inliers' projections on the axis (Fig. 5)
//   "centroid" [3]             mean of all cluster points
//   "upright" [1]              1 when angle(axis, Z) <= upright_max_tilt_deg, else 0
//   "protrusion" [1]           1 when a protrusion (e.g. a handle) was found, else 0
//   "protrusion_direction" [3] c_pr: unit, orthogonal to the axis, from c_c toward the
//                              protrusion; zero when none
//   "protrusion_points" [n]    indices into Cluster::points of the protrusion (empty when none)
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/types.h"

namespace primgrasp {

// The plugin's options; defaults as in the schema (paper values where the paper gives one).
struct CylinderOptions {
  Band band{0.10, 0.40};              // Table I
  double radius_min = 0.01;           // m
  double radius_max = 0.15;           // m
  double distance_threshold = 0.005;  // RANSAC and final inlier distance to the surface, m
  double normal_distance_weight = 0.1;
  int max_iterations = 1000;  // RANSAC draws at most (a rejected sample counts as one)
  // A RANSAC sample gives no hypothesis (scored as no inlier) when its two normals are within
  // this angle, degrees (0: off) ...
  double min_normal_angle_deg = 20.0;
  // ... or when its second point's distance to the hypothesised axis differs from the radius by
  // more than this fraction of the radius (0: off).
  double max_radius_mismatch = 0.15;
  int max_points = 2000;          // RANSAC and LM on an even subsample of at most this many
                                  // points (0: all); final inliers, c_h, protrusions: all
  double min_inlier_ratio = 0.4;  // inliers / cluster points
  double min_arc_deg = 90.0;      // circumference the inliers must cover, degrees
  int normal_neighbors = 20;      // k of the normal estimation when the cluster has none
  double upright_max_tilt_deg = 45.0;
  struct Protrusion {
    double min_gap = 0.005;           // m beyond the surface
    double max_reach = 0.06;          // m beyond the surface
    double cluster_tolerance = 0.01;  // m, Euclidean clustering
    int min_points = 30;
  } protrusion;
};

// JSON Schema (draft 7) of the `cylinder` config subtree, with every default.
const char* cylinder_schema();

// `config` with every missing key set to its default; keys present are kept.
nlohmann::json cylinder_defaults(const nlohmann::json& config = nlohmann::json::object());

// Reads the options; missing keys take defaults. Throws ConfigError naming the key for a wrongly
// typed value or one the schema cannot rule out (radius_min >= radius_max, ...).
CylinderOptions cylinder_options(const nlohmann::json& config);

// The fit of Primitive::fit (contract in primgrasp/primitive.h), exposed for tests. Into
// `result` over an earlier result (Primitive::fit_into; the same result, its buffers reused), or
// returned.
void fit_cylinder(const Cluster& cluster, const CylinderOptions& options, std::uint64_t seed,
                  FitResult& result);
FitResult fit_cylinder(const Cluster& cluster, const CylinderOptions& options, std::uint64_t seed);

namespace cylinder_detail {
// Test hook: counts each hypothesis (PCL cylinder coefficients: point, direction, radius) with
// the plugin's RANSAC inlier count and with PCL's own; true when they agree on every one.
bool fast_count_matches_pcl(const std::vector<Eigen::Vector3d>& points,
                            const std::vector<Eigen::Vector3d>& normals,
                            const std::vector<std::vector<float>>& hypotheses,
                            double normal_distance_weight, double threshold,
                            std::vector<std::size_t>* counts);
// Test hook: the same hypotheses in order, counted as RANSAC counts them (bounded by the best so
// far); true when every "beats the best so far?" answer and every count that does are PCL's.
// `unfinished`: how many counts were left unfinished (below PCL's count).
bool bounded_count_keeps_ransac_decisions(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<Eigen::Vector3d>& normals,
                                          const std::vector<std::vector<float>>& hypotheses,
                                          double normal_distance_weight, double threshold,
                                          std::size_t* unfinished);
// Test hook: whether RANSAC scores the hypothesis of the sample (p1, n1), (p2, n2) under
// `options` (radius limits and the sample checks): false when PCL gives no model or the sample
// checks reject it.
bool sample_gives_hypothesis(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                             const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                             const CylinderOptions& options);
}  // namespace cylinder_detail

// The plugin factory.
std::unique_ptr<Primitive> make_cylinder(const nlohmann::json& config);

// The descriptor exported by pg_primitive_cylinder.so; register it with
// PluginRegistry::add_static() in a static build.
const PluginDescriptor* cylinder_descriptor();

}  // namespace primgrasp
