// load_config(): defaults equal options.h, round trip, and each documented error message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/yaml_schema.h"
#include "primgrasp/config.h"
#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/registry.h"

namespace primgrasp {
namespace {

std::unique_ptr<Primitive> no_primitive(const nlohmann::json&) {
  return nullptr;
}
std::unique_ptr<RobotAdapter> no_robot(const nlohmann::json&) {
  return nullptr;
}
std::unique_ptr<GraspStrategy> no_strategy(const nlohmann::json&) {
  return nullptr;
}

// Test plugins with their own schemas; load_config never calls the factories.
const char* kSphereSchema = R"({
  "type": "object", "additionalProperties": false,
  "description": "A test sphere.",
  "properties": {
    "radius_max": {"type": "number", "exclusiveMinimum": 0, "default": 0.2,
                   "description": "Largest radius, metres."},
    "band": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2,
             "default": [0.0, 0.5], "description": "Delta band."}
  }
})";
const char* kOpenSchema =
    R"({"type": "object", "properties": {"k": {"type": "integer", "default": 1}}})";
const char* kGripperSchema = R"({
  "type": "object", "additionalProperties": false,
  "properties": {"max_opening": {"type": "number", "exclusiveMinimum": 0, "default": 0.08,
                                 "description": "Opening, metres."}}
})";

const PluginDescriptor* sphere() {
  static const PluginDescriptor d =
      make_plugin_descriptor("sphere", "1.0.0", kSphereSchema, &no_primitive);
  return &d;
}
const PluginDescriptor* cylinder() {
  static const PluginDescriptor d =
      make_plugin_descriptor("cylinder", "1.0.0", kOpenSchema, &no_primitive);
  return &d;
}
const PluginDescriptor* box() {
  static const PluginDescriptor d = make_plugin_descriptor("box", "1.0.0", "{}", &no_primitive);
  return &d;
}
const PluginDescriptor* gripper() {
  static const PluginDescriptor d =
      make_plugin_descriptor("parallel_gripper", "1.0.0", kGripperSchema, &no_robot);
  return &d;
}

// The paper's strategies by name, and a primitive type without a default strategy.
const PluginDescriptor* strategy(const char* name, const char* serves) {
  static std::vector<std::unique_ptr<PluginDescriptor>> made;
  made.push_back(std::make_unique<PluginDescriptor>(
      make_plugin_descriptor(name, "1.0.0", kOpenSchema, serves, &no_strategy)));
  return made.back().get();
}
const PluginDescriptor* cone() {
  static const PluginDescriptor d = make_plugin_descriptor("cone", "1.0.0", "{}", &no_primitive);
  return &d;
}

class Config : public ::testing::Test {
 protected:
  void SetUp() override {
    for (auto* d : {sphere(), cylinder(), box(), gripper(), cone()}) registry.add_static(d);
    registry.add_static(strategy("sphere_paper", "sphere"));
    registry.add_static(strategy("cylinder_paper", "cylinder"));
    registry.add_static(strategy("box_paper", "box"));
    registry.add_static(strategy("rim", "cylinder cone"));
  }
  std::string error_of(const std::string& yaml) {
    try {
      load_config_string(yaml, "deploy.yaml", registry);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  PluginRegistry registry;
};

TEST_F(Config, EveryDefaultEqualsOptionsH) {
  const DeploymentConfig c = default_config(registry);
  const DeploymentConfig d;  // the structs' own defaults
  EXPECT_EQ(c.source, "<defaults>");
  EXPECT_TRUE(c.plugin_paths.empty());
  EXPECT_EQ(c.frame.mode, d.frame.mode);
  EXPECT_EQ(c.frame.has_camera_to_base, d.frame.has_camera_to_base);
  EXPECT_EQ(c.frame.camera_to_base, d.frame.camera_to_base);
  EXPECT_EQ(c.support_plane.requirement, d.support_plane.requirement);
  EXPECT_EQ(c.support_plane.distance_threshold, d.support_plane.distance_threshold);
  EXPECT_EQ(c.support_plane.max_iterations, d.support_plane.max_iterations);
  EXPECT_EQ(c.support_plane.min_inliers, d.support_plane.min_inliers);
  EXPECT_EQ(c.support_plane.min_extent, d.support_plane.min_extent);
  EXPECT_EQ(c.support_plane.seed, d.support_plane.seed);
  EXPECT_EQ(c.workspace.min, d.workspace.min);
  EXPECT_EQ(c.workspace.max, d.workspace.max);
  EXPECT_EQ(c.clustering.tolerance, d.clustering.tolerance);
  EXPECT_EQ(c.clustering.min_points, d.clustering.min_points);
  EXPECT_EQ(c.clustering.max_points, d.clustering.max_points);
  EXPECT_EQ(c.outlier_removal.enabled, d.outlier_removal.enabled);
  EXPECT_EQ(c.outlier_removal.radius, d.outlier_removal.radius);
  EXPECT_EQ(c.outlier_removal.min_neighbors, d.outlier_removal.min_neighbors);
  EXPECT_EQ(c.smoothing.enabled, d.smoothing.enabled);
  EXPECT_EQ(c.smoothing.search_radius, d.smoothing.search_radius);
  EXPECT_EQ(c.smoothing.polynomial_order, d.smoothing.polynomial_order);
  EXPECT_EQ(c.selection.neighbors, d.selection.neighbors);
  EXPECT_EQ(c.selection.flat_threshold, d.selection.flat_threshold);
  EXPECT_EQ(c.selection.edge_quantile, d.selection.edge_quantile);
  EXPECT_EQ(c.selection.min_points, d.selection.min_points);
  EXPECT_EQ(c.selection.radius_factor, d.selection.radius_factor);
  EXPECT_EQ(c.selection.max_points, d.selection.max_points);
  EXPECT_EQ(c.primitives, (std::vector<std::string>{"sphere", "cylinder", "box"}));
  EXPECT_EQ(c.primitives, d.primitives);
  EXPECT_EQ(c.robot, d.robot);
  // Absent plugin subtrees get their schema's defaults.
  EXPECT_EQ(c.strategies, d.strategies);  // the paper's table for each type
  // 3 primitives, their 3 strategies, the robot, the segmenter
  ASSERT_EQ(c.plugin_configs.size(), 8u);
  EXPECT_DOUBLE_EQ(c.plugin_configs.at("sphere")["radius_max"].get<double>(), 0.2);
  EXPECT_EQ(c.plugin_configs.at("cylinder")["k"], 1);
  EXPECT_EQ(c.plugin_configs.at("box"), nlohmann::json::object());
  EXPECT_DOUBLE_EQ(c.plugin_configs.at("parallel_gripper")["max_opening"].get<double>(), 0.08);
}

TEST_F(Config, FullConfigRoundTrips) {
  const std::string yaml = R"(
plugin_paths: [plugins, /opt/pg]
frame:
  mode: camera_to_base
  camera_to_base:
    - [0, -1, 0, 0.1]
    - [1, 0, 0, -0.2]
    - [0, 0, 1, 0.75]
    - [0, 0, 0, 1]
support_plane: {requirement: required, distance_threshold: 0.005, max_iterations: 500,
                min_inliers: 800, min_extent: 0.1, seed: 7}
workspace: {min: [-1, -1, 0.01], max: [1, 1, 0.5]}
clustering: {tolerance: 0.015, min_points: 100, max_points: 10000}
outlier_removal: {enabled: false, radius: 0.02, min_neighbors: 3}
smoothing: {enabled: false, search_radius: 0.03, polynomial_order: 1}
selection: {neighbors: 20, flat_threshold: 0.02, edge_quantile: 0.9, min_points: 50, radius_factor: 1.1, max_points: 900}
primitives: [box, sphere]
robot: parallel_gripper
sphere: {radius_max: 0.1}
parallel_gripper:
  max_opening: 0.12
)";
  const DeploymentConfig c = load_config_string(yaml, "deploy.yaml", registry);
  EXPECT_EQ(c.source, "deploy.yaml");
  EXPECT_EQ(c.plugin_paths, (std::vector<std::string>{"plugins", "/opt/pg"}));
  EXPECT_EQ(c.frame.mode, FrameOptions::Mode::kCameraToBase);
  ASSERT_TRUE(c.frame.has_camera_to_base);
  EXPECT_EQ(c.frame.camera_to_base(0, 1), -1.0);
  EXPECT_EQ(c.frame.camera_to_base(2, 3), 0.75);
  EXPECT_EQ(c.support_plane.requirement, SupportPlaneOptions::Requirement::kRequired);
  EXPECT_EQ(c.support_plane.distance_threshold, 0.005);
  EXPECT_EQ(c.support_plane.max_iterations, 500);
  EXPECT_EQ(c.support_plane.min_inliers, 800);
  EXPECT_EQ(c.support_plane.min_extent, 0.1);
  EXPECT_EQ(c.support_plane.seed, 7u);
  EXPECT_EQ(c.workspace.min, Eigen::Vector3d(-1, -1, 0.01));
  EXPECT_EQ(c.workspace.max, Eigen::Vector3d(1, 1, 0.5));
  EXPECT_EQ(c.clustering.tolerance, 0.015);
  EXPECT_EQ(c.clustering.min_points, 100);
  EXPECT_EQ(c.clustering.max_points, 10000);
  EXPECT_FALSE(c.outlier_removal.enabled);
  EXPECT_EQ(c.outlier_removal.radius, 0.02);
  EXPECT_EQ(c.outlier_removal.min_neighbors, 3);
  EXPECT_FALSE(c.smoothing.enabled);
  EXPECT_EQ(c.smoothing.search_radius, 0.03);
  EXPECT_EQ(c.smoothing.polynomial_order, 1);
  EXPECT_EQ(c.selection.neighbors, 20);
  EXPECT_EQ(c.selection.flat_threshold, 0.02);
  EXPECT_EQ(c.selection.edge_quantile, 0.9);
  EXPECT_EQ(c.selection.min_points, 50);
  EXPECT_EQ(c.selection.radius_factor, 1.1);
  EXPECT_EQ(c.selection.max_points, 900);
  EXPECT_EQ(c.primitives, (std::vector<std::string>{"box", "sphere"}));
  EXPECT_EQ(c.plugin_configs.size(), 6u);  // cylinder and cylinder_paper are not configured
  EXPECT_DOUBLE_EQ(c.plugin_configs.at("sphere")["radius_max"].get<double>(), 0.1);
  EXPECT_EQ(c.plugin_configs.at("sphere")["band"], nlohmann::json::array({0.0, 0.5}));
  EXPECT_DOUBLE_EQ(c.plugin_configs.at("parallel_gripper")["max_opening"].get<double>(), 0.12);
}

TEST_F(Config, RelativePluginPathsResolveAgainstTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / "pg_config_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "deploy.yaml";
  std::ofstream(file) << "plugin_paths: [plugins, ../other]\n";
  const DeploymentConfig c = load_config(file.string(), registry);
  EXPECT_EQ(c.source, file.string());
  const std::vector<std::string> path = registry.search_path();
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path[0], (dir / "plugins").lexically_normal().string());
  EXPECT_EQ(path[1], (dir / "../other").lexically_normal().string());
  std::filesystem::remove_all(dir);
}

// `strategies`: each primitive type gets the paper's table unless the file lists its own; each
// listed strategy is loaded with its subtree, and every mistake names the key and the file.
TEST_F(Config, StrategiesDefaultToThePapersTablesAndLoadTheirSubtrees) {
  const DeploymentConfig d = load_config_string("primitives: [sphere, cylinder]\n", "d", registry);
  EXPECT_EQ(d.strategies, (std::map<std::string, std::vector<std::string>>{
                              {"sphere", {"sphere_paper"}}, {"cylinder", {"cylinder_paper"}}}));
  EXPECT_EQ(d.plugin_configs.at("cylinder_paper"), nlohmann::json({{"k", 1}}));
  const DeploymentConfig c = load_config_string(
      "primitives: [cylinder, cone]\nstrategies:\n  cylinder: [rim, cylinder_paper]\n"
      "  cone: [rim]\nrim:\n  k: 3\n",
      "d", registry);
  EXPECT_EQ(c.strategies.at("cylinder"), (std::vector<std::string>{"rim", "cylinder_paper"}));
  EXPECT_EQ(c.plugin_configs.at("rim"), nlohmann::json({{"k", 3}}));
  EXPECT_EQ(config_to_json(c)["strategies"]["cone"], nlohmann::json::array({"rim"}));
}

TEST_F(Config, StrategyMistakesNameTheKeyAndTheFile) {
  EXPECT_EQ(error_of("strategies:\n  cylinder: [box_paper]\n"),
            "`strategies.cylinder`: grasp strategy `box_paper` serves box, not cylinder, at "
            "deploy.yaml:2");
  EXPECT_EQ(error_of("primitives: [cone]\n")
                .rfind("`strategies.cone`: expected a list of grasp "
                       "strategy plugins for primitive `cone`",
                       0),
            0u)
      << error_of("primitives: [cone]\n");
  EXPECT_EQ(error_of("strategies:\n  wheel: [rim]\n"),
            "`strategies.wheel`: expected a primitive type listed in `primitives`, got wheel, at "
            "deploy.yaml:2");
  const std::string unknown = error_of("strategies:\n  box: [no_such]\n");
  EXPECT_EQ(unknown.rfind("`strategies.box`: unknown grasp strategy `no_such` (", 0), 0u)
      << unknown;
  EXPECT_NE(unknown.find("deploy.yaml:2"), std::string::npos) << unknown;
  EXPECT_EQ(error_of("strategies:\n  box: []\n").rfind("`strategies.box`", 0), 0u);
  EXPECT_EQ(error_of("strategies:\n  box: [box_paper, box_paper]\n").rfind("`strategies.box`", 0),
            0u);
}

TEST_F(Config, SyntaxError) {
  const std::string e = error_of("frame:\n  mode: [support_plane\nclustering: {}\n");
  EXPECT_EQ(e.rfind("YAML syntax error at deploy.yaml:", 0), 0u) << e;
}

TEST_F(Config, UnreadableFile) {
  EXPECT_THROW(load_config("/nonexistent/deploy.yaml", registry), ConfigError);
}

TEST_F(Config, WrongType) {
  EXPECT_EQ(error_of("clustering:\n  tolerance: 0.02\n  min_points: lots\n"),
            "`clustering.min_points`: expected an integer >= 1, got \"lots\", at deploy.yaml:3");
  EXPECT_EQ(error_of("outlier_removal: {enabled: 1}\n"),
            "`outlier_removal.enabled`: expected true or false, got 1, at deploy.yaml:1");
}

TEST_F(Config, OutOfRange) {
  EXPECT_EQ(
      error_of("support_plane:\n  distance_threshold: -0.01\n"),
      "`support_plane.distance_threshold`: expected a number > 0, got -0.01, at deploy.yaml:2");
  EXPECT_EQ(
      error_of("selection: {edge_quantile: 1.5}\n"),
      "`selection.edge_quantile`: expected a number >= 0 and <= 1, got 1.5, at deploy.yaml:1");
  EXPECT_EQ(
      error_of("selection:\n  queries: -1\n"),
      "`selection.queries`: expected an integer >= 0 and <= 1000000, got -1, at deploy.yaml:2");
}

TEST_F(Config, UnknownCoreKey) {
  EXPECT_EQ(error_of("frame:\n  mode: support_plane\n  modee: camera_to_base\n"),
            "`frame.modee`: unknown key (expected one of: camera_to_base, mode), at deploy.yaml:3");
  const std::string e = error_of("clustering: {}\nclusterin: {}\n");
  EXPECT_EQ(e.rfind("`clusterin`: unknown key (expected one of: clustering, collision, frame,", 0),
            0u)
      << e;
  EXPECT_NE(e.find("or a configured plugin: sphere, cylinder, box, sphere_paper, cylinder_paper, "
                   "box_paper, parallel_gripper, euclidean), at "
                   "deploy.yaml:2"),
            std::string::npos)
      << e;
  // A subtree for a plugin that is not configured is an unknown key too.
  EXPECT_EQ(
      error_of("primitives: [sphere]\ncylinder: {k: 2}\n").rfind("`cylinder`: unknown key", 0), 0u);
}

TEST_F(Config, BadEnum) {
  EXPECT_EQ(error_of("support_plane: {requirement: always}\n"),
            "`support_plane.requirement`: expected one of: optional, required, got \"always\", at "
            "deploy.yaml:1");
}

TEST_F(Config, BadCameraToBase) {
  EXPECT_EQ(
      error_of("frame:\n  mode: camera_to_base\n"),
      "`frame.camera_to_base`: required when `frame.mode` is camera_to_base, at deploy.yaml:2");
  EXPECT_EQ(error_of("frame:\n  camera_to_base: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]\n"),
            "`frame.camera_to_base`: expected a list of 4 lists, got a list of 3 items, at "
            "deploy.yaml:2");
  const std::string last_row = error_of(
      "frame:\n  camera_to_base:\n    - [1, 0, 0, 0]\n    - [0, 1, 0, 0]\n    - [0, 0, 1, 0]\n"
      "    - [0, 0, 1, 1]\n");
  EXPECT_EQ(
      last_row.rfind("`frame.camera_to_base`: expected a rigid transform with last row 0 0 0 1", 0),
      0u)
      << last_row;
  EXPECT_NE(last_row.find("at deploy.yaml:3"), std::string::npos) << last_row;
  // Scale 2 is not a rotation; a mirror (det -1) is not either.
  for (const char* m : {"[[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
                        "[[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]"}) {
    const std::string e = error_of(std::string("frame: {camera_to_base: ") + m + "}\n");
    EXPECT_EQ(e.rfind("`frame.camera_to_base`: expected a rigid transform (orthonormal rotation, "
                      "det +1)",
                      0),
              0u)
        << e;
  }
  // A rotation written with 4 decimals is accepted (30 degrees about z).
  EXPECT_EQ(error_of("frame: {camera_to_base: [[0.8660, -0.5, 0, 0], [0.5, 0.8660, 0, 0], "
                     "[0, 0, 1, 0], [0, 0, 0, 1]]}\n"),
            "(no error)");
}

TEST_F(Config, CrossFieldRanges) {
  EXPECT_EQ(error_of("workspace:\n  min: [-1, -1, 0.7]\n  max: [1, 1, 0.6]\n"),
            "`workspace.min`: expected below `workspace.max` on every axis, got z 0.7 >= 0.6, at "
            "deploy.yaml:2");
  EXPECT_EQ(error_of("clustering: {min_points: 500, max_points: 400}\n"),
            "`clustering.min_points`: expected <= `clustering.max_points` (400), got 500, at "
            "deploy.yaml:1");
}

TEST_F(Config, PluginSubtreeViolation) {
  EXPECT_EQ(error_of("sphere:\n  radius_max: -1\n"),
            "`sphere.radius_max`: expected a number > 0, got -1, at deploy.yaml:2");
  EXPECT_EQ(error_of("robot: parallel_gripper\nparallel_gripper:\n  max_openin: 0.1\n"),
            "`parallel_gripper.max_openin`: unknown key (expected one of: max_opening), at "
            "deploy.yaml:3");
}

TEST_F(Config, UnknownPlugin) {
  try {
    load_config_string("primitives: [sphere, torus]\n", "deploy.yaml", registry);
    FAIL() << "expected a PluginError";
  } catch (const PluginError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("torus"), std::string::npos) << m;
    EXPECT_NE(m.find("listed in `primitives` at deploy.yaml:1"), std::string::npos) << m;
  }
  EXPECT_THROW(load_config_string("robot: no_such_robot\n", "deploy.yaml", registry), PluginError);
}

TEST_F(Config, DefaultYamlReloadsToTheDefaults) {
  const std::string yaml = default_config_yaml(registry);
  EXPECT_NE(yaml.find("# RANSAC inlier distance to the plane, metres."), std::string::npos);
  EXPECT_NE(yaml.find("sphere:\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  radius_max: 0.2\n"), std::string::npos) << yaml;
  const DeploymentConfig c = load_config_string(yaml, "default.yaml", registry);
  const DeploymentConfig d = default_config(registry);
  EXPECT_EQ(c.workspace.min, d.workspace.min);
  EXPECT_EQ(c.support_plane.distance_threshold, d.support_plane.distance_threshold);
  EXPECT_EQ(c.primitives, d.primitives);
  EXPECT_EQ(c.plugin_configs, d.plugin_configs);
  EXPECT_EQ(c.frame.has_camera_to_base, false);
}

}  // namespace
}  // namespace primgrasp

namespace primgrasp {
namespace {

// docs/config.md documents every key of the schema with its default.
TEST(ConfigDocs, EveryKeyIsDocumentedWithItsDefault) {
  std::ifstream in(std::string(PRIMGRASP_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md is missing";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const nlohmann::json schema =
      nlohmann::json::parse(config::load_schema_file("config.schema.json"));
  int checked = 0;
  for (auto p = schema["properties"].begin(); p != schema["properties"].end(); ++p) {
    const nlohmann::json& s = p.value();
    auto check = [&](const std::string& key, const nlohmann::json& ks) {
      ++checked;
      const std::string row = "| `" + key + "` |";
      const std::size_t at = doc.find(row);
      ASSERT_NE(at, std::string::npos) << "docs/config.md does not document `" << key << "`";
      std::string line = doc.substr(at, doc.find('\n', at) - at);
      line.erase(std::remove(line.begin(), line.end(), ' '), line.end());
      EXPECT_NE(line.find("`" + ks["default"].dump() + "`"), std::string::npos)
          << "docs/config.md: `" << key << "` should show default " << ks["default"].dump();
    };
    if (s.contains("properties")) {
      for (auto q = s["properties"].begin(); q != s["properties"].end(); ++q) {
        check(p.key() + "." + q.key(), q.value());
      }
    } else {
      check(p.key(), s);
    }
  }
  EXPECT_GT(checked, 20);
}

}  // namespace
}  // namespace primgrasp
