// The sphere's least-squares residuals for Ceres (Sec. IV-B: Levenberg-Marquardt refinement),
// all inliers in one residual block with analytic derivatives. Internal to the plugin.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

namespace primgrasp::sphere_detail {

// Parameter blocks: centre c (3), radius R (1). Residual i: r_i = |p_i - c| - R;
// dr/dc = -(p_i - c) / |p_i - c|, dr/dR = -1.
class SphereResiduals : public ceres::CostFunction {
 public:
  SphereResiduals(const std::vector<Eigen::Vector3d>& points, std::vector<int> indices)
      : own_indices_(std::move(indices)) {
    *mutable_parameter_block_sizes() = {3, 1};
    reset(points, own_indices_);
  }
  SphereResiduals() { *mutable_parameter_block_sizes() = {3, 1}; }  // no residual yet

  // Other points / indices (held by reference: they outlive every Evaluate) for a reused
  // object; only while it is in no ceres::Problem (remove its residual block first).
  void reset(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices) {
    points_ = &points;
    indices_ = &indices;
    set_num_residuals(static_cast<int>(indices.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> c(parameters[0]);
    const double radius = parameters[1][0];
    const std::vector<Eigen::Vector3d>& points = *points_;
    const std::vector<int>& indices = *indices_;
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const Eigen::Vector3d d = points[static_cast<std::size_t>(indices[i])] - c;
      // The tiny constant keeps the derivative finite for a point exactly at the centre.
      const double norm = std::sqrt(d.squaredNorm() + 1e-18);
      residuals[i] = norm - radius;
      if (jacobians == nullptr) continue;
      if (jacobians[0] != nullptr) Eigen::Map<Eigen::Vector3d>(jacobians[0] + 3 * i) = -d / norm;
      if (jacobians[1] != nullptr) jacobians[1][i] = -1.0;
    }
    return true;
  }

 private:
  std::vector<int> own_indices_;  // the constructor's
  const std::vector<Eigen::Vector3d>* points_ = nullptr;
  const std::vector<int>* indices_ = nullptr;
};

}  // namespace primgrasp::sphere_detail
