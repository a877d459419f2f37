// The cylinder's least-squares residuals for the Levenberg-Marquardt refinement (Sec. IV-B), in
// ceres::TinySolver's functor form (plugin_support::levenberg_marquardt), analytic derivatives,
// over a chart of the cylinder's five degrees of freedom. Internal to the plugin.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "common/levenberg_marquardt.h"

namespace primgrasp::cylinder_detail {

// The cylinders near a start (point c0 on the axis, unit axis a0), with b1, b2 an orthonormal
// basis of the plane normal to a0, by x = (x0, x1, x2, x3):
//   point on the axis  c = c0 + x0 b1 + x1 b2  (where the axis crosses the plane through c0
//                                               normal to a0),
//   axis               a = m / |m|,  m = a0 + x2 b1 + x3 b2  (any axis within 90 deg of a0).
// x = 0 is the start. Four numbers for the axis line's four degrees of freedom: no direction of
// x leaves the residuals unchanged, so the normal equations are regular.
struct CylinderChart {
  Eigen::Vector3d c0, a0, b1, b2;
  CylinderChart(const Eigen::Vector3d& point, const Eigen::Vector3d& unit_axis)
      : c0(point), a0(unit_axis), b1(unit_axis.unitOrthogonal()), b2(unit_axis.cross(b1)) {}
  Eigen::Vector3d point(const double* x) const { return c0 + x[0] * b1 + x[1] * b2; }
  Eigen::Vector3d direction(const double* x) const { return a0 + x[2] * b1 + x[3] * b2; }  // m
};

// Parameters: the chart's x (4) and, when kFreeRadius, the radius R (x[4]); else R is fixed.
// Residual i, for point p_i (points[indices[i]]), d = p_i - c, t = d.a, e = d - t a:
// r_i = |e| - R, robustified by Huber of scale `huber` (0: none) through
// plugin_support::huber_residual, so that the sum of squares is the Huber cost. With
// e^ = e / |e|: dr/dc = (e^.a) a - e^, dr/da = -(e^.a) d - t e^, da/dm = (I - a a^T) / |m|,
// dr/dR = -1, each times the Huber factor. Rows from indices.size() to `rows` are zero
// (plugin_support::padded_rows).
template <bool kFreeRadius>
class CylinderResiduals {
 public:
  using Scalar = double;
  enum { NUM_RESIDUALS = Eigen::Dynamic, NUM_PARAMETERS = kFreeRadius ? 5 : 4 };

  // `chart`, `points` and `indices` are held by reference and must outlive the solve.
  CylinderResiduals(const CylinderChart& chart, const std::vector<Eigen::Vector3d>& points,
                    const std::vector<int>& indices, double huber, int rows,
                    double fixed_radius = 0.0)
      : chart_(chart),
        points_(points),
        indices_(indices),
        huber_(huber),
        rows_(rows),
        fixed_radius_(fixed_radius) {}

  int NumResiduals() const { return rows_; }

  bool operator()(const double* x, double* residuals, double* jacobian) const {
    const Eigen::Vector3d c = chart_.point(x);
    const Eigen::Vector3d m = chart_.direction(x);
    const double inv_m = 1.0 / m.norm();
    const Eigen::Vector3d a = m * inv_m;
    const double radius = kFreeRadius ? x[4] : fixed_radius_;
    // (I - a a^T) b / |m|: the axis' derivatives along the chart's x2 and x3.
    const Eigen::Vector3d da2 = (chart_.b1 - a.dot(chart_.b1) * a) * inv_m;
    const Eigen::Vector3d da3 = (chart_.b2 - a.dot(chart_.b2) * a) * inv_m;
    const std::size_t n = indices_.size();
    const std::size_t rows = static_cast<std::size_t>(rows_);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d = points_[static_cast<std::size_t>(indices_[i])] - c;
      const double t = d.dot(a);
      const Eigen::Vector3d e = d - t * a;
      // The tiny constant keeps the derivative finite for a point exactly on the axis.
      const double norm_e = std::sqrt(e.squaredNorm() + 1e-18);
      double scale = 1.0;
      residuals[i] = plugin_support::huber_residual(norm_e - radius, huber_, &scale);
      if (jacobian == nullptr) continue;
      const Eigen::Vector3d e_hat = e / norm_e;
      const double ea = e_hat.dot(a);
      const Eigen::Vector3d dc = scale * (ea * a - e_hat);
      const Eigen::Vector3d da = -scale * (ea * d + t * e_hat);
      jacobian[0 * rows + i] = dc.dot(chart_.b1);
      jacobian[1 * rows + i] = dc.dot(chart_.b2);
      jacobian[2 * rows + i] = da.dot(da2);
      jacobian[3 * rows + i] = da.dot(da3);
      if (kFreeRadius) jacobian[4 * rows + i] = -scale;
    }
    for (std::size_t i = n; i < rows; ++i) {
      residuals[i] = 0.0;
      if (jacobian == nullptr) continue;
      for (int k = 0; k < NUM_PARAMETERS; ++k) jacobian[k * rows + i] = 0.0;
    }
    return true;
  }

 private:
  const CylinderChart& chart_;
  const std::vector<Eigen::Vector3d>& points_;
  const std::vector<int>& indices_;
  double huber_;
  int rows_;
  double fixed_radius_;
};

}  // namespace primgrasp::cylinder_detail
