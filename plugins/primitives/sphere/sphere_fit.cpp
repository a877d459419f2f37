#include "sphere_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>

#include <Eigen/Eigenvalues>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_sphere.h>

#include "common/levenberg_marquardt.h"
#include "common/param_writer.h"
#include "common/point_budget.h"
#include "common/ransac.h"
#include "common/status_writer.h"
#include "primgrasp/thread_scratch.h"
#include "sphere_residuals.h"

namespace primgrasp::sphere_detail {
namespace {

// Failures are written over the result's status in place, without a prefix (the detector's
// reason names the fit).
using plugin_support::set_failure;
constexpr const char* kFailure = "";

// PCL's sphere model, kept per thread and re-pointed at each fit's points.
using SeededSphereModel =
    plugin_support::SeededModel<pcl::SampleConsensusModelSphere<pcl::PointXYZ>>;

// The fit's buffers, kept per thread across fits (fit is const and may run on several threads
// at once; docs/architecture.md, "Buffers across frames").
struct Scratch {
  std::vector<int> sample, kept, refined;  // refined: cluster indices of the RANSAC inliers
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  pcl::IndicesPtr all = std::make_shared<pcl::Indices>();  // 0 .. cloud size - 1
  SeededSphereModel model{cloud};
  plugin_support::Ransac<pcl::PointXYZ> ransac;
};

// One fit of fit_sphere, step by step (docs/primitives.md, "Sphere"): each step a method, what it
// hands on in members. Writes into `out` (type, inliers and rmse already reset; the parameters
// only on success); a step that fails writes its reason and returns false, which ends the fit.
class SphereFit {
 public:
  SphereFit(const std::vector<Eigen::Vector3d>& points, const SphereFitOptions& o,
            std::uint64_t seed, FitResult& out)
      : points_(points), n_(static_cast<int>(points.size())), o_(o), seed_(seed), out_(out) {}

  void run() {
    if (!check_points() || !check_spread() || !ransac_hypothesis() || !refine() ||
        !reaches_equator() || !collect_inliers()) {
      return;
    }
    write_model();
  }

 private:
  // Enough points, all finite; their mean.
  bool check_points() {
    if (n_ < kMinPoints) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure, "%d points, need at least %d",
                  n_, kMinPoints);
      return false;
    }
    mean_ = Eigen::Vector3d::Zero();
    for (int i = 0; i < n_; ++i) {
      if (!points_[i].allFinite()) {
        set_failure(out_.status, Status::Code::kInvalidInput, kFailure, "point %d is not finite",
                    i);
        return false;
      }
      mean_ += points_[i];
    }
    mean_ /= n_;
    return true;
  }

  // A surface with depth: the spreads (std. dev.) along the principal axes, ascending, at least
  // 10 um -- far below any sensor's noise, so only (numerically) exact degeneracy is caught here;
  // noisy near-degenerate clusters fail the radius limits or the inlier ratio later.
  bool check_spread() {
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : points_) cov += (p - mean_) * (p - mean_).transpose();
    cov /= n_;
    const Eigen::Vector3d ev =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly)
            .eigenvalues()
            .cwiseMax(0.0)
            .cwiseSqrt();
    constexpr double kMinSpread = 1e-5;
    if (ev[1] < kMinSpread) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure,
                  "points are collinear (or coincident); a sphere needs a surface");
      return false;
    }
    if (ev[0] < kMinSpread) {
      set_failure(out_.status, Status::Code::kDegenerate, kFailure,
                  "points are coplanar; a sphere needs depth");
      return false;
    }
    return true;
  }

  // The RANSAC hypothesis in coordinates centred on the mean, for float precision, on the point
  // budget's even subsample (sample index k is cluster point sample[k]).
  bool ransac_hypothesis() {
    std::vector<int>& sample = scratch_.sample;
    plugin_support::even_sample(points_.size(), o_.max_points, sample);
    pcl::PointCloud<pcl::PointXYZ>& cloud = *scratch_.cloud;
    cloud.resize(sample.size());
    for (std::size_t k = 0; k < sample.size(); ++k) {
      cloud[k].getVector3fMap() = (points_[sample[k]] - mean_).cast<float>();
    }
    scratch_.all->resize(sample.size());
    std::iota(scratch_.all->begin(), scratch_.all->end(), 0);
    SeededSphereModel& model = scratch_.model;
    model.restart(scratch_.all, seed_);
    model.setRadiusLimits(o_.radius_min, o_.radius_max);
    plugin_support::Ransac<pcl::PointXYZ>& ransac = scratch_.ransac;
    if (!ransac.compute(model, o_.distance_threshold, o_.max_iterations) ||
        ransac.inliers().size() < 4) {
      set_failure(out_.status, Status::Code::kNoModel, kFailure,
                  "RANSAC found no sphere with radius in [%.1f mm, %.1f mm]",
                  1000.0 * o_.radius_min, 1000.0 * o_.radius_max);
      return false;
    }
    return true;
  }

  // Levenberg-Marquardt on the RANSAC inliers, radius bounded (not clamped afterwards): the solve
  // with the radius free; if its radius leaves [radius_min, radius_max], the solve with the
  // radius fixed at the nearer bound, from the RANSAC centre (the minimum on that bound;
  // plugin_support::levenberg_marquardt_bounded_last).
  bool refine() {
    const plugin_support::Ransac<pcl::PointXYZ>& ransac = scratch_.ransac;
    const Eigen::VectorXf& coeff = ransac.coefficients();
    std::vector<int>& refined = scratch_.refined;
    refined.clear();
    for (const auto k : ransac.inliers()) refined.push_back(static_cast<int>(scratch_.sample[k]));
    const int rows = plugin_support::padded_rows(refined.size(), o_.max_points);
    Eigen::Vector4d x;
    x << coeff[0] + mean_.x(), coeff[1] + mean_.y(), coeff[2] + mean_.z(),
        std::clamp(static_cast<double>(coeff[3]), o_.radius_min, o_.radius_max);
    const std::vector<Eigen::Vector3d>& points = points_;
    const bool solved = plugin_support::levenberg_marquardt_bounded_last(
        SphereResiduals<true>(points, refined, rows), x, o_.radius_min, o_.radius_max,
        [&points, &refined, rows](double radius) {
          return SphereResiduals<false>(points, refined, rows, radius);
        });
    center_ = x.head<3>();
    radius_ = x[3];
    if (!solved || !center_.allFinite() || !std::isfinite(radius_)) {
      set_failure(out_.status, Status::Code::kInternal, kFailure,
                  "sphere refinement gave a non-finite sphere");
      return false;
    }
    return true;
  }

  // Some point at or above the refined centre's height (base frame, +Z up): a ball shows at
  // least the half of it that faces the sensor, whose top is s_r above the centre. Points all
  // below it are a cap, the shell of a bowl (whose sphere's centre lies above its rim): not a
  // ball, and nothing at the equator or the pole that Table II's grasps hold.
  bool reaches_equator() {
    double top = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : points_) top = std::max(top, p.z());
    if (top >= center_.z()) return true;
    set_failure(out_.status, Status::Code::kNoModel, kFailure,
                "the points end %.1f mm below the best sphere's centre (r = %.1f mm): a cap, "
                "as a bowl is, not a ball",
                1000.0 * (center_.z() - top), 1000.0 * radius_);
    return false;
  }

  // The inliers of the refined sphere over the whole cluster and their squared distances; at
  // least min_inlier_ratio of the points.
  bool collect_inliers() {
    std::vector<int>& kept = scratch_.kept;
    sq_ = 0.0;
    kept.clear();
    for (int i = 0; i < n_; ++i) {
      const double d = (points_[i] - center_).norm() - radius_;
      if (std::abs(d) <= o_.distance_threshold) {
        kept.push_back(i);
        sq_ += d * d;
      }
    }
    out_.model.inliers.assign(kept.begin(), kept.end());
    const double ratio = static_cast<double>(out_.model.inliers.size()) / n_;
    if (out_.model.inliers.size() < 4 || ratio < o_.min_inlier_ratio) {
      set_failure(out_.status, Status::Code::kNoModel, kFailure,
                  "only %.0f%% of the points within %.1f mm of the best sphere (r = %.1f mm), "
                  "need %.0f%%",
                  100.0 * ratio, 1000.0 * o_.distance_threshold, 1000.0 * radius_,
                  100.0 * o_.min_inlier_ratio);
      return false;
    }
    return true;
  }

  // Written in place over the earlier model's entries (PrimitiveModel::set would search them).
  void write_model() {
    plugin_support::ParamWriter params(out_.model, 2);
    params.put("center", ParamType::kPoint, center_);
    params.put("radius", ParamType::kLength, {radius_});
    params.finish();
    out_.model.rmse = std::sqrt(sq_ / out_.model.inliers.size());
    plugin_support::set_ok(out_.status);
  }

  const std::vector<Eigen::Vector3d>& points_;
  const int n_;
  const SphereFitOptions& o_;
  const std::uint64_t seed_;
  FitResult& out_;
  Scratch& scratch_ = thread_scratch<Scratch>();
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d center_ = Eigen::Vector3d::Zero();
  double radius_ = 0.0;
  double sq_ = 0.0;  // the inliers' squared distances, summed
};

}  // namespace

void fit_sphere(const std::vector<Eigen::Vector3d>& points, const SphereFitOptions& o,
                std::uint64_t seed, FitResult& out) {
  plugin_support::begin_fit(out, "sphere");
  SphereFit(points, o, seed, out).run();
  plugin_support::end_fit(out);
}

}  // namespace primgrasp::sphere_detail
