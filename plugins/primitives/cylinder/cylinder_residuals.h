// The cylinder's least-squares residuals for Ceres (Sec. IV-B: Levenberg-Marquardt refinement),
// all points in one residual block with analytic derivatives. Internal to the plugin; include
// only where Ceres already is.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>

#include "common/levenberg_marquardt.h"

namespace primgrasp::cylinder_detail {

// Parameter blocks: point on the axis c (3), axis direction a (3, unit: the solver keeps it on
// ceres::SphereManifold<3>), radius R (1). Residual i, for point p_i, d = p_i - c,
// e = d - (d.a) a:  r_i = |e| - R, robustified by Huber of scale `huber` (0: none) through
// plugin_support::huber_residual, so that the sum of squared residuals is the Huber cost.
// Derivatives (e^ = e / |e|):  dr/dc = -e^ + (e^.a) a,  dr/da = -(e^.a) d - (d.a) e^,
// dr/dR = -1, each times the Huber factor.
class CylinderResiduals : public ceres::CostFunction {
 public:
  CylinderResiduals(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices,
                    double huber) {
    *mutable_parameter_block_sizes() = {3, 3, 1};
    reset(points, indices, huber);
  }
  CylinderResiduals() { *mutable_parameter_block_sizes() = {3, 3, 1}; }  // no residual yet

  // Other points / indices (held by reference: they outlive every Evaluate) for a reused
  // object; only while it is in no ceres::Problem (remove its residual block first).
  void reset(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& indices,
             double huber) {
    points_ = &points;
    indices_ = &indices;
    huber_ = huber;
    set_num_residuals(static_cast<int>(indices.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Vector3d> c(parameters[0]);
    const Eigen::Map<const Eigen::Vector3d> a(parameters[1]);
    const double radius = parameters[2][0];
    const std::vector<Eigen::Vector3d>& points = *points_;
    const std::vector<int>& indices = *indices_;
    for (std::size_t i = 0; i < indices.size(); ++i) {
      const Eigen::Vector3d d = points[static_cast<std::size_t>(indices[i])] - c;
      const double t = d.dot(a);
      const Eigen::Vector3d e = d - t * a;
      // The tiny constant keeps the derivative finite for a point exactly on the axis.
      const double norm_e = std::sqrt(e.squaredNorm() + 1e-18);
      double scale = 1.0;
      residuals[i] = plugin_support::huber_residual(norm_e - radius, huber_, &scale);
      if (jacobians == nullptr) continue;
      const Eigen::Vector3d e_hat = e / norm_e;
      const double ea = e_hat.dot(a);
      if (jacobians[0] != nullptr) {
        Eigen::Map<Eigen::Vector3d>(jacobians[0] + 3 * i) = scale * (ea * a - e_hat);
      }
      if (jacobians[1] != nullptr) {
        Eigen::Map<Eigen::Vector3d>(jacobians[1] + 3 * i) = -scale * (ea * d + t * e_hat);
      }
      if (jacobians[2] != nullptr) jacobians[2][i] = -scale;
    }
    return true;
  }

 private:
  const std::vector<Eigen::Vector3d>* points_ = nullptr;
  const std::vector<int>* indices_ = nullptr;
  double huber_ = 0.0;
};

}  // namespace primgrasp::cylinder_detail
