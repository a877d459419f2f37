// The sphere's least-squares residuals for the Levenberg-Marquardt refinement (Sec. IV-B), in
// ceres::TinySolver's functor form (plugin_support::levenberg_marquardt), analytic derivatives.
// Internal to the plugin.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace primgrasp::sphere_detail {

// Parameters x = (centre c (3), radius R) when kFreeRadius, else x = c with R fixed. Residual i,
// for point p_i (points[indices[i]]): r_i = |p_i - c| - R; dr/dc = -(p_i - c) / |p_i - c|,
// dr/dR = -1. Rows from indices.size() to `rows` are zero (plugin_support::padded_rows).
template <bool kFreeRadius>
class SphereResiduals {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = kFreeRadius ? 4 : 3 };

  // `points` and `indices` are held by reference and must outlive the solve.
  SphereResiduals(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices,
                  int rows, double fixed_radius = 0.0)
      : points_(points), indices_(indices), rows_(rows), fixed_radius_(fixed_radius) {}

  int NumResiduals() const { return rows_; }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const Eigen::Map<const Eigen::Vector3d> c(x);
    const double radius = kFreeRadius ? x[3] : fixed_radius_;
    const std::size_t n = indices_.size();
    const std::size_t rows = static_cast<std::size_t>(rows_);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = points_[static_cast<std::size_t>(indices_[i])] - c;
      // The tiny constant keeps the derivative finite for a point exactly at the centre.
      const double norm = std::sqrt(d.squaredNorm() + 1e-18);
      residuals[i] = norm - radius;
      if (jacobian == nullptr) continue;
      for (int k = 0; k < 3; ++k) jacobian[k * rows + i] = -d[k] / norm;
      if (kFreeRadius) jacobian[3 * rows + i] = -1.0;
    }
    for (std::size_t i = n; i < rows; ++i) {
      residuals[i] = 0.0;
      if (jacobian == nullptr) continue;
      for (int k = 0; k < NUM_PARAMETERS; ++k) jacobian[k * rows + i] = 0.0;
    }
    return true;
  }

 private:
  const std::vector<Eigen::Vector3d>& points_;
  const std::vector<int>& indices_;
  int rows_;
  double fixed_radius_;
};

}  // namespace primgrasp::sphere_detail
