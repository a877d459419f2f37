#include "synth/scene.h"

#include <cmath>
#include <filesystem>

#include "config/yaml_schema.h"
#include "primgrasp/error.h"

namespace primgrasp::synth {
namespace {

Eigen::Vector2d vec2(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>()};
}

// A check the schema cannot express failed for `objects[k].key`.
[[noreturn]] void fail(const YAML::Node& root, std::size_t k, const std::string& key,
                       const std::string& expected, double got, const std::string& source) {
  const YAML::Node item = root["objects"][k];
  const YAML::Node node = item[key];
  throw ConfigError("`objects[" + std::to_string(k) + "]." + key + "`: expected " + expected +
                    ", got " + nlohmann::json(got).dump() + ", at " +
                    config::location(node ? node : item, source));
}

}  // namespace

namespace {

SensorSpec sensor_from_json(const nlohmann::json& sensor) {
  SensorSpec s;
  s.width = sensor.value("width", s.width);
  s.height = sensor.value("height", s.height);
  s.fx = sensor.value("fx", s.fx);
  s.fy = sensor.value("fy", s.fy);
  s.cx = sensor.value("cx", s.cx);
  s.cy = sensor.value("cy", s.cy);
  s.elevation = sensor.value("elevation", s.elevation);
  s.distance = sensor.value("distance", s.distance);
  if (sensor.contains("look_at")) s.look_at = vec2(sensor["look_at"]);
  s.kinect_noise = sensor.value("noise", std::string("kinect")) == "kinect";
  return s;
}

// Object k of the scene (`o`, defaults filled in; `root`, the YAML as written) by its type.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& o, const YAML::Node& root, std::size_t k,
               const std::string& source, const std::string& base_dir)
      : o_(o), root_(root), k_(k), source_(source), base_dir_(base_dir) {}

  ObjectSpec read() {
    const std::string type = o_.at("type").get<std::string>();
    spec_.position = vec2(o_.at("position"));
    spec_.yaw_deg = o_.value("yaw_deg", 0.0);
    if (type == "sphere") {
      spec_.cls = ObjectClass::kSphere;
      spec_.radius = o_.at("radius").get<double>();
    } else if (type == "cylinder") {
      cylinder();
    } else if (type == "bowl") {
      bowl();
    } else if (type == "ellipsoid") {
      spec_.cls = ObjectClass::kEllipsoid;
      const nlohmann::json& r = o_.at("radii");
      spec_.radii = {r.at(0).get<double>(), r.at(1).get<double>(), r.at(2).get<double>()};
    } else if (type == "mesh") {
      mesh();
    } else {
      spec_.cls = ObjectClass::kBox;
      const nlohmann::json& sz = o_.at("size");
      spec_.size = {sz.at(0).get<double>(), sz.at(1).get<double>(), sz.at(2).get<double>()};
    }
    return spec_;
  }

 private:
  void cylinder() {
    spec_.cls = ObjectClass::kCylinder;
    spec_.radius = o_.at("radius").get<double>();
    spec_.height = o_.at("height").get<double>();
    spec_.lateral = o_.value("pose", std::string("upright")) == "lateral";
    // A handle only where the scene writes one: `o_` has the schema's defaults filled in, which
    // give every cylinder an empty `handle` object, so ask the YAML as written.
    if (root_["objects"][k_]["handle"]) handle();
    spec_.open_top = o_.value("open_top", false);
    spec_.wall = o_.value("wall", 0.003);
    spec_.inner_radius = o_.value("inner_radius", 0.0);
    if (spec_.open_top && spec_.inner_radius > 0.0) {
      fail(root_, k_, "inner_radius", "no inner_radius on an open_top cylinder", spec_.inner_radius,
           source_);
    }
    if (spec_.inner_radius >= spec_.radius) {
      fail(root_, k_, "inner_radius", "less than radius = " + nlohmann::json(spec_.radius).dump(),
           spec_.inner_radius, source_);
    }
    if (spec_.open_top && (spec_.wall >= spec_.radius || spec_.wall >= spec_.height)) {
      fail(root_, k_, "wall", "less than radius and height", spec_.wall, source_);
    }
  }

  void handle() {
    const nlohmann::json& h = o_["handle"];
    spec_.handle.enabled = true;
    spec_.handle.direction_deg = h.value("direction_deg", spec_.handle.direction_deg);
    spec_.handle.reach = h.value("reach", spec_.handle.reach);
    spec_.handle.tube = h.value("tube", spec_.handle.tube);
    // The handle's half torus spans 60% of the height (docs/synth.md): its tube must fit.
    if (spec_.handle.tube >= 0.3 * spec_.height) {
      const YAML::Node node = root_["objects"][k_]["handle"]["tube"];
      throw ConfigError("`objects[" + std::to_string(k_) +
                        "].handle.tube`: expected less than 0.3 * height = " +
                        nlohmann::json(0.3 * spec_.height).dump() + ", got " +
                        nlohmann::json(spec_.handle.tube).dump() + ", at " +
                        config::location(node ? node : root_["objects"][k_], source_));
    }
  }

  void bowl() {
    spec_.cls = ObjectClass::kBowl;
    spec_.radius = o_.at("radius").get<double>();
    spec_.height = o_.at("height").get<double>();
    spec_.wall = o_.value("wall", 0.004);
    // A spherical cap no deeper than a hemisphere (docs/synth.md).
    if (spec_.height > spec_.radius) {
      fail(root_, k_, "height", "at most radius = " + nlohmann::json(spec_.radius).dump(),
           spec_.height, source_);
    }
    if (spec_.wall >= spec_.height) {
      fail(root_, k_, "wall", "less than height = " + nlohmann::json(spec_.height).dump(),
           spec_.wall, source_);
    }
  }

  void mesh() {
    spec_.cls = ObjectClass::kMesh;
    spec_.file = o_.at("file").get<std::string>();
    spec_.scale = o_.value("scale", 1.0);
    spec_.lateral = o_.value("rest", std::string("upright")) == "lateral";
    spec_.mesh_class = o_.value("class", std::string("other"));
    const std::filesystem::path file(spec_.file);
    spec_.file_path = (file.is_absolute() || base_dir_.empty())
                          ? file.string()
                          : (std::filesystem::path(base_dir_) / file).string();
    const YAML::Node node = root_["objects"][k_]["file"];
    spec_.file_location = config::location(node ? node : root_["objects"][k_], source_);
  }

  const nlohmann::json& o_;
  const YAML::Node& root_;
  std::size_t k_;
  const std::string& source_;
  const std::string& base_dir_;
  ObjectSpec spec_;
};

}  // namespace

Scene scene_from_json(const nlohmann::json& doc, const YAML::Node& root, const std::string& source,
                      const std::string& base_dir) {
  Scene scene;
  scene.source = source;
  scene.seed = doc.value("seed", std::uint64_t{1});
  scene.sensor = sensor_from_json(doc.value("sensor", nlohmann::json::object()));
  const nlohmann::json table = doc.value("table", nlohmann::json::object());
  if (table.contains("size")) scene.table.size = vec2(table["size"]);
  if (table.contains("center")) scene.table.center = vec2(table["center"]);
  const nlohmann::json objects = doc.value("objects", nlohmann::json::array());
  for (std::size_t k = 0; k < objects.size(); ++k) {
    scene.objects.push_back(ObjectReader(objects[k], root, k, source, base_dir).read());
  }
  return scene;
}

}  // namespace primgrasp::synth
