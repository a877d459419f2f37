// Internal: the analytic scene of the virtual sensor, parsed from a validated scene YAML.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "primgrasp/synth.h"

namespace primgrasp::synth {

struct SensorSpec {
  int width = 640;
  int height = 480;  // image rows
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  double elevation = 0.75;  // optical centre above the table top, m
  double distance = 0.75;   // horizontal, sensor foot -> look-at point, m
  Eigen::Vector2d look_at = Eigen::Vector2d::Zero();
  bool kinect_noise = true;
};

struct TableSpec {
  Eigen::Vector2d size{1.2, 0.8};
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
};

enum class ObjectClass { kSphere, kCylinder, kBox, kBowl, kEllipsoid, kMesh };

struct HandleSpec {
  bool enabled = false;
  double direction_deg = 0.0;
  double reach = 0.03;
  double tube = 0.006;
};

struct ObjectSpec {
  ObjectClass cls = ObjectClass::kSphere;
  double radius = 0.0;                             // sphere, cylinder
  double height = 0.0;                             // cylinder
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  bool lateral = false;                             // cylinder
  double yaw_deg = 0.0;                             // cylinder, box, ellipsoid, mesh
  HandleSpec handle;                                // cylinder
  bool open_top = false;                            // cylinder: a cup
  double wall = 0.0;                                // cylinder (open_top), bowl
  double inner_radius = 0.0;                        // cylinder: > 0 = a tube
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();  // ellipsoid
  // mesh: `file` as written and resolved against the scene's directory, its scale, the
  // expected primitive (sphere | cylinder | box | other), and where `file` is written
  // ("scene.yaml:7") for error messages. `lateral` is the `rest` key.
  std::string file, file_path, mesh_class = "other", file_location;
  double scale = 1.0;
};

struct Scene {
  std::string source;
  std::uint64_t seed = 1;
  SensorSpec sensor;
  TableSpec table;
  std::vector<ObjectSpec> objects;
};

// Builds the scene from the schema-validated JSON (defaults filled); `root` gives the lines of
// checks the schema cannot express. A relative mesh `file` is resolved against `base_dir`
// (empty: the working directory). Throws ConfigError.
Scene scene_from_json(const nlohmann::json& doc, const YAML::Node& root, const std::string& source,
                      const std::string& base_dir = "");

// The scene of a parsed scene YAML as render_scene_file and render_scene_string build it: each
// object's keys checked, then the schema (defaults filled), then scene_from_json. Throws
// ConfigError.
Scene scene_from_yaml(const YAML::Node& root, const std::string& source,
                      const std::string& base_dir = "");

// Ray-casts the scene (primgrasp/synth.h: the organized cloud and its ground truth). Throws
// InputError for a mesh file that cannot be read.
SynthResult render(const Scene& scene);

}  // namespace primgrasp::synth
