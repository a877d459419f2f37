// The superquadric primitive plugin: config and Primitive (the fit: superquadric_fit.cpp); its
// grasps are the superquadric_axes strategy's (plugins/strategies/superquadric_axes).
#include "superquadric.h"

#include <cmath>
#include <string>

#include "common/plugin_config.h"
#include "common/superquadric_geometry.h"
#include "primgrasp/plugin_descriptor.h"
#include "superquadric_fit.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "superquadric",
  "description": "Superquadric primitive: semi-axes, shape exponents and pose, fitted with Ceres. Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
      "minItems": 2, "maxItems": 2, "default": [0.0, 1.0],
      "description": "[lo, hi] of Delta (Eq. 5) claimed; the default [0, 1] is the whole range, for a deployment with `primitives: [superquadric]`"},
    "residual": {"type": "string", "enum": ["radial", "inside_outside"], "default": "radial",
      "description": "per-point residual: radial (distance along the ray from the centre, m) or inside_outside (sqrt(a1 a2 a3) (F^e1 - 1), Solina and Bajcsy)"},
    "max_iterations": {"type": "integer", "minimum": 1, "maximum": 10000, "default": 50,
      "description": "Ceres iterations per start (five starts per fit)"},
    "max_points": {"type": "integer", "minimum": 0, "maximum": 1000000, "default": 200,
      "description": "point budget: the solve uses an even subsample of at most this many points, the inliers every point (0: all points)"},
    "exponent_min": {"type": "number", "minimum": 0.05, "maximum": 2, "default": 0.1,
      "description": "lower bound of both shape exponents (0.1: nearly square)"},
    "exponent_max": {"type": "number", "minimum": 0.05, "maximum": 2, "default": 2.0,
      "description": "upper bound of both shape exponents (2: the most pinched shape that is still convex)"},
    "size_min": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
      "description": "smallest semi-axis, m"},
    "size_max": {"type": "number", "exclusiveMinimum": 0, "default": 0.3,
      "description": "largest semi-axis, m"},
    "extent_factor": {"type": "number", "minimum": 0.5, "maximum": 10, "default": 1.2,
      "description": "each semi-axis at most this times the cluster's largest half extent along its principal axes (bounds the unseen depth of a one-sided view)"},
    "stop_at_support": {"type": "boolean", "default": true,
      "description": "the superquadric does not reach below z = 0 of the base frame (the support plane) when the cluster stands on it (its lowest point at most 2 cm below): the hidden bottom of a one-sided view ends at the table"},
    "size_prior": {"type": "number", "minimum": 0, "maximum": 10, "default": 0.01,
      "description": "weight of the prior toward the smallest superquadric that fits the points: it closes the unseen side of a one-sided view (0: none)"},
    "distance_threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
      "description": "m: scale of the Huber loss of the solve and the inliers' largest radial distance"},
    "min_inlier_ratio": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5,
      "description": "fewest inliers of the fitted superquadric, as a fraction of the cluster"},
    "view_direction": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3,
      "default": [0.0, 0.68, 0.73],
      "description": "base frame, from the object toward the sensor (normalised); the start's centre lies behind the visible surface along it"}
  }
})json";

class Superquadric final : public Primitive {
 public:
  Superquadric(Band band, superquadric_detail::SuperquadricFitOptions options)
      : band_(band), options_(options) {}
  const std::string& type() const override { return type_; }
  Band band() const override { return band_; }
  void fit_into(const Cluster& cluster, const FitContext& /*context*/,
                FitResult& out) const override {
    superquadric_detail::fit_superquadric(cluster, options_, out);
  }
  // The radial distance to the surface (common/superquadric_geometry.h): the Euclidean distance
  // on an ellipsoid's axes and on a sphere, an upper bound of it elsewhere.
  void surface_distances_into(const PrimitiveModel& model,
                              const std::vector<Eigen::Vector3d>& points,
                              std::vector<double>& d) const override {
    d.clear();
    plugin_support::SuperquadricShape shape;
    if (!plugin_support::superquadric_from_model(model, shape)) return;
    for (const Eigen::Vector3d& p : points) d.push_back(shape.radial_distance(p));
  }

 private:
  const std::string type_ = "superquadric";
  Band band_;
  superquadric_detail::SuperquadricFitOptions options_;
};

Eigen::Vector3d view_direction(const plugin_support::PluginConfig& c) {
  const nlohmann::json& v = c.at("view_direction");
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  if (v.is_array() && v.size() == 3) {
    for (int i = 0; i < 3; ++i) d[i] = v[i].is_number() ? v[i].get<double>() : kNaN;
  }
  c.require(d.allFinite() && d.norm() > 1e-6, "view_direction", "three finite numbers, not all 0");
  return d.normalized();
}

}  // namespace

const char* superquadric_schema() {
  return kSchema;
}

nlohmann::json superquadric_defaults(const nlohmann::json& config) {
  return plugin_support::with_schema_defaults(config, kSchema);
}

// The ranges are the schema's; only the rules between keys are checked here.
std::unique_ptr<Primitive> make_superquadric(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "superquadric");
  superquadric_detail::SuperquadricFitOptions o;
  const nlohmann::json& residual = c.at("residual");
  c.require(residual == "radial" || residual == "inside_outside", "residual",
            "radial or inside_outside");
  o.residual = residual == "radial" ? superquadric_detail::Residual::kRadial
                                    : superquadric_detail::Residual::kInsideOutside;
  o.max_iterations = c.integer("max_iterations");
  o.max_points = c.integer("max_points");
  o.exponent_min = c.number("exponent_min");
  o.exponent_max = c.number("exponent_max");
  c.require(o.exponent_max > o.exponent_min, "exponent_max",
            "a number > exponent_min (" + nlohmann::json(o.exponent_min).dump() + ")");
  o.size_min = c.number("size_min");
  o.size_max = c.number("size_max");
  c.require(o.size_max > o.size_min, "size_max",
            "a number > size_min (" + nlohmann::json(o.size_min).dump() + ")");
  o.extent_factor = c.number("extent_factor");
  o.stop_at_support = c.boolean("stop_at_support");
  o.size_prior = c.number("size_prior");
  o.distance_threshold = c.number("distance_threshold");
  o.min_inlier_ratio = c.number("min_inlier_ratio");
  o.view_direction = view_direction(c);
  return std::make_unique<Superquadric>(c.band(), o);
}

const PluginDescriptor* superquadric_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("superquadric", "1.0.0", kSchema, &make_superquadric);
  return &d;
}

}  // namespace primgrasp
