// The sphere primitive plugin: config and fit (sphere_fit.cpp); its grasps (Table II) are the
// sphere_paper strategy's (plugins/strategies/sphere_paper).
#include "sphere.h"

#include <cmath>
#include <string>

#include "common/plugin_config.h"
#include "primgrasp/plugin_descriptor.h"
#include "sphere_fit.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "sphere",
  "description": "Sphere primitive (Sec. IV-B-1, Table II). Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
      "minItems": 2, "maxItems": 2, "default": [0.0, 0.1],
      "description": "[lo, hi] of Delta (Eq. 5) claimed by the sphere (Table I: [0, 0.10])"},
    "radius_min": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
      "description": "smallest sphere radius accepted, m"},
    "radius_max": {"type": "number", "exclusiveMinimum": 0, "default": 0.2,
      "description": "largest sphere radius accepted, m"},
    "ransac": {
      "description": "the RANSAC hypothesis (Sec. IV-B) before the Levenberg-Marquardt refinement",
      "type": "object",
      "additionalProperties": false,
      "properties": {
        "distance_threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
          "description": "inlier distance to the sphere surface, m (RANSAC and final inliers)"},
        "max_iterations": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 1000,
          "description": "RANSAC iterations"},
        "max_points": {"type": "integer", "minimum": 0, "maximum": 1000000, "default": 2000,
          "description": "point budget: RANSAC and the LM refinement use an even subsample of at most this many points of the cluster, the final inliers every point (0: all points)"}
      },
      "default": {}
    },
    "min_inlier_ratio": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5,
      "description": "fewest inliers of the refined sphere, as a fraction of the cluster"}
  }
})json";

class Sphere final : public Primitive {
 public:
  Sphere(Band band, sphere_detail::SphereFitOptions options) : band_(band), options_(options) {}
  const std::string& type() const override { return type_; }
  Band band() const override { return band_; }
  void fit_into(const Cluster& cluster, const FitContext& context, FitResult& out) const override {
    sphere_detail::fit_sphere(cluster.points, options_, context.seed, out);
  }
  // | |p - s_c| - s_r |: the distance to the sphere's surface.
  void surface_distances_into(const PrimitiveModel& model,
                              const std::vector<Eigen::Vector3d>& points,
                              std::vector<double>& d) const override {
    d.clear();
    const std::vector<double>* c = model.find("center");
    const std::vector<double>* r = model.find("radius");
    if (c == nullptr || c->size() != 3 || r == nullptr || r->size() != 1) return;
    const Eigen::Vector3d center((*c)[0], (*c)[1], (*c)[2]);
    for (const Eigen::Vector3d& p : points) d.push_back(std::abs((p - center).norm() - (*r)[0]));
  }

 private:
  const std::string type_ = "sphere";
  Band band_;
  sphere_detail::SphereFitOptions options_;
};

}  // namespace

const char* sphere_schema() {
  return kSchema;
}

nlohmann::json sphere_defaults(const nlohmann::json& config) {
  return plugin_support::with_schema_defaults(config, kSchema);
}

// The ranges are the schema's; only the rules between keys are checked here.
std::unique_ptr<Primitive> make_sphere(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "sphere");
  sphere_detail::SphereFitOptions o;
  o.radius_min = c.number("radius_min");
  o.radius_max = c.number("radius_max");
  c.require(o.radius_max > o.radius_min, "radius_max",
            "a number > radius_min (" + nlohmann::json(o.radius_min).dump() + ")");
  o.distance_threshold = c.number("ransac.distance_threshold");
  o.max_iterations = c.integer("ransac.max_iterations");
  o.max_points = c.integer("ransac.max_points");
  o.min_inlier_ratio = c.number("min_inlier_ratio");
  return std::make_unique<Sphere>(c.band(), o);
}

const PluginDescriptor* sphere_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("sphere", "1.0.0", kSchema, &make_sphere);
  return &d;
}

}  // namespace primgrasp
