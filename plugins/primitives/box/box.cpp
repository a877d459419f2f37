// The box primitive: PCA, plane decomposition and oriented bounding box (Sec. IV-B-3).
#include "box.h"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>

#include <Eigen/Eigenvalues>

#include "box_internal.h"
#include "primgrasp/thread_scratch.h"
#include "common/param_writer.h"
#include "common/point_budget.h"
#include "common/plugin_config.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

constexpr const char* kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "box primitive (plane decomposition, Sec. IV-B-3)",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "band": {
      "description": "Delta interval (lo, hi] claimed by the box (Table I)",
      "type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
      "minItems": 2, "maxItems": 2, "default": [0.40, 1.0]
    },
    "plane": {
      "description": "the RANSAC plane extraction of the decomposition (Table IV), then least squares",
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "distance_threshold": {"description": "RANSAC inlier distance, m", "type": "number",
                               "exclusiveMinimum": 0, "default": 0.005},
        "max_iterations": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 1000},
        "max_points": {"description": "point budget: RANSAC draws and scores planes on an even subsample of at most this many points of the cluster; the least squares, the inliers and the oriented box's rotation search use every point or the same subsample (0: all points)",
                       "type": "integer", "minimum": 0, "maximum": 1000000, "default": 2000},
        "min_points": {"description": "a plane needs at least this many inliers",
                       "type": "integer", "minimum": 3, "maximum": 1000000, "default": 30},
        "min_fraction": {"description": "... and at least this fraction of the cluster",
                         "type": "number", "minimum": 0, "maximum": 1, "default": 0.05}
      },
      "default": {}
    },
    "remaining_ratio": {"description": "rho: stop when fewer than rho * N points remain",
                        "type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.10},
    "max_planes": {"description": "at most this many planes are extracted (a box shows at most 3 faces; more absorb noise)", "type": "integer", "minimum": 1, "maximum": 20, "default": 6}
  }
})json";

// The ranges are the schema's; only the band's lo < hi relates values.
box::BoxOptions parse_options(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "box");
  box::BoxOptions o;
  o.band = c.band();
  o.distance_threshold = c.number("plane.distance_threshold");
  o.max_iterations = c.integer("plane.max_iterations");
  o.max_points = c.integer("plane.max_points");
  o.min_plane_points = c.integer("plane.min_points");
  o.min_plane_fraction = c.number("plane.min_fraction");
  o.remaining_ratio = c.number("remaining_ratio");
  o.max_planes = c.integer("max_planes");
  return o;
}

// Eigenvector signs are arbitrary; fix them so that the output is reproducible.
Eigen::Vector3d canonical(Eigen::Vector3d v) {
  Eigen::Index i = 0;
  v.cwiseAbs().maxCoeff(&i);
  return v[i] < 0.0 ? Eigen::Vector3d(-v) : v;
}

class BoxPrimitive final : public Primitive {
 public:
  explicit BoxPrimitive(const box::BoxOptions& options) : options_(options) {}

  const std::string& type() const override { return type_; }
  Band band() const override { return options_.band; }

  // The distance to the surface of the box the fitted planes bound: its axes are the largest
  // plane's normal, the next plane's normal made orthogonal to it (v1 when there is one plane)
  // and their cross product; its extents are those of `points` along them. Not the obb_*, which
  // a compared fit leaves out (complete()), nor the smallest enclosing box, which on a 2.5D view
  // is not unique (CGAL's is turned 10-20 degrees off the faces of the mOSD boxes).
  void surface_distances_into(const PrimitiveModel& model,
                              const std::vector<Eigen::Vector3d>& points,
                              std::vector<double>& d) const override {
    d.clear();
    auto vec3 = [&](std::string_view name, Eigen::Vector3d& v) {
      const std::vector<double>* values = model.find(name);
      if (values != nullptr && values->size() == 3) {
        v = Eigen::Vector3d((*values)[0], (*values)[1], (*values)[2]);
        return v.allFinite() && v.norm() > 0.5;
      }
      return false;
    };
    Eigen::Vector3d n0, n1 = Eigen::Vector3d::Zero();
    if (points.empty() || !vec3("plane_0_normal", n0)) return;
    n0.normalize();
    Eigen::Vector3d second;
    if (vec3("plane_1_normal", second) || vec3("v1", second)) {
      n1 = second - second.dot(n0) * n0;
    }
    if (!(n1.allFinite() && n1.norm() > 0.1)) n1 = n0.unitOrthogonal();
    n1.normalize();
    Eigen::Matrix3d axes;  // rows
    axes.row(0) = n0;
    axes.row(1) = n1;
    axes.row(2) = n0.cross(n1);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = -lo;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d q = axes * p;
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const Eigen::Vector3d center = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    d.reserve(points.size());
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d out = (axes * p - center).cwiseAbs() - half;  // > 0: outside
      d.push_back(out.maxCoeff() <= 0.0 ? -out.maxCoeff() : out.cwiseMax(0.0).norm());
    }
  }

  // Over an earlier result: its parameters' strings and vectors, its inliers and this thread's
  // planes reused (Primitive::fit_into).
  void fit_into(const Cluster& cluster, const FitContext& context, FitResult& out) const override {
    plugin_support::begin_fit(out, type_);
    out.status = fit_model(cluster, context, out.model);
    plugin_support::end_fit(out);
  }

  // The oriented box a compared fit left out, in the place fit() puts it (after v1).
  Status complete(PrimitiveModel& model, const Cluster& cluster,
                  const FitContext& context) const override {
    if (model.type != type_ || model.find("v1") == nullptr) {
      return Status::Error(Status::Code::kInvalidInput, "box: complete() needs a box model");
    }
    if (model.find("obb_extents") != nullptr) return Status::Ok();  // already complete
    // The face of the box: the plane with the most inliers (the first of equals).
    Eigen::Vector3d face = Eigen::Vector3d::Constant(kNaN);
    double most = -1.0;
    const double k = model.scalar("num_planes");
    for (int i = 0; std::isfinite(k) && i < static_cast<int>(std::min(k, 20.0)); ++i) {
      const std::string prefix = "plane_" + std::to_string(i) + "_";
      const double count = model.scalar(prefix + "points");
      if (std::isfinite(count) && count > most) {
        most = count;
        face = model.vec3(prefix + "normal");
      }
    }
    // The three parameters built in a model kept per thread, then moved into `model`.
    struct ObbScratch {
      PrimitiveModel obb;
    };
    PrimitiveModel& obb = thread_scratch<ObbScratch>().obb;
    plugin_support::ParamWriter obb_params(obb, 3);
    const Status s = put_oriented_box(obb_params, cluster, face, context);
    if (!s.ok()) return s;
    obb_params.finish();
    auto at = model.params.begin();
    while (at != model.params.end() && at->name != "v1") ++at;
    // Moved in: the obb's strings and vectors become the model's (the fit reserved their room).
    model.params.insert(at + 1, std::make_move_iterator(obb.params.begin()),
                        std::make_move_iterator(obb.params.end()));
    return Status::Ok();
  }

 private:
  // The fit's steps into `model` (type, inliers and rmse already reset), the parameters
  // written in place: the checks, the PCA (v0, v1), the planes with outward normals, the model.
  Status fit_model(const Cluster& cluster, const FitContext& context, PrimitiveModel& model) const {
    const std::vector<Eigen::Vector3d>& pts = cluster.points;
    Status s = check_points(pts);
    if (!s.ok()) return s;
    Eigen::Vector3d b_c = Eigen::Vector3d::Zero(), v0 = b_c, v1 = b_c;
    s = principal_axes(pts, b_c, v0, v1);
    if (!s.ok()) return s;
    struct Scratch {
      std::vector<box::Plane> planes;  // kept per thread (docs/architecture.md)
    };
    std::vector<box::Plane>& planes = thread_scratch<Scratch>().planes;
    s = box::decompose_planes(pts, options_, context.seed, planes);
    if (!s.ok()) return s;
    orient_outward(planes, b_c);
    // centroid, v0, v1, the oriented box's three, num_planes, three per plane (the oriented
    // box's room reserved also in a compared fit, for complete() to add them).
    plugin_support::ParamWriter params(model, 10 + 3 * planes.size());
    params.put("centroid", ParamType::kPoint, b_c);
    params.put("v0", ParamType::kDirection, v0);
    params.put("v1", ParamType::kDirection, v1);
    // The oriented box: left to complete() when the model is only compared
    // (FitContext::for_comparison), since only a winner needs it.
    if (!context.for_comparison) {
      s = put_oriented_box(params, cluster, largest(planes).normal, context);
      if (!s.ok()) return s;
    }
    params.put("num_planes", ParamType::kCount, {static_cast<double>(planes.size())});
    put_planes(params, planes, model.inliers);
    params.finish();
    model.rmse = rmse(pts, planes, model.inliers);
    return finite_parameters(model);
  }

  // At least 10 points, all finite.
  static Status check_points(const std::vector<Eigen::Vector3d>& pts) {
    if (pts.size() < 10) {
      return Status::Error(Status::Code::kDegenerate,
                           std::to_string(pts.size()) + " points, need at least 10");
    }
    for (const Eigen::Vector3d& p : pts) {
      if (!p.allFinite()) {
        return Status::Error(Status::Code::kInvalidInput, "cluster has a non-finite point");
      }
    }
    return Status::Ok();
  }

  // PCA of the whole cluster: its centroid b_c, and v0, v1 the eigenvectors of the smallest and
  // middle eigenvalues (ascending, as Sec. IV-A numbers them). A cluster thinner than half the
  // plane threshold across its main axis is a line.
  Status principal_axes(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& b_c,
                        Eigen::Vector3d& v0, Eigen::Vector3d& v1) const {
    const double n = static_cast<double>(pts.size());
    b_c = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : pts) b_c += p;
    b_c /= n;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : pts) cov += (p - b_c) * (p - b_c).transpose();
    cov /= n;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.info() != Eigen::Success) {
      return Status::Error(Status::Code::kInternal, "eigen-decomposition of the covariance failed");
    }
    const double spread = std::sqrt(std::max(eig.eigenvalues()[1], 0.0));
    if (spread < 0.5 * options_.distance_threshold) {
      return Status::Error(Status::Code::kDegenerate,
                           "collinear: spread across the main axis " + std::to_string(spread) +
                               " m, need at least " +
                               std::to_string(0.5 * options_.distance_threshold) + " m");
    }
    v0 = canonical(eig.eigenvectors().col(0));
    v1 = canonical(eig.eigenvectors().col(1));
    return Status::Ok();
  }

  // Outward normals: a box is convex, so the rest of it lies behind each visible face, and b_c
  // with it. A lone face (b_c on it) faces the sensor, which is above and toward +Y.
  static void orient_outward(std::vector<box::Plane>& planes, const Eigen::Vector3d& b_c) {
    for (box::Plane& plane : planes) {
      const double side = plane.normal.dot(plane.centroid - b_c);
      const bool flip = std::abs(side) > 1e-4
                            ? side < 0.0
                            : plane.normal.dot(Eigen::Vector3d(0.0, 1.0, 1.0)) < 0.0;
      if (flip) {
        plane.normal = -plane.normal;
        plane.offset = -plane.offset;
      }
    }
  }

  // The plane with the most inliers, the first of equals: the face of the oriented box.
  static const box::Plane& largest(const std::vector<box::Plane>& planes) {
    const box::Plane* face = &planes.front();
    for (const box::Plane& plane : planes)
      if (plane.inliers.size() > face->inliers.size()) face = &plane;
    return *face;
  }

  // plane_<i>_centroid, _normal, _points per plane (no string built per frame), and the union of
  // the planes' inliers, ascending, into `inliers`.
  static void put_planes(plugin_support::ParamWriter& params, const std::vector<box::Plane>& planes,
                         std::vector<int>& inliers) {
    std::size_t total = 0;
    for (const box::Plane& plane : planes) total += plane.inliers.size();
    inliers.reserve(total);
    for (std::size_t i = 0; i < planes.size(); ++i) {
      char name[32];
      const int len = std::snprintf(name, sizeof name, "plane_%zu_", i);
      char* suffix = name + len;
      const std::size_t room = sizeof name - static_cast<std::size_t>(len);
      std::snprintf(suffix, room, "centroid");
      params.put(name, ParamType::kPoint, planes[i].centroid);
      std::snprintf(suffix, room, "normal");
      params.put(name, ParamType::kDirection, planes[i].normal);
      std::snprintf(suffix, room, "points");
      params.put(name, ParamType::kCount, {static_cast<double>(planes[i].inliers.size())});
      inliers.insert(inliers.end(), planes[i].inliers.begin(), planes[i].inliers.end());
    }
    std::sort(inliers.begin(), inliers.end());
  }

  // RMSE: each plane inlier to its nearest plane.
  static double rmse(const std::vector<Eigen::Vector3d>& pts, const std::vector<box::Plane>& planes,
                     const std::vector<int>& inliers) {
    double sum = 0.0;
    for (int i : inliers) {
      double best = std::numeric_limits<double>::infinity();
      for (const box::Plane& plane : planes) {
        best = std::min(
            best, std::abs(plane.normal.dot(pts[static_cast<std::size_t>(i)]) + plane.offset));
      }
      sum += best * best;
    }
    return std::sqrt(sum / static_cast<double>(inliers.size()));
  }

  static Status finite_parameters(const PrimitiveModel& model) {
    for (const NamedParam& p : model.params) {
      for (double x : p.values) {
        if (!std::isfinite(x)) {
          return Status::Error(Status::Code::kInternal, "non-finite box parameter " + p.name);
        }
      }
    }
    return Status::Ok();
  }

  // The smallest box with a face on the largest plane, its rotation found on the point budget's
  // subsample, its extents over every point.
  Status put_oriented_box(plugin_support::ParamWriter& params, const Cluster& cluster,
                          const Eigen::Vector3d& face_normal, const FitContext& context) const {
    box::OrientedBox obb;
    const Status s =
        box::oriented_box(cluster.points, options_.max_points, face_normal, context.seed, obb);
    if (!s.ok()) return s;
    params.put("obb_center", ParamType::kPoint, obb.center);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> axes = obb.axes;  // rows in order
    params.put("obb_axes", ParamType::kRotation, axes.data(), axes.data() + 9);
    params.put("obb_extents", ParamType::kLengths, obb.extents);
    for (const double x : obb.extents) {
      if (!std::isfinite(x))
        return Status::Error(Status::Code::kInternal, "non-finite box extents");
    }
    return Status::Ok();
  }

  const std::string type_ = "box";
  box::BoxOptions options_;
};

const PluginDescriptor kDescriptor = make_plugin_descriptor("box", "1.0.0", kSchema, &make_box);

}  // namespace

const char* box_schema() {
  return kSchema;
}

nlohmann::json box_defaults(const nlohmann::json& config) {
  return plugin_support::with_schema_defaults(config, kSchema);
}

std::unique_ptr<Primitive> make_box(const nlohmann::json& config) {
  return std::make_unique<BoxPrimitive>(parse_options(config));
}

const PluginDescriptor* box_descriptor() {
  return &kDescriptor;
}

}  // namespace primgrasp
