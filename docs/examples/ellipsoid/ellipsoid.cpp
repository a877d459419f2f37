// An out-of-tree primitive plugin: a least-squares ellipsoid (Eigen only). Its grasps come from
// the grasp strategy plugin beside it (ellipsoid_grasps.cpp), which reads this model layout.
//
// Model parameters (base frame, metres):
//   "center"    [x, y, z]
//   "semi_axes" [a, b, c]     ascending
//   "axes"      [9]           column-major 3x3 rotation; column k is the direction of semi_axes[k]
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "primgrasp/error.h"
#include "primgrasp/plugin.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/primitive.h"

namespace {
using namespace primgrasp;

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "ellipsoid",
  "description": "Least-squares ellipsoid primitive (docs/examples/ellipsoid). Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
      "minItems": 2, "maxItems": 2, "default": [0.0, 0.05],
      "description": "[lo, hi] of Delta (Eq. 5) claimed by the ellipsoid"},
    "min_points": {"type": "integer", "minimum": 9, "default": 20,
      "description": "fewest cluster points to fit"},
    "max_semi_axis": {"type": "number", "exclusiveMinimum": 0, "default": 0.3,
      "description": "largest semi-axis accepted, m"},
    "distance_threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
      "description": "inlier distance to the surface, m"}
  }
})json";

struct Options {
  Band band;
  int min_points = 20;
  double max_semi_axis = 0.3;
  double distance_threshold = 0.005;
};

// The algebraic least-squares ellipsoid of `points` about their centroid: centre `c`, semi-axes
// `s` ascending, `R` the rotation whose column k is the direction of s[k], `Q` the quadric
// (x-c)^T Q (x-c) = 1.
struct Fitted {
  Eigen::Vector3d c, s;
  Eigen::Matrix3d R, Q;
};

Status fit_quadric(const std::vector<Eigen::Vector3d>& points, double max_semi_axis, Fitted& e) {
  const int n = static_cast<int>(points.size());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= n;
  // Ax^2 + By^2 + Cz^2 + 2Dxy + 2Exz + 2Fyz + 2Gx + 2Hy + 2Iz = 1, about the centroid.
  Eigen::MatrixXd A(n, 9);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points[i] - mean;
    A.row(i) << p.x() * p.x(), p.y() * p.y(), p.z() * p.z(), 2 * p.x() * p.y(), 2 * p.x() * p.z(),
        2 * p.y() * p.z(), 2 * p.x(), 2 * p.y(), 2 * p.z();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 9) {
    return Status::Error(Status::Code::kDegenerate,
                         "points do not span a quadric (collinear or coplanar)");
  }
  const Eigen::VectorXd v = qr.solve(Eigen::VectorXd::Ones(n));
  Eigen::Matrix3d M;
  M << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  const Eigen::Vector3d g(v[6], v[7], v[8]);
  const Eigen::Vector3d c0 = -M.ldlt().solve(g);
  const double k = 1.0 + c0.dot(M * c0);  // (x-c0)^T M (x-c0) = k
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M / k);
  if (!c0.allFinite() || !(k > 0.0) || eig.info() != Eigen::Success ||
      !(eig.eigenvalues().minCoeff() > 0.0)) {
    return Status::Error(Status::Code::kNoModel, "the fitted quadric is not an ellipsoid");
  }
  const Eigen::Vector3d semi = eig.eigenvalues().cwiseSqrt().cwiseInverse();  // descending
  if (!(semi.maxCoeff() <= max_semi_axis)) {
    return Status::Error(Status::Code::kNoModel, "semi-axis " + std::to_string(semi.maxCoeff()) +
                                                     " m > " + std::to_string(max_semi_axis));
  }
  for (int j = 0; j < 3; ++j) {  // ascending semi-axes
    e.R.col(j) = eig.eigenvectors().col(2 - j);
    e.s[j] = semi[2 - j];
  }
  if (e.R.determinant() < 0) e.R.col(2) = -e.R.col(2);
  e.c = c0 + mean;
  e.Q = M / k;
  return Status::Ok();
}

class Ellipsoid final : public Primitive {
 public:
  explicit Ellipsoid(Options o) : o_(o) {}
  const std::string& type() const override { return type_; }
  Band band() const override { return o_.band; }

  // A new result every time, which is all the contract asks; an in-tree fit writes over the
  // earlier one's buffers instead (plugins/common/param_writer.h) to allocate nothing.
  void fit_into(const Cluster& cluster, const FitContext&, FitResult& out) const override {
    out = FitResult{};
    out.status = fit_points(cluster.points, out.model);
    if (!out.status.ok()) out.model = PrimitiveModel{};
  }

 private:
  Status fit_points(const std::vector<Eigen::Vector3d>& points, PrimitiveModel& model) const {
    const std::size_t n = points.size();
    if (n < static_cast<std::size_t>(o_.min_points)) {
      return Status::Error(
          Status::Code::kDegenerate,
          std::to_string(n) + " points, need at least " + std::to_string(o_.min_points));
    }
    for (const Eigen::Vector3d& p : points) {
      if (!p.allFinite()) {
        return Status::Error(Status::Code::kInvalidInput, "cluster has a non-finite point");
      }
    }
    Fitted e;
    const Status quadric = fit_quadric(points, o_.max_semi_axis, e);
    if (!quadric.ok()) return quadric;
    const double sse = collect_inliers(points, e, model.inliers);
    if (model.inliers.size() < static_cast<std::size_t>(o_.min_points)) {
      return Status::Error(Status::Code::kNoModel, "too few inliers");
    }
    model.type = type_;
    model.set("center", e.c, ParamType::kPoint);
    model.set("semi_axes", std::vector<double>{e.s[0], e.s[1], e.s[2]}, ParamType::kLengths);
    // R's columns, one after the other: the rows of R^T, a rotation
    model.set("axes", std::vector<double>(e.R.data(), e.R.data() + 9), ParamType::kRotation);
    model.rmse = std::sqrt(sse / static_cast<double>(model.inliers.size()));
    return Status::Ok();
  }

  // Inliers by the first-order distance |f(p)| / |grad f(p)|, f = (p-c)^T Q (p-c) - 1; returns
  // the sum of their squared distances.
  double collect_inliers(const std::vector<Eigen::Vector3d>& points, const Fitted& e,
                         std::vector<int>& inliers) const {
    double sse = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d d = points[i] - e.c;
      const double grad = (2.0 * e.Q * d).norm();
      const double dist = grad > 0.0 ? std::abs(d.dot(e.Q * d) - 1.0) / grad : 1e9;
      if (dist <= o_.distance_threshold) {
        inliers.push_back(static_cast<int>(i));
        sse += dist * dist;
      }
    }
    return sse;
  }

  const std::string type_ = "ellipsoid";
  Options o_;
};

// `config` arrives validated against kSchema with its defaults filled in.
std::unique_ptr<Primitive> make_ellipsoid(const nlohmann::json& config) {
  Options o;
  const nlohmann::json band = config.value("band", nlohmann::json::array({0.0, 0.05}));
  o.band = {band.at(0).get<double>(), band.at(1).get<double>()};
  if (!(o.band.lo < o.band.hi)) {
    throw ConfigError("`ellipsoid.band`: expected lo < hi, got " + band.dump());
  }
  o.min_points = config.value("min_points", o.min_points);
  o.max_semi_axis = config.value("max_semi_axis", o.max_semi_axis);
  o.distance_threshold = config.value("distance_threshold", o.distance_threshold);
  return std::make_unique<Ellipsoid>(o);
}

const PluginDescriptor* ellipsoid_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("ellipsoid", "0.1.0", kSchema, &make_ellipsoid);
  return &d;
}

}  // namespace

PRIMGRASP_PLUGIN(ellipsoid_descriptor)
