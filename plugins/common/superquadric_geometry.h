// The geometry of a fitted superquadric (plugins/primitives/superquadric), shared by its fit,
// its grasp strategy and their tests: the inside-outside function, the radial distance and the
// surface point along a ray. Header-only, Eigen only; include only from a plugin's or a test's
// .cpp. Base frame, metres (primgrasp/types.h).
//
// In the superquadric's own frame (x, y, z) = R^T (p - center), with semi-axes a1, a2, a3 and
// shape exponents e1 (along z), e2 (in the x-y plane), the inside-outside function is
//   F(x, y, z) = ( |x/a1|^(2/e2) + |y/a2|^(2/e2) )^(e2/e1) + |z/a3|^(2/e1)
// (< 1 inside, 1 on the surface, > 1 outside). F is homogeneous: F(t q) = t^(2/e1) F(q), so the
// ray from the centre through q meets the surface at q * F(q)^(-e1/2).
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>  // determinant

#include "primgrasp/types.h"

namespace primgrasp::plugin_support {

struct SuperquadricShape {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // base frame, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: its x, y, z axes in base
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Ones();     // a1, a2, a3, m
  double e1 = 1.0;                                         // exponent along z
  double e2 = 1.0;                                         // exponent in the x-y plane

  bool valid() const {
    return center.allFinite() && rotation.allFinite() && semi_axes.allFinite() &&
           semi_axes.minCoeff() > 0.0 && std::isfinite(e1) && std::isfinite(e2) && e1 > 0.0 &&
           e2 > 0.0 &&
           (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
               1e-6 &&
           rotation.determinant() > 0.0;
  }

  // F of a point q given in the superquadric's own frame.
  double inside_outside_local(const Eigen::Vector3d& q) const {
    const Eigen::Vector3d s = q.cwiseQuotient(semi_axes).cwiseAbs();
    const double xy = std::pow(s.x(), 2.0 / e2) + std::pow(s.y(), 2.0 / e2);
    return std::pow(xy, e2 / e1) + std::pow(s.z(), 2.0 / e1);
  }

  Eigen::Vector3d to_local(const Eigen::Vector3d& p) const {
    return rotation.transpose() * (p - center);
  }

  // Radial distance of p (base frame) to the surface, m: the distance from p to where the ray
  // from the centre through p meets the surface, |q| |1 - F(q)^(-e1/2)|. Equal to the Euclidean
  // distance on a sphere; an upper bound of it elsewhere, close to it near the surface except
  // near sharp edges. 0 at the centre is replaced by the distance to the nearest face.
  double radial_distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d q = to_local(p);
    const double f = inside_outside_local(q);
    if (!(f > 0.0) || !std::isfinite(f)) return semi_axes.minCoeff();
    return q.norm() * std::abs(1.0 - std::pow(f, -0.5 * e1));
  }

  // How far from the centre the surface lies along the unit direction d (base frame), m.
  double reach(const Eigen::Vector3d& d) const {
    const double f = inside_outside_local(rotation.transpose() * d);
    return f > 0.0 && std::isfinite(f) ? std::pow(f, -0.5 * e1) : 0.0;
  }
};

// The shape of a model with "center", "rotation", "semi_axes" and "exponents" (the
// superquadric plugin's parameters, docs/primitives.md); false, `out` unspecified, when one is
// missing, of the wrong size or not finite, or a size or exponent is not > 0.
inline bool superquadric_from_model(const PrimitiveModel& model, SuperquadricShape& out) {
  const std::vector<double>* c = model.find("center");
  const std::vector<double>* r = model.find("rotation");
  const std::vector<double>* a = model.find("semi_axes");
  const std::vector<double>* e = model.find("exponents");
  if (c == nullptr || c->size() != 3 || r == nullptr || r->size() != 9 || a == nullptr ||
      a->size() != 3 || e == nullptr || e->size() != 2) {
    return false;
  }
  out.center = Eigen::Vector3d((*c)[0], (*c)[1], (*c)[2]);
  for (int i = 0; i < 9; ++i) out.rotation(i / 3, i % 3) = (*r)[static_cast<std::size_t>(i)];
  out.semi_axes = Eigen::Vector3d((*a)[0], (*a)[1], (*a)[2]);
  out.e1 = (*e)[0];
  out.e2 = (*e)[1];
  return out.valid();
}

}  // namespace primgrasp::plugin_support
