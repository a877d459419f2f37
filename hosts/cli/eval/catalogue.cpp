// The catalogue file and the scene of one view (docs/eval.md).
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "config/yaml_schema.h"
#include "eval.h"
#include "primgrasp/error.h"

namespace primgrasp::eval {

std::string installed_data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return PRIMGRASP_EVAL_DATA_RELATIVE;  // relative to the working dir
  return (exe.parent_path() / PRIMGRASP_EVAL_DATA_RELATIVE).lexically_normal().string();
}

std::string default_catalogue_path() {
  return (std::filesystem::path(installed_data_dir()) / "eval" / "catalogue.yaml").string();
}
std::string default_data_dir() {
  if (const char* env = std::getenv("PRIMGRASP_DATA_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return (std::filesystem::path(installed_data_dir()) / "data").string();
}

Catalogue load_catalogue(const std::string& path) {
  const YAML::Node root = config::parse_yaml_file(path);
  static const nlohmann::json schema = config::parse_schema_text(
      config::load_schema_file("catalogue.schema.json"), "catalogue.schema.json");
  const nlohmann::json doc = config::validate_yaml(root, schema, path);
  Catalogue catalogue;
  catalogue.path = path;
  std::set<std::string> names;
  const YAML::Node objects = root["objects"];
  for (std::size_t i = 0; i < doc.at("objects").size(); ++i) {
    const nlohmann::json& o = doc["objects"][i];
    CatalogueEntry e;
    e.name = o.at("name").get<std::string>();
    e.category = o.at("category").get<std::string>();
    e.expected = o.at("expected").get<std::string>();
    e.source = o.at("source").get<std::string>();
    e.poses = o.at("poses").get<std::vector<std::string>>();
    e.object = o.at("object");
    e.ideal_grasps = o.at("ideal_grasps").get<bool>();
    e.line = objects[i].Mark().line + 1;
    const std::string where = config::location(objects[i], path);
    if (!names.insert(e.name).second) {
      throw ConfigError("`objects[" + std::to_string(i) + "].name`: duplicate name '" + e.name +
                        "', at " + where);
    }
    for (const char* key : {"position", "pose", "rest", "yaw_deg"}) {
      if (e.object.contains(key)) {
        throw ConfigError("`objects[" + std::to_string(i) + "].object." + key +
                          "`: set by the evaluation, remove it, at " + where);
      }
    }
    catalogue.entries.push_back(std::move(e));
  }
  return catalogue;
}

std::string scene_yaml_for(const ViewSpec& view, const std::string& data_dir,
                           std::string& skip_reason) {
  nlohmann::json object = view.entry->object;
  const std::string type = object.at("type").get<std::string>();
  object["position"] = {0.0, 0.0};
  if (type == "mesh") {
    const std::filesystem::path file =
        std::filesystem::path(data_dir) / object.at("file").get<std::string>();
    if (!std::filesystem::exists(file)) {
      skip_reason = "mesh file missing: " + file.string();
      return "";
    }
    object["file"] = file.string();
    object["rest"] = view.pose;
    object["yaw_deg"] = view.yaw_deg;
  } else if (type == "cylinder") {
    object["pose"] = view.pose;
    object["yaw_deg"] = view.yaw_deg;
  } else if (type == "box") {
    if (view.pose == "lateral") {
      // Lying on its largest face: longest side along the yaw direction, shortest vertical.
      std::vector<double> size = object.at("size").get<std::vector<double>>();
      std::sort(size.begin(), size.end(), std::greater<double>());
      object["size"] = size;
    }
    object["yaw_deg"] = view.yaw_deg;
  } else if (type == "ellipsoid") {
    object["yaw_deg"] = view.yaw_deg;
  }  // sphere, bowl: rotation-symmetric about +Z, the yaw only changes the noise seed's run
  nlohmann::json scene;
  scene["seed"] = view.seed;
  scene["objects"] = nlohmann::json::array({object});
  skip_reason.clear();
  return scene.dump();  // JSON is YAML (flow style); strings stay quoted, numbers plain
}

}  // namespace primgrasp::eval
