// A primitive plugin and its grasp strategy that break one conformance rule per build, chosen by
// BROKEN_<VARIANT>: pg_primitive_broken_<variant>.so and, for a variant that breaks a grasp
// rule, pg_grasp_strategy_broken_<variant>.so (BROKEN_STRATEGY_MODULE, serving the types in
// BROKEN_SERVES); BROKEN_NONE breaks nothing and is the control that must pass every check.
// The fit is an algebraic least-squares sphere (|p|^2 = 2 c.p + k, solved with Eigen), the
// grasp a top grasp as in Table II.
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"

#ifndef BROKEN_NAME
#error "BROKEN_NAME must name the variant"
#endif

namespace {
using namespace primgrasp;

#if defined(BROKEN_BAD_DEFAULTS)
// The default of min_points violates the schema's own minimum.
const char* const kSchema = R"({"type": "object", "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "default": [0.0, 1.0], "description": "Delta band"},
    "min_points": {"type": "integer", "minimum": 10, "default": 2, "description": "fewest points"}}})";
#else
const char* const kSchema = R"({"type": "object", "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "default": [0.0, 1.0], "description": "Delta band"},
    "min_points": {"type": "integer", "minimum": 10, "default": 10, "description": "fewest points"}}})";
#endif

std::atomic<int> g_calls{0};  // mutable state, used only by the nondeterministic variant

class TopStrategy final : public GraspStrategy {
 public:
  std::vector<std::string> labels(const std::string&) const override {
#if defined(BROKEN_UNDECLARED_LABEL)
    return {"side"};  // makes "top", declares "side"
#else
    return {"top"};
#endif
  }

  GraspSet generate(const PrimitiveModel& model, const Cluster&,
                    const RobotAdapter& robot) const override {
    const Eigen::Vector3d c = model.vec3("center");
    const double r = model.scalar("radius");
    if (!c.allFinite() || !(r > 0.0) || !std::isfinite(r)) {
      return {{}, {{"top", MissingGraspReason::kInvalidModel, "no finite center and radius"}}};
    }
    GraspRequest q;
    q.kind = GraspKind::kTop;
    q.label = "top";
    q.g_p = c + r * Eigen::Vector3d::UnitZ();
    q.approach = -Eigen::Vector3d::UnitZ();
    q.closing = Eigen::Vector3d::UnitX();
    q.object_width = 2 * r;
    Grasp g = robot.make_grasp(q);
#if defined(BROKEN_NAN_POSE)
    g.pose(0, 0) = std::nan("");
#elif defined(BROKEN_NON_ORTHONORMAL)
    g.pose.block<3, 1>(0, 0) *= 1.5;
#elif defined(BROKEN_LEFT_HANDED)
    g.pose.block<3, 1>(0, 0) *= -1.0;
#elif defined(BROKEN_FAR_GRASPS)
    const Eigen::Vector3d shift(0.0, 0.0, 0.5);  // half a metre above the object
    g.g_p += shift;
    g.g_p_offset += shift;
    g.g1 += shift;
    g.g2 += shift;
    g.pose.block<3, 1>(0, 3) += shift;
    g.pre_grasp.block<3, 1>(0, 3) += shift;
#elif defined(BROKEN_OMEGA)
    g.g2 = g.g1 + 0.5 * (g.g2 - g.g1);  // fingers half the gripper width apart
#endif
#if defined(BROKEN_SILENT)
    return {};  // no grasp, and no missing group says why
#elif defined(BROKEN_MADE_AND_MISSING)
    return {{g}, { { "top", MissingGraspReason::kOther, "both made and missing" } }};
#else
    return {{g}, {}};
#endif
  }
};

class Broken final : public Primitive {
 public:
  explicit Broken(int min_points) : min_points_(min_points) {}
  const std::string& type() const override { return type_; }
  Band band() const override { return {0.0, 1.0}; }

  void fit_into(const Cluster& cluster, const FitContext&, FitResult& out) const override {
#if defined(BROKEN_STALE_INLIERS)
    // Adds its inliers to those `out` held instead of replacing them.
    std::vector<int> stale = std::move(out.model.inliers);
    out = least_squares_sphere(cluster);
    stale.insert(stale.end(), out.model.inliers.begin(), out.model.inliers.end());
    out.model.inliers = std::move(stale);
#else
    out = least_squares_sphere(cluster);
#endif
  }

 private:
  FitResult least_squares_sphere(const Cluster& cluster) const {
    FitResult r;
    const int n = static_cast<int>(cluster.points.size());
#if defined(BROKEN_THROWS)
    if (n < min_points_) throw std::runtime_error("too few points");
#endif
    if (n < min_points_) {
      r.status = Status::Error(Status::Code::kDegenerate,
                               std::to_string(n) + " points, need " + std::to_string(min_points_));
      return r;
    }
    Eigen::MatrixXd A(n, 4);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d& p = cluster.points[i];
      A.row(i) << 2 * p.x(), 2 * p.y(), 2 * p.z(), 1.0;
      b[i] = p.squaredNorm();
    }
    if (!A.allFinite()) {
      r.status = Status::Error(Status::Code::kInvalidInput, "cluster has a non-finite point");
      return r;
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
    if (qr.rank() < 4) {
      r.status = Status::Error(Status::Code::kDegenerate, "points span no sphere (rank < 4)");
      return r;
    }
    const Eigen::Vector4d x = qr.solve(b);
    Eigen::Vector3d c = x.head<3>();
    const double r2 = x[3] + c.squaredNorm();
    if (!(r2 > 0.0) || std::sqrt(r2) > 1.0) {
      r.status = Status::Error(Status::Code::kNoModel, "no sphere of radius <= 1 m");
      return r;
    }
#if defined(BROKEN_NONDETERMINISTIC)
    c.x() += 1e-4 * (g_calls++ % 7);  // drifts from call to call
#endif
    const double radius = std::sqrt(r2);
    double sse = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d = (cluster.points[i] - c).norm() - radius;
      sse += d * d;
      r.model.inliers.push_back(i);
    }
    r.model.type = type_;
    r.model.params = {{"center", {c.x(), c.y(), c.z()}}, {"radius", {radius}}};
    r.model.rmse = std::sqrt(sse / n);
    return r;
  }

  const std::string type_ = BROKEN_NAME;
  int min_points_;
};

#if defined(BROKEN_STRATEGY_MODULE)
std::unique_ptr<GraspStrategy> make_strategy(const nlohmann::json&) {
  return std::make_unique<TopStrategy>();
}

const PluginDescriptor* descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor(BROKEN_NAME, "0.0.1", "{}", BROKEN_SERVES, &make_strategy);
  return &d;
}
#else
std::unique_ptr<Primitive> make(const nlohmann::json& config) {
  return std::make_unique<Broken>(config.value("min_points", 10));
}

const PluginDescriptor* descriptor() {
  static const PluginDescriptor d = make_plugin_descriptor(BROKEN_NAME, "0.0.1", kSchema, &make);
  return &d;
}
#endif
}  // namespace

PRIMGRASP_PLUGIN(descriptor)
