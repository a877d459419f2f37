// The cylinder plugin: schema, options and the Primitive; its grasps (Table III) are the
// cylinder_paper strategy's (plugins/strategies/cylinder_paper).
#include "cylinder.h"

#include <cmath>
#include <string>
#include <limits>
#include <utility>

#include "common/plugin_config.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "cylinder",
  "description": "Cylinder primitive (Sec. IV-B-2, Table III). Lengths in metres.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "band": {"type": "array", "items": {"type": "number", "minimum": 0, "maximum": 1},
      "minItems": 2, "maxItems": 2, "default": [0.10, 0.40],
      "description": "the (lo, hi] interval of Delta (Eq. 5) claimed by the cylinder, Table I"},
    "radius_min": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
      "description": "smallest cylinder radius accepted, m"},
    "radius_max": {"type": "number", "exclusiveMinimum": 0, "default": 0.15,
      "description": "largest cylinder radius accepted, m"},
    "ransac": {
      "type": "object",
      "additionalProperties": false,
      "description": "RANSAC hypothesis (PCL SampleConsensusModelCylinder)",
      "properties": {
        "distance_threshold": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
          "description": "inlier distance to the cylinder surface, m (also of the final inliers)"},
        "normal_distance_weight": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.1,
          "description": "weight of the normal's angular distance in the RANSAC inlier test"},
        "max_iterations": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 1000,
          "description": "RANSAC iterations at most"},
        "min_normal_angle_deg": {"type": "number", "minimum": 0, "maximum": 90, "default": 20,
          "description": "a sample whose two normals are closer than this angle gives no hypothesis: its axis is ill-defined (a plane patch, or two points side by side), degrees (0: off)"},
        "max_radius_mismatch": {"type": "number", "minimum": 0, "default": 0.15,
          "description": "a sample whose second point's distance to the hypothesised axis differs from the radius by more than this fraction of the radius gives no hypothesis (0: off)"},
        "max_points": {"type": "integer", "minimum": 0, "maximum": 1000000, "default": 2000,
          "description": "point budget: RANSAC and the LM refinement use an even subsample of at most this many points of the cluster; the final inliers, c_c, c_h and protrusions use every point (0: all points)"}
      },
      "default": {}
    },
    "min_inlier_ratio": {"type": "number", "minimum": 0, "maximum": 1, "default": 0.4,
      "description": "a fit needs at least this fraction of the cluster as inliers"},
    "min_arc_deg": {"type": "number", "minimum": 0, "maximum": 360, "default": 90,
      "description": "a fit's inliers must cover at least this much of the circumference, degrees (rejects planes fitted as huge cylinders)"},
    "normal_neighbors": {"type": "integer", "minimum": 3, "maximum": 1000, "default": 20,
      "description": "k nearest neighbours of the normal estimation, when the cluster has no normals"},
    "upright_max_tilt_deg": {"type": "number", "minimum": 0, "maximum": 90, "default": 45,
      "description": "a cylinder whose axis is at most this angle from Z is upright, else lateral, degrees"},
    "protrusion": {
      "type": "object",
      "additionalProperties": false,
      "description": "model-free protrusion (handle) detection next to the surface",
      "properties": {
        "min_gap": {"type": "number", "minimum": 0, "default": 0.005,
          "description": "a protrusion point lies more than this beyond the surface, m"},
        "max_reach": {"type": "number", "exclusiveMinimum": 0, "default": 0.06,
          "description": "and at most this beyond the surface, m"},
        "cluster_tolerance": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
          "description": "Euclidean clustering distance of protrusion points, m"},
        "min_points": {"type": "integer", "minimum": 1, "maximum": 1000000, "default": 30,
          "description": "smallest protrusion cluster, points"}
      },
      "default": {}
    }
  }
})json";

class CylinderPrimitive final : public Primitive {
 public:
  explicit CylinderPrimitive(CylinderOptions options) : options_(std::move(options)) {}
  const std::string& type() const override { return type_; }
  Band band() const override { return options_.band; }
  void fit_into(const Cluster& cluster, const FitContext& context, FitResult& out) const override {
    fit_cylinder(cluster, options_, context.seed, out);
  }
  // The distance to the closed cylinder of the model (Fig. 5): radius c_r around the axis
  // through c_c, caps at c_c -/+ c_h / 2 along it -- so a visible lid counts, a handle does not.
  void surface_distances_into(const PrimitiveModel& model,
                              const std::vector<Eigen::Vector3d>& points,
                              std::vector<double>& d) const override {
    d.clear();
    const Eigen::Vector3d axis = model.vec3("axis");
    const Eigen::Vector3d c_c = model.vec3("point");
    const double radius = model.scalar("radius");
    const double half = 0.5 * model.scalar("height");
    if (!(axis.allFinite() && axis.norm() > 0.5 && c_c.allFinite() && radius > 0.0 &&
          half >= 0.0)) {
      return;
    }
    const Eigen::Vector3d a = axis.normalized();
    d.reserve(points.size());
    for (const Eigen::Vector3d& p : points) {
      const double t = (p - c_c).dot(a);
      const double rho = (p - c_c - t * a).norm();
      const double out_r = rho - radius, out_t = std::abs(t) - half;  // > 0: outside
      if (out_r <= 0.0 && out_t <= 0.0) {
        d.push_back(std::min(-out_r, -out_t));
      } else {
        d.push_back(std::hypot(std::max(out_r, 0.0), std::max(out_t, 0.0)));
      }
    }
  }

 private:
  const std::string type_ = "cylinder";
  const CylinderOptions options_;
};

const PluginDescriptor* descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("cylinder", "1.0.0", kSchema, &make_cylinder);
  return &d;
}

}  // namespace

const char* cylinder_schema() {
  return kSchema;
}

nlohmann::json cylinder_defaults(const nlohmann::json& config) {
  return plugin_support::with_schema_defaults(config, kSchema);
}

// The ranges are the schema's; only the rules between keys are checked here.
CylinderOptions cylinder_options(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "cylinder");
  CylinderOptions o;
  o.band = c.band();
  o.radius_min = c.number("radius_min");
  o.radius_max = c.number("radius_max");
  c.require(o.radius_max > o.radius_min, "radius_max",
            "a number > radius_min (" + nlohmann::json(o.radius_min).dump() + ")");
  o.distance_threshold = c.number("ransac.distance_threshold");
  o.normal_distance_weight = c.number("ransac.normal_distance_weight");
  o.max_iterations = c.integer("ransac.max_iterations");
  o.min_normal_angle_deg = c.number("ransac.min_normal_angle_deg");
  o.max_radius_mismatch = c.number("ransac.max_radius_mismatch");
  o.max_points = c.integer("ransac.max_points");
  o.min_inlier_ratio = c.number("min_inlier_ratio");
  o.min_arc_deg = c.number("min_arc_deg");
  o.normal_neighbors = c.integer("normal_neighbors");
  o.upright_max_tilt_deg = c.number("upright_max_tilt_deg");
  o.protrusion.min_gap = c.number("protrusion.min_gap");
  o.protrusion.max_reach = c.number("protrusion.max_reach");
  c.require(o.protrusion.max_reach > o.protrusion.min_gap, "protrusion.max_reach",
            "a number > protrusion.min_gap (" + nlohmann::json(o.protrusion.min_gap).dump() + ")");
  o.protrusion.cluster_tolerance = c.number("protrusion.cluster_tolerance");
  o.protrusion.min_points = c.integer("protrusion.min_points");
  return o;
}

std::unique_ptr<Primitive> make_cylinder(const nlohmann::json& config) {
  return std::make_unique<CylinderPrimitive>(cylinder_options(config));
}

const PluginDescriptor* cylinder_descriptor() {
  return descriptor();
}

}  // namespace primgrasp
