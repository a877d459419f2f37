// The superquadric fit (docs/primitives.md, "Superquadric"): principal axes of the cluster, a few
// bounded Ceres solves from shape starts along them, the best kept, inliers over every point.
// The only translation unit of the plugin that includes Ceres.
#include "superquadric_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "common/param_writer.h"
#include "common/point_budget.h"
#include "common/status_writer.h"
#include "common/superquadric_geometry.h"
#include "common/support_clearance.h"

namespace primgrasp::superquadric_detail {
namespace {

using plugin_support::set_failure;
using plugin_support::SuperquadricShape;
constexpr const char* kFailure = "";

// One point's residual over the blocks (semi-axes a (3), exponents e1 e2 (2), centre t (3),
// rotation w (3, angle-axis, superquadric frame to base)). q = R(w)^T (p - t); F as in
// common/superquadric_geometry.h, its squares offset by kEps so that the derivatives stay finite
// at q = 0 (|x|^(2/e) as (x^2 + kEps)^(1/e)).
class PointResidual {
 public:
  PointResidual(const Eigen::Vector3d& p, Residual kind) : p_(p), kind_(kind) {}

  template <typename T>
  bool operator()(const T* a, const T* e, const T* t, const T* w, T* r) const {
    const T d[3] = {T(p_.x()) - t[0], T(p_.y()) - t[1], T(p_.z()) - t[2]};
    const T back[3] = {-w[0], -w[1], -w[2]};
    T q[3];
    ceres::AngleAxisRotatePoint(back, d, q);
    const T eps(kEps);
    const T sx = q[0] / a[0], sy = q[1] / a[1], sz = q[2] / a[2];
    const T xy = pow(sx * sx + eps, T(1.0) / e[1]) + pow(sy * sy + eps, T(1.0) / e[1]);
    const T f = pow(xy, e[1] / e[0]) + pow(sz * sz + eps, T(1.0) / e[0]);
    if (kind_ == Residual::kRadial) {
      const T norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + eps);
      r[0] = norm * (T(1.0) - pow(f, T(-0.5) * e[0]));
    } else {
      r[0] = sqrt(a[0] * a[1] * a[2]) * (pow(f, e[0]) - T(1.0));
    }
    return true;
  }

 private:
  static constexpr double kEps = 1e-12;
  Eigen::Vector3d p_;
  Residual kind_;
};

// The size prior: sqrt(n) * weight * (a1 + a2 + a3), m. Points pin the visible surface; the
// hidden side of a one-sided view is pinned by none, and a larger superquadric whose front
// matches fits as well as the true one. The prior takes the smallest of those.
struct SizePrior {
  template <typename T>
  bool operator()(const T* a, T* r) const {
    r[0] = T(weight) * (a[0] + a[1] + a[2]);
    return true;
  }
  double weight = 0.0;
};

// The extent hinge: a superquadric larger than the points in a direction they span would have
// shown points there. Residual k, for the k-th axis u_k of R(w): weight * max(0, a_k - h_k -
// margin), where h_k is the half range of (p - t) . u_k over the points when u_k lies across the
// view (within 60 deg of perpendicular to it: the silhouette spans the whole object), else the
// farthest |(p - t) . u_k| (along the view only the front surface has points, which the true and
// a deeper superquadric share: there only the size prior and the bounds act).
class ExtentHinge {
 public:
  ExtentHinge(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& sample,
              const Eigen::Vector3d& view, double margin, double weight)
      : points_(points), sample_(sample), view_(view), margin_(margin), weight_(weight) {}

  template <typename T>
  bool operator()(const T* a, const T* t, const T* w, T* r) const {
    for (int k = 0; k < 3; ++k) {
      T unit[3] = {T(0.0), T(0.0), T(0.0)};
      unit[k] = T(1.0);
      T u[3];
      ceres::AngleAxisRotatePoint(w, unit, u);
      T lo(0.0), hi(0.0);
      for (const int i : sample_) {
        const Eigen::Vector3d& p = points_[static_cast<std::size_t>(i)];
        const T proj =
            (T(p.x()) - t[0]) * u[0] + (T(p.y()) - t[1]) * u[1] + (T(p.z()) - t[2]) * u[2];
        if (proj < lo) lo = proj;
        if (proj > hi) hi = proj;
      }
      const T along_view = u[0] * view_.x() + u[1] * view_.y() + u[2] * view_.z();
      const bool across = along_view < T(kAcross) && along_view > T(-kAcross);
      const T far = across ? T(0.5) * (hi - lo) : (hi > -lo ? hi : -lo);
      const T excess = a[k] - far - T(margin_);
      r[k] = excess > T(0.0) ? T(weight_) * excess : T(0.0);
    }
    return true;
  }

 private:
  static constexpr double kAcross = 0.5;  // cos(60 deg)
  const std::vector<Eigen::Vector3d>& points_;
  const std::vector<int>& sample_;
  Eigen::Vector3d view_;
  double margin_;
  double weight_;
};

// The support hinge: the superquadric stops at the support plane under the cluster (z = support
// in the base frame), where its hidden bottom is: the centre's height minus the reach of the
// surface straight down, F(R^T (-z))^(-e1/2), at least support - margin. Residual: weight *
// max(0, support - margin - bottom).
class SupportHinge {
 public:
  SupportHinge(double support, double margin, double weight)
      : floor_(support - margin), weight_(weight) {}

  template <typename T>
  bool operator()(const T* a, const T* e, const T* t, const T* w, T* r) const {
    const T down[3] = {T(0.0), T(0.0), T(-1.0)};
    const T back[3] = {-w[0], -w[1], -w[2]};
    T q[3];
    ceres::AngleAxisRotatePoint(back, down, q);
    const T eps(1e-12);
    const T sx = q[0] / a[0], sy = q[1] / a[1], sz = q[2] / a[2];
    const T xy = pow(sx * sx + eps, T(1.0) / e[1]) + pow(sy * sy + eps, T(1.0) / e[1]);
    const T f = pow(xy, e[1] / e[0]) + pow(sz * sz + eps, T(1.0) / e[0]);
    const T bottom = t[2] - pow(f, T(-0.5) * e[0]);
    const T below = T(floor_) - bottom;
    r[0] = below > T(0.0) ? T(weight_) * below : T(0.0);
    return true;
  }

 private:
  double floor_;
  double weight_;
};

// The parameters of one solve, in Ceres' blocks.
struct Params {
  std::array<double, 3> a{};
  std::array<double, 2> e{};
  std::array<double, 3> t{};
  std::array<double, 3> w{};
  double cost = std::numeric_limits<double>::infinity();
};

// The cluster's principal axes and what the starts and bounds are made of.
struct Frame {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns, right-handed, ascending spread
  Eigen::Vector3d spread = Eigen::Vector3d::Zero();    // std. dev. along each axis, m
  Eigen::Vector3d half = Eigen::Vector3d::Zero();      // half range along each axis, m
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();       // centre of the ranges, base frame
  Eigen::Vector3d low = Eigen::Vector3d::Zero();       // bounding box of the points, base frame
  Eigen::Vector3d high = Eigen::Vector3d::Zero();
};

Eigen::Vector3d angle_axis(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d rotation_of(const std::array<double, 3>& w) {
  const Eigen::Vector3d v(w[0], w[1], w[2]);
  const double angle = v.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

// One fit of fit_superquadric, step by step; each step a method that writes its failure and
// returns false, which ends the fit.
class SuperquadricFit {
 public:
  SuperquadricFit(const Cluster& cluster, const SuperquadricFitOptions& o, FitResult& out)
      : cluster_(cluster),
        points_(cluster.points),
        n_(static_cast<int>(cluster.points.size())),
        o_(o),
        out_(out) {}

  void run() {
    if (!check_points() || !principal_axes() || !check_extent() || !solve_starts() ||
        !collect_inliers()) {
      return;
    }
    write_model();
  }

 private:
  bool check_points() {
    if (n_ < kMinPoints) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure, "%d points, need at least %d",
                  n_, kMinPoints);
      return false;
    }
    for (int i = 0; i < n_; ++i) {
      if (!points_[static_cast<std::size_t>(i)].allFinite()) {
        set_failure(out_.status, Status::Code::kInvalidInput, kFailure, "point %d is not finite",
                    i);
        return false;
      }
    }
    return true;
  }

  // Mean, principal axes (right-handed) and the ranges of the points along them.
  bool principal_axes() {
    Frame& f = frame_;
    for (const Eigen::Vector3d& p : points_) f.mean += p;
    f.mean /= n_;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : points_) cov += (p - f.mean) * (p - f.mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / n_);
    f.axes = eig.eigenvectors();
    if (f.axes.determinant() < 0.0) f.axes.col(0) = -f.axes.col(0);
    f.spread = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    f.low = lo;
    f.high = hi;
    for (const Eigen::Vector3d& p : points_) {
      const Eigen::Vector3d q = f.axes.transpose() * (p - f.mean);
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
      f.low = f.low.cwiseMin(p);
      f.high = f.high.cwiseMax(p);
    }
    f.half = 0.5 * (hi - lo);
    f.mid = f.mean + f.axes * (0.5 * (hi + lo));
    return true;
  }

  // A surface with depth (as the sphere fit: spreads of at least 10 um), and larger than the
  // smallest superquadric.
  bool check_extent() {
    constexpr double kMinSpread = 1e-5;
    if (frame_.spread[1] < kMinSpread) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure,
                  "points are collinear (or coincident); a superquadric needs a surface");
      return false;
    }
    if (frame_.spread[0] < kMinSpread) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure,
                  "points are coplanar; a superquadric needs depth");
      return false;
    }
    size_hi_ = std::min(o_.size_max, o_.extent_factor * frame_.half.maxCoeff());
    if (!(size_hi_ > o_.size_min)) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure,
                  "the cluster's largest half extent is %.1f mm; the semi-axes are bounded by "
                  "%.1f mm, below size_min %.1f mm",
                  1000.0 * frame_.half.maxCoeff(), 1000.0 * size_hi_, 1000.0 * o_.size_min);
      return false;
    }
    return true;
  }

  // The starts: an ellipsoid and a box in the principal axes, and a cylinder-like shape (flat
  // ends, round section) with its z along each principal axis in turn. The centre starts behind
  // the visible surface: the ranges' centre moved against the view by the half range along the
  // axis nearest the view, whose semi-axis starts at twice that range (the hidden half).
  std::vector<Params> starts() const {
    const Frame& f = frame_;
    int view_axis = 0;
    (f.axes.transpose() * o_.view_direction).cwiseAbs().maxCoeff(&view_axis);
    Eigen::Vector3d size = f.half;
    size[view_axis] = 2.0 * f.half[view_axis];
    const Eigen::Vector3d centre = f.mid - f.half[view_axis] * o_.view_direction;
    // z of the superquadric along principal axis k: (k+1, k+2, k) as its x, y, z, right-handed.
    auto start = [&](int k, double e1, double e2) {
      Params s;
      Eigen::Matrix3d r;
      r << f.axes.col((k + 1) % 3), f.axes.col((k + 2) % 3), f.axes.col(k);
      for (int i = 0; i < 3; ++i) {
        s.a[i] = std::clamp(size[(k + 1 + i) % 3], o_.size_min, size_hi_);
        s.t[i] = centre[i];
      }
      const Eigen::Vector3d w = angle_axis(r);
      s.w = {w.x(), w.y(), w.z()};
      s.e = {std::clamp(e1, o_.exponent_min, o_.exponent_max),
             std::clamp(e2, o_.exponent_min, o_.exponent_max)};
      return s;
    };
    constexpr double kRound = 1.0, kFlat = 0.3;
    return {start(2, kRound, kRound), start(2, kFlat, kFlat), start(0, kFlat, kRound),
            start(1, kFlat, kRound), start(2, kFlat, kRound)};
  }

  void solve(Params& s) const {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    const double scale = o_.residual == Residual::kRadial
                             ? o_.distance_threshold
                             : 2.0 * o_.distance_threshold * std::sqrt(frame_.half.maxCoeff());
    ceres::HuberLoss loss(scale);
    for (const int i : sample_) {
      auto* cost = new ceres::AutoDiffCostFunction<PointResidual, 1, 3, 2, 3, 3>(
          new PointResidual(points_[static_cast<std::size_t>(i)], o_.residual));
      problem.AddResidualBlock(cost, &loss, s.a.data(), s.e.data(), s.t.data(), s.w.data());
    }
    if (o_.size_prior > 0.0) {
      SizePrior* prior = new SizePrior;
      prior->weight = o_.size_prior * std::sqrt(static_cast<double>(sample_.size()));
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SizePrior, 1, 3>(prior), nullptr,
                               s.a.data());
    }
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ExtentHinge, 3, 3, 3, 3>(
            new ExtentHinge(points_, sample_, o_.view_direction, o_.distance_threshold,
                            std::sqrt(static_cast<double>(sample_.size())))),
        nullptr, s.a.data(), s.t.data(), s.w.data());
    if (std::isfinite(support_)) {
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<SupportHinge, 1, 3, 2, 3, 3>(new SupportHinge(
              support_, o_.distance_threshold, std::sqrt(static_cast<double>(sample_.size())))),
          nullptr, s.a.data(), s.e.data(), s.t.data(), s.w.data());
    }
    set_bounds(problem, s);
    ceres::Solver::Options so;
    so.max_num_iterations = o_.max_iterations;
    so.linear_solver_type = ceres::DENSE_QR;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    s.cost =
        summary.IsSolutionUsable() ? summary.final_cost : std::numeric_limits<double>::infinity();
  }

  // Sizes in [size_min, min(size_max, extent_factor * largest half extent)]: the hidden half of a
  // one-sided view is not constrained by any point, so its semi-axis is held to the object's
  // visible size. Exponents in [exponent_min, exponent_max]; the centre within the points'
  // bounding box grown by the largest semi-axis allowed.
  void set_bounds(ceres::Problem& problem, Params& s) const {
    for (int i = 0; i < 3; ++i) {
      problem.SetParameterLowerBound(s.a.data(), i, o_.size_min);
      problem.SetParameterUpperBound(s.a.data(), i, size_hi_);
      problem.SetParameterLowerBound(s.t.data(), i, frame_.low[i] - size_hi_);
      problem.SetParameterUpperBound(s.t.data(), i, frame_.high[i] + size_hi_);
    }
    for (int i = 0; i < 2; ++i) {
      problem.SetParameterLowerBound(s.e.data(), i, o_.exponent_min);
      problem.SetParameterUpperBound(s.e.data(), i, o_.exponent_max);
    }
  }

  // Every start solved on the point budget's subsample; the one whose objective over the whole
  // cluster is lowest wins, the first on a tie (a start can end in a local minimum that suits
  // the subsample and not the object).
  bool solve_starts() {
    plugin_support::even_sample(points_.size(), o_.max_points, sample_);
    if (o_.stop_at_support) support_ = plugin_support::support_height(cluster_);
    double best = std::numeric_limits<double>::infinity();
    Params winner;
    for (Params& s : starts()) {
      solve(s);
      if (!std::isfinite(s.cost)) continue;
      const SuperquadricShape shape = shape_of(s);
      const double cost = shape.valid() ? full_cost(shape) : best;
      if (cost < best) {
        best = cost;
        shape_ = shape;
        winner = s;
      }
    }
    polish(winner, best);
    if (!std::isfinite(best)) {
      set_failure(out_.status, Status::Code::kInternal, kFailure,
                  "the superquadric solve gave no finite superquadric");
      return false;
    }
    return true;
  }

  // The winner solved again on kPolishFactor times the point budget, kept if that lowers the
  // objective over the whole cluster: the starts' subsample is small, and a stride can leave a
  // stripe of the surface out.
  void polish(Params winner, double& best) {
    if (!std::isfinite(best) || o_.max_points <= 0 ||
        points_.size() <= static_cast<std::size_t>(o_.max_points)) {
      return;
    }
    constexpr int kPolishFactor = 2;
    plugin_support::even_sample(points_.size(), kPolishFactor * o_.max_points, sample_);
    solve(winner);
    if (!std::isfinite(winner.cost)) return;
    const SuperquadricShape shape = shape_of(winner);
    const double cost = shape.valid() ? full_cost(shape) : best;
    if (cost < best) {
      best = cost;
      shape_ = shape;
    }
  }

  static SuperquadricShape shape_of(const Params& s) {
    SuperquadricShape shape;
    shape.center = Eigen::Vector3d(s.t[0], s.t[1], s.t[2]);
    shape.rotation = rotation_of(s.w);
    shape.semi_axes = Eigen::Vector3d(s.a[0], s.a[1], s.a[2]);
    shape.e1 = s.e[0];
    shape.e2 = s.e[1];
    return shape;
  }

  // The solve's objective on every point, in radial distances: the Huber loss of each plus the
  // size prior at the cluster's size.
  double full_cost(const SuperquadricShape& shape) const {
    const double delta = o_.distance_threshold;
    double sum = 0.0;
    for (const Eigen::Vector3d& p : points_) {
      const double r = shape.radial_distance(p);
      sum += r <= delta ? r * r : 2.0 * delta * r - delta * delta;
    }
    const double prior = o_.size_prior * shape.semi_axes.sum();
    return 0.5 * sum + 0.5 * prior * prior * static_cast<double>(n_);
  }

  // The inliers over the whole cluster: radial distance within distance_threshold; at least
  // min_inlier_ratio of the points.
  bool collect_inliers() {
    sq_ = 0.0;
    out_.model.inliers.clear();
    for (int i = 0; i < n_; ++i) {
      const double d = shape_.radial_distance(points_[static_cast<std::size_t>(i)]);
      if (d <= o_.distance_threshold) {
        out_.model.inliers.push_back(i);
        sq_ += d * d;
      }
    }
    const double ratio = static_cast<double>(out_.model.inliers.size()) / n_;
    if (out_.model.inliers.size() < 4 || ratio < o_.min_inlier_ratio) {
      set_failure(out_.status, Status::Code::kNoModel, kFailure,
                  "only %.0f%% of the points within %.1f mm of the best superquadric, need %.0f%%",
                  100.0 * ratio, 1000.0 * o_.distance_threshold, 100.0 * o_.min_inlier_ratio);
      return false;
    }
    return true;
  }

  void write_model() {
    plugin_support::ParamWriter params(out_.model, 4);
    params.put("center", ParamType::kPoint, shape_.center);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> rows = shape_.rotation;
    params.put("rotation", ParamType::kRotation, rows.data(), rows.data() + 9);
    params.put("semi_axes", ParamType::kLengths, shape_.semi_axes);
    params.put("exponents", ParamType::kValues, {shape_.e1, shape_.e2});
    params.finish();
    out_.model.rmse = std::sqrt(sq_ / static_cast<double>(out_.model.inliers.size()));
    plugin_support::set_ok(out_.status);
  }

  const Cluster& cluster_;
  const std::vector<Eigen::Vector3d>& points_;
  const int n_;
  const SuperquadricFitOptions& o_;
  FitResult& out_;
  Frame frame_;
  double size_hi_ = 0.0;
  std::vector<int> sample_;
  double support_ = kNaN;  // the support's height under the cluster, NaN: none
  SuperquadricShape shape_;
  double sq_ = 0.0;
};

}  // namespace

void fit_superquadric(const Cluster& cluster, const SuperquadricFitOptions& o, FitResult& out) {
  plugin_support::begin_fit(out, "superquadric");
  SuperquadricFit(cluster, o, out).run();
  plugin_support::end_fit(out);
}

}  // namespace primgrasp::superquadric_detail
