// Superquadric fit: principal-axes start, bounded Ceres least squares (docs/primitives.md,
// "Superquadric"). Ceres stays in superquadric_fit.cpp; this header names none of it.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/types.h"

namespace primgrasp::superquadric_detail {

// The residual per point (docs/primitives.md, "Superquadric"): radial, the distance along the
// ray from the centre, m (Jaklic, Leonardis and Solina); or inside-outside, sqrt(a1 a2 a3)
// (F^e1 - 1) as Solina and Bajcsy and Vezzani et al. (ICRA 2017) minimise.
enum class Residual { kRadial, kInsideOutside };

struct SuperquadricFitOptions {
  Residual residual = Residual::kRadial;
  int max_iterations = 50;    // Ceres iterations per start
  int max_points = 200;       // the solve on an even subsample of at most this many (0: all)
  double exponent_min = 0.1;  // bounds of e1 and e2
  double exponent_max = 2.0;
  double size_min = 0.005;      // m, smallest semi-axis
  double size_max = 0.3;        // m, largest semi-axis
  double extent_factor = 1.2;   // each semi-axis <= this times the cluster's largest half extent
  bool stop_at_support = true;  // no reach below z = 0 when the cluster stands on it
  double size_prior = 0.01;     // weight of the prior toward small semi-axes (0: none)
  double distance_threshold = 0.005;  // m: the robust loss's scale and the final inlier distance
  double min_inlier_ratio = 0.5;      // final inliers / points, else no model
  // Unit, base frame: from the object toward the sensor; the hidden side lies opposite.
  Eigen::Vector3d view_direction = Eigen::Vector3d(0.0, 0.68, 0.73).normalized();
};

inline constexpr int kMinPoints = 20;

// model.params: "center" [x, y, z], "rotation" [9, rows], "semi_axes" [a1, a2, a3],
// "exponents" [e1, e2]. Never throws; a non-ok status with a reason. Into `out` over an earlier
// result (Primitive::fit_into). Deterministic: no random start.
// `cluster.points` in the base frame, metres.
void fit_superquadric(const Cluster& cluster, const SuperquadricFitOptions& options,
                      FitResult& out);

}  // namespace primgrasp::superquadric_detail
