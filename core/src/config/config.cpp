// load_config(): the YAML deployment config -> DeploymentConfig (schemas/config.schema.json).
#include "primgrasp/config.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <sstream>

#include <Eigen/Dense>

#include "config/yaml_schema.h"
#include "primgrasp/error.h"
#include "primgrasp/registry.h"

namespace primgrasp {
namespace {

using json = nlohmann::json;

const json& core_schema() {
  static const json kSchema =
      config::parse_schema_text(config::load_schema_file("config.schema.json"), "the config");
  return kSchema;
}

// The deepest existing node along `keys` (for the line of a message).
YAML::Node nearest(const YAML::Node& root, std::initializer_list<const char*> keys) {
  YAML::Node n = root;
  for (const char* k : keys) {
    if (!n.IsMap()) break;
    bool found = false;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == k) {
        n.reset(it->second);  // rebind; operator= would overwrite the node's content
        found = true;
        break;
      }
    }
    if (!found) break;
  }
  return n;
}

YAML::Node child(const YAML::Node& map, const std::string& key, YAML::Node* key_node = nullptr) {
  if (!map.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      if (key_node) key_node->reset(it->first);
      return it->second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

Eigen::Vector3d vec3(const json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

[[noreturn]] void fail(const std::string& key, const std::string& what, const YAML::Node& at,
                       const std::string& source) {
  throw ConfigError("`" + key + "`: " + what + ", at " + config::location(at, source));
}

// Checks a schema cannot express.
void cross_check(const DeploymentConfig& c, const YAML::Node& root, const std::string& source) {
  if (c.frame.mode == FrameOptions::Mode::kCameraToBase && !c.frame.has_camera_to_base) {
    fail("frame.camera_to_base", "required when `frame.mode` is camera_to_base",
         nearest(root, {"frame", "camera_to_base"}), source);
  }
  if (c.frame.has_camera_to_base) {
    const Eigen::Matrix4d& T = c.frame.camera_to_base;
    const YAML::Node at = nearest(root, {"frame", "camera_to_base"});
    std::ostringstream got;
    if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
      got << T.row(3);
      fail("frame.camera_to_base",
           "expected a rigid transform with last row 0 0 0 1, got " + got.str(), at, source);
    }
    // 1e-3 admits rotations typed with 4 decimals (entry error ~5e-5) and rejects scaling or
    // shear of more than 0.1 %.
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!(off <= 1e-3) || R.determinant() <= 0) {
      got << "a rotation block with |R^T R - I| = " << off << " and det " << R.determinant();
      fail("frame.camera_to_base",
           "expected a rigid transform (orthonormal rotation, det +1), got " + got.str(), at,
           source);
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (!(c.workspace.min[i] < c.workspace.max[i])) {
      std::ostringstream got;
      got << "xyz"[i] << " " << c.workspace.min[i] << " >= " << c.workspace.max[i];
      fail("workspace.min", "expected below `workspace.max` on every axis, got " + got.str(),
           nearest(root, {"workspace", "min"}), source);
    }
  }
  if (c.clustering.min_points > c.clustering.max_points) {
    fail("clustering.min_points",
         "expected <= `clustering.max_points` (" + std::to_string(c.clustering.max_points) +
             "), got " + std::to_string(c.clustering.min_points),
         nearest(root, {"clustering", "min_points"}), source);
  }
}

void apply_core(const json& j, DeploymentConfig& c) {
  c.plugin_paths = j["plugin_paths"].get<std::vector<std::string>>();
  c.threads = j["threads"].get<int>();
  const json& f = j["frame"];
  c.frame.mode = f["mode"] == "camera_to_base" ? FrameOptions::Mode::kCameraToBase
                                               : FrameOptions::Mode::kSupportPlane;
  c.frame.has_camera_to_base = !f["camera_to_base"].is_null();
  c.frame.camera_to_base.setIdentity();
  if (c.frame.has_camera_to_base) {
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k)
        c.frame.camera_to_base(r, k) = f["camera_to_base"][r][k].get<double>();
    }
  }
  const json& sp = j["support_plane"];
  c.support_plane.requirement = sp["requirement"] == "required"
                                    ? SupportPlaneOptions::Requirement::kRequired
                                    : SupportPlaneOptions::Requirement::kOptional;
  c.support_plane.distance_threshold = sp["distance_threshold"].get<double>();
  c.support_plane.max_iterations = sp["max_iterations"].get<int>();
  c.support_plane.ransac_points = sp["ransac_points"].get<int>();
  c.support_plane.min_inliers = sp["min_inliers"].get<int>();
  c.support_plane.min_extent = sp["min_extent"].get<double>();
  c.support_plane.cropped_min_extent = sp["cropped_min_extent"].get<double>();
  c.support_plane.seed = sp["seed"].get<std::uint64_t>();
  c.workspace.min = vec3(j["workspace"]["min"]);
  c.workspace.max = vec3(j["workspace"]["max"]);
  const json& cl = j["clustering"];
  c.clustering.tolerance = cl["tolerance"].get<double>();
  c.clustering.min_points = cl["min_points"].get<int>();
  c.clustering.max_points = cl["max_points"].get<int>();
  const json& o = j["outlier_removal"];
  c.outlier_removal.enabled = o["enabled"].get<bool>();
  c.outlier_removal.radius = o["radius"].get<double>();
  c.outlier_removal.min_neighbors = o["min_neighbors"].get<int>();
  const json& sm = j["smoothing"];
  c.smoothing.enabled = sm["enabled"].get<bool>();
  c.smoothing.search_radius = sm["search_radius"].get<double>();
  c.smoothing.polynomial_order = sm["polynomial_order"].get<int>();
  c.smoothing.support_spacing = sm["support_spacing"].get<double>();
  c.smoothing.neighbor_spacing = sm["neighbor_spacing"].get<double>();
  const json& se = j["selection"];
  c.selection.neighbors = se["neighbors"].get<int>();
  c.selection.flat_threshold = se["flat_threshold"].get<double>();
  c.selection.edge_quantile = se["edge_quantile"].get<double>();
  c.selection.min_points = se["min_points"].get<int>();
  c.selection.radius_factor = se["radius_factor"].get<double>();
  c.selection.max_points = se["max_points"].get<int>();
  c.selection.queries = se["queries"].get<int>();
  c.selection.method = se["method"].get<std::string>() == "paper"
                           ? SelectionOptions::Method::kPaper
                           : SelectionOptions::Method::kCompare;
  c.selection.fit_tolerance = se["fit_tolerance"].get<double>();
  c.selection.fit_margin = se["fit_margin"].get<double>();
  const json& co = j["collision"];
  c.collision.enabled = co["enabled"].get<bool>();
  c.collision.action = co["action"].get<std::string>() == "drop" ? CollisionOptions::Action::kDrop
                                                                 : CollisionOptions::Action::kKeep;
  c.collision.margin = co["margin"].get<double>();
  c.collision.min_points = co["min_points"].get<int>();
  c.primitives = j["primitives"].get<std::vector<std::string>>();
  c.strategies = j["strategies"].get<std::map<std::string, std::vector<std::string>>>();
  c.robot = j["robot"].get<std::string>();
  c.segmenter = j["segmenter"].get<std::string>();
}

// The paper's table for a primitive type (Tables II-IV), or "" when it has none.
std::string default_strategy(const std::string& type) {
  const DeploymentConfig defaults;
  const auto it = defaults.strategies.find(type);
  return it == defaults.strategies.end() ? std::string() : it->second.front();
}

// Plugin names as written (before validation), to tell plugin subtrees from unknown keys.
std::vector<std::string> names_in(const YAML::Node& n, std::vector<std::string> fallback) {
  if (!n.IsDefined() || n.IsNull()) return fallback;
  std::vector<std::string> out;
  if (n.IsScalar()) out.push_back(n.Scalar());
  if (n.IsSequence()) {
    for (const YAML::Node& x : n) {
      if (x.IsScalar()) out.push_back(x.Scalar());
    }
  }
  return out;
}

// The directories that may hold gripper files: `grippers/` beside each plugin directory on the
// registry's search path (lib/primgrasp/grippers next to lib/primgrasp/plugins).
std::vector<std::filesystem::path> gripper_dirs(const PluginRegistry& registry) {
  std::vector<std::filesystem::path> dirs;
  for (const std::string& d : registry.search_path()) {
    const std::filesystem::path dir = std::filesystem::path(d).lexically_normal();
    const std::filesystem::path g =
        (dir.has_filename() ? dir : dir.parent_path()).parent_path() / "grippers";
    if (std::find(dirs.begin(), dirs.end(), g) == dirs.end()) dirs.push_back(g);
  }
  return dirs;
}

// `dir/NAME.yaml` from the first gripper directory that has it, or "".
std::string find_gripper_file(const PluginRegistry& registry, const std::string& name) {
  std::error_code ec;
  for (const std::filesystem::path& dir : gripper_dirs(registry)) {
    const std::filesystem::path f = dir / (name + ".yaml");
    if (std::filesystem::is_regular_file(f, ec)) return f.string();
  }
  return {};
}

// `over` laid over `base`, key by key (mappings merge recursively; anything else replaces).
// The nodes keep their marks, so messages still point at the file:line they came from.
YAML::Node overlay(const YAML::Node& base, const YAML::Node& over) {
  if (!over.IsDefined() || over.IsNull()) return base;
  if (!base.IsMap() || !over.IsMap()) return over;
  YAML::Node out(YAML::NodeType::Map);
  for (auto it = base.begin(); it != base.end(); ++it) {
    const YAML::Node o = child(over, it->first.Scalar());
    out.force_insert(it->first, o.IsDefined() ? overlay(it->second, o) : it->second);
  }
  for (auto it = over.begin(); it != over.end(); ++it) {
    if (!it->first.IsScalar() || !child(base, it->first.Scalar()).IsDefined()) {
      out.force_insert(it->first, it->second);
    }
  }
  return out;
}

// A gripper file: `plugin: <robot plugin>` and that plugin's keys. The config's own subtree
// under the gripper's name overrides single keys. Afterwards `c.robot` is the plugin, and its
// subtree in `c.plugin_configs` holds the merged, validated settings.
void load_gripper_file(const std::string& file, const YAML::Node& root, const std::string& source,
                       PluginRegistry& registry, DeploymentConfig& c) {
  const std::string name = c.robot;
  const YAML::Node doc = config::parse_yaml_file(file);
  if (!doc.IsMap()) {
    throw ConfigError("`(top level)`: expected a mapping with `plugin` and the gripper keys, at " +
                      config::location(doc, file));
  }
  const YAML::Node plugin = child(doc, "plugin");
  if (!plugin.IsDefined() || !plugin.IsScalar() || plugin.Scalar() == name) {
    throw ConfigError("`plugin`: expected the name of a robot plugin (e.g. parallel_gripper), at " +
                      config::location(plugin.IsDefined() ? plugin : doc, file));
  }
  PluginInfo info;
  try {
    info = registry.find(PluginKind::kRobotAdapter, plugin.Scalar());
  } catch (const PluginError& e) {
    throw PluginError(std::string(e.what()) + " (named by `plugin` at " +
                      config::location(plugin, file) + ", the gripper file of `robot: " + name +
                      "`)");
  }
  YAML::Node settings(YAML::NodeType::Map);
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (!(it->first.IsScalar() && it->first.Scalar() == "plugin")) {
      settings.force_insert(it->first, it->second);
    }
  }
  const std::shared_ptr<const json> parsed = config::parsed_schema_text(
      info.config_schema, "plugin `" + info.name + "` (" + info.file + ")");
  const json& schema = *parsed;
  (void)config::validate_yaml(settings, schema, file, name);  // the file's own errors name it
  c.plugin_configs[info.name] =
      config::validate_yaml(overlay(settings, child(root, name)), schema, source, name);
  c.robot = info.name;
  c.gripper_file = file;
}

// The names of the plugins the document configures: each names a subtree of its settings.
std::vector<std::string> configured_plugin_names(const YAML::Node& root) {
  const DeploymentConfig defaults;
  std::vector<std::string> names = names_in(child(root, "primitives"), defaults.primitives);
  const std::vector<std::string> types = names;
  const YAML::Node strategies = child(root, "strategies");
  for (const std::string& type : types) {
    const YAML::Node listed = child(strategies, type);
    const std::vector<std::string> more = names_in(listed, {default_strategy(type)});
    names.insert(names.end(), more.begin(), more.end());
  }
  for (const char* key : {"robot", "segmenter"}) {
    const std::string fallback = key == std::string("robot") ? defaults.robot : defaults.segmenter;
    const std::vector<std::string> more = names_in(child(root, key), {fallback});
    names.insert(names.end(), more.begin(), more.end());
  }
  return names;
}

// The top level's core keys, checked by the core schema; a key that is neither a core key nor
// a configured plugin's subtree is refused.
YAML::Node core_keys(const YAML::Node& root, const std::vector<std::string>& plugin_names,
                     const json& schema, const std::string& source) {
  YAML::Node core(YAML::NodeType::Map);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    if (schema["properties"].contains(key)) {
      core.force_insert(it->first, it->second);
    } else if (std::find(plugin_names.begin(), plugin_names.end(), key) == plugin_names.end()) {
      std::string allowed;
      for (auto p = schema["properties"].begin(); p != schema["properties"].end(); ++p) {
        allowed += (allowed.empty() ? "" : ", ") + p.key();
      }
      std::string plugins;
      for (const std::string& p : plugin_names) plugins += (plugins.empty() ? "" : ", ") + p;
      throw ConfigError("`" + key + "`: unknown key (expected one of: " + allowed +
                        (plugins.empty() ? "" : "; or a configured plugin: " + plugins) + "), at " +
                        config::location(it->first, source));
    }
  }
  return core;
}

// Earlier entries are searched first; add_search_path() prepends, so add in reverse.
void add_plugin_paths(const DeploymentConfig& c, const std::filesystem::path& base_dir,
                      PluginRegistry& registry) {
  for (auto it = c.plugin_paths.rbegin(); it != c.plugin_paths.rend(); ++it) {
    std::filesystem::path p(*it);
    if (p.is_relative()) p = base_dir / p;
    registry.add_search_path(p.lexically_normal().string());
  }
}

// Finds each configured plugin and validates its subtree against the plugin's own schema.
class PluginSubtrees {
 public:
  PluginSubtrees(const YAML::Node& root, const std::string& source, PluginRegistry& registry,
                 DeploymentConfig& c)
      : root_(root), source_(source), registry_(registry), c_(c) {}

  void load(PluginKind kind, const std::string& name, const char* listed_in) {
    PluginInfo info;
    try {
      info = registry_.find(kind, name);
    } catch (const PluginError& e) {
      const YAML::Node listed = child(root_, listed_in);
      throw PluginError(std::string(e.what()) + " (listed in `" + listed_in + "` " +
                        (listed.IsDefined() ? "at " + config::location(listed, source_)
                                            : std::string("by default")) +
                        ")");
    }
    const std::shared_ptr<const json> schema =
        config::parsed_schema_text(info.config_schema, "plugin `" + name + "` (" + info.file + ")");
    YAML::Node subtree = child(root_, name);
    c_.plugin_configs[name] = (!subtree.IsDefined() || subtree.IsNull())
                                  ? config::validate_json(json::object(), *schema, source_, name)
                                  : config::validate_yaml(subtree, *schema, source_, name);
  }

  // A grasp strategy listed under `key` (strategies.<type>); loaded once however often listed.
  PluginInfo load_strategy(const std::string& name, const std::string& key) {
    PluginInfo info;
    try {
      info = registry_.find(PluginKind::kGraspStrategy, name);
    } catch (const PluginError& e) {
      const YAML::Node listed = nearest(root_, {"strategies"});
      throw ConfigError(
          "`" + key + "`: unknown grasp strategy `" + name + "` (" + e.what() + "), " +
          (child(root_, "strategies").IsDefined() ? "at " + config::location(listed, source_)
                                                  : std::string("by default, in ") + source_));
    }
    if (!c_.plugin_configs.count(name)) load(PluginKind::kGraspStrategy, name, "strategies");
    return info;
  }

  // `robot` names a robot plugin, or else a shipped gripper file (docs/robots.md).
  void robot() {
    const std::string gripper = find_gripper_file(registry_, c_.robot);
    if (gripper.empty()) {
      try {
        load(PluginKind::kRobotAdapter, c_.robot, "robot");
      } catch (const PluginError& e) {
        std::string dirs;
        for (const auto& d : gripper_dirs(registry_)) {
          dirs += (dirs.empty() ? "" : ", ") + d.string();
        }
        throw PluginError(std::string(e.what()) + "; nor is there a gripper file " + c_.robot +
                          ".yaml in: " + dirs);
      }
      return;
    }
    try {
      (void)registry_.find(PluginKind::kRobotAdapter, c_.robot);
      load(PluginKind::kRobotAdapter, c_.robot, "robot");  // a plugin shadows a file
    } catch (const PluginError&) {
      load_gripper_file(gripper, root_, source_, registry_, c_);
    }
  }

 private:
  const YAML::Node& root_;
  const std::string& source_;
  PluginRegistry& registry_;
  DeploymentConfig& c_;
};

// `strategies` (docs/config.md): each listed type is a configured primitive, each primitive
// gets the paper's table when the file lists none for it (an error when it has no default),
// and each strategy serves the type it is listed for. Then each strategy's subtree is loaded.
void check_strategy_types(const YAML::Node& root, const std::string& source, DeploymentConfig& c) {
  for (const auto& [type, names] : c.strategies) {
    if (std::find(c.primitives.begin(), c.primitives.end(), type) == c.primitives.end()) {
      fail("strategies." + type, "expected a primitive type listed in `primitives`, got " + type,
           nearest(root, {"strategies", type.c_str()}), source);
    }
  }
  for (const std::string& type : c.primitives) {
    if (c.strategies.count(type)) continue;
    const std::string fallback = default_strategy(type);
    if (fallback.empty()) {
      fail("strategies." + type,
           "expected a list of grasp strategy plugins for primitive `" + type +
               "` (it has no default strategy), got none",
           nearest(root, {"strategies"}), source);
    }
    c.strategies[type] = {fallback};
  }
}

void load_strategies(const YAML::Node& root, const std::string& source, PluginSubtrees& plugins,
                     DeploymentConfig& c) {
  check_strategy_types(root, source, c);
  std::vector<std::string> loaded;
  for (const auto& [type, names] : c.strategies) {
    const std::string key = "strategies." + type;
    for (const std::string& name : names) {
      const YAML::Node at = nearest(root, {"strategies", type.c_str()});
      const bool again = std::find(loaded.begin(), loaded.end(), name) != loaded.end();
      if (!again && c.plugin_configs.count(name)) {
        fail(key,
             "expected a name different from every other plugin's (each names a config "
             "subtree), got " +
                 name,
             at, source);
      }
      const PluginInfo info = plugins.load_strategy(name, key);
      if (std::find(info.serves.begin(), info.serves.end(), type) == info.serves.end()) {
        std::string serves;
        for (const std::string& t : info.serves) serves += (serves.empty() ? "" : ", ") + t;
        fail(key, "grasp strategy `" + name + "` serves " + serves + ", not " + type, at, source);
      }
      if (!again) loaded.push_back(name);
    }
  }
}

DeploymentConfig load(const YAML::Node& doc, const std::string& source,
                      const std::filesystem::path& base_dir, PluginRegistry& registry) {
  YAML::Node root = doc;
  if (!root.IsDefined() || root.IsNull()) root.reset(YAML::Node(YAML::NodeType::Map));
  if (!root.IsMap()) {
    throw ConfigError("`(top level)`: expected a mapping of config keys, at " +
                      config::location(root, source));
  }
  const json& schema = core_schema();
  const YAML::Node core = core_keys(root, configured_plugin_names(root), schema, source);
  DeploymentConfig c;
  c.source = source;
  apply_core(config::validate_yaml(core, schema, source), c);
  cross_check(c, root, source);
  add_plugin_paths(c, base_dir, registry);

  PluginSubtrees plugins(root, source, registry, c);
  for (const std::string& p : c.primitives) plugins.load(PluginKind::kPrimitive, p, "primitives");
  if (c.plugin_configs.count(c.segmenter)) {
    fail("segmenter",
         "expected a name different from every primitive's (each names a config subtree), got " +
             c.segmenter,
         nearest(root, {"segmenter"}), source);
  }
  plugins.load(PluginKind::kSegmenter, c.segmenter, "segmenter");
  if (c.plugin_configs.count(c.robot)) {
    fail("robot",
         "expected a name different from every primitive's and the segmenter's (each names a "
         "config subtree), got " +
             c.robot,
         nearest(root, {"robot"}), source);
  }
  plugins.robot();
  load_strategies(root, source, plugins, c);
  return c;
}

// ---- the commented default document ---------------------------------------------------------

void comment(std::ostringstream& out, const std::string& text, const std::string& indent) {
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && indent.size() + 2 + line.size() + 1 + word.size() > 96) {
      out << indent << "# " << line << "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out << indent << "# " << line << "\n";
}

std::string scalar_text(const json& v) {
  if (v.is_string()) {
    const std::string& s = v.get_ref<const std::string&>();
    const bool plain =
        !s.empty() &&
        std::all_of(s.begin(), s.end(),
                    [](char ch) {
                      return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_';
                    }) &&
        s != "true" && s != "false" && s != "null" && !(s[0] >= '0' && s[0] <= '9');
    return plain ? s : v.dump();
  }
  if (v.is_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + scalar_text(v[i]);
    return out + "]";
  }
  return v.dump();  // numbers, booleans, null, objects as flow JSON (valid YAML)
}

// Keys in schema order (nlohmann::json sorts them): the pipeline order, easier to read.
void emit(std::ostringstream& out, const nlohmann::ordered_json& schema, const json& value,
          const std::string& indent) {
  for (auto p = schema["properties"].begin(); p != schema["properties"].end(); ++p) {
    const json& ps = p.value();
    if (ps.contains("description")) comment(out, ps["description"].get<std::string>(), indent);
    const json& v = value.contains(p.key()) ? value[p.key()] : json();
    if (v.is_object() && ps.contains("properties") && !ps["properties"].empty()) {
      out << indent << p.key() << ":\n";
      emit(out, ps, v, indent + "  ");
    } else if (!value.contains(p.key())) {
      // No default: the key is optional and its owner derives the value; show it commented out.
      out << indent << "# " << p.key() << ": (no default)\n";
    } else {
      out << indent << p.key() << ": " << scalar_text(v) << "\n";
    }
  }
}

}  // namespace

DeploymentConfig load_config(const std::string& path, PluginRegistry& registry) {
  const YAML::Node doc = config::parse_yaml_file(path);
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  return load(doc, path, dir, registry);
}

DeploymentConfig load_config_string(const std::string& yaml, const std::string& source_name,
                                    PluginRegistry& registry) {
  return load(config::parse_yaml_string(yaml, source_name), source_name,
              std::filesystem::current_path(), registry);
}

DeploymentConfig default_config(PluginRegistry& registry) {
  return load(YAML::Node(YAML::NodeType::Map), "<defaults>", std::filesystem::current_path(),
              registry);
}

std::string default_config_yaml(PluginRegistry& registry) {
  const json& schema = core_schema();
  const json core = config::validate_json(json::object(), schema, "<defaults>");
  std::ostringstream out;
  out << "# primgrasp deployment config: every key with its default (docs/config.md).\n";
  comment(out, schema["description"].get<std::string>(), "");
  out << "\n";
  emit(out, nlohmann::ordered_json::parse(config::load_schema_file("config.schema.json")), core,
       "");
  auto plugin = [&](PluginKind kind, const std::string& name) {
    out << "\n";
    try {
      const PluginInfo info = registry.find(kind, name);
      const json ps = config::parse_schema_text(info.config_schema, "plugin `" + name + "`");
      const json values = config::validate_json(json::object(), ps, "<defaults>", name);
      comment(out,
              "Config of the " + std::string(to_string(kind)) + " plugin `" + name + "` " +
                  info.version +
                  (ps.contains("description") ? ": " + ps["description"].get<std::string>()
                                              : std::string(".")),
              "");
      if (ps.contains("properties") && !ps["properties"].empty()) {
        out << name << ":\n";
        emit(out, nlohmann::ordered_json::parse(info.config_schema), values, "  ");
      } else {
        out << name << ": {}\n";
      }
    } catch (const PluginError& e) {
      comment(out, "Plugin `" + name + "` is left out: " + e.what(), "");
    }
  };
  std::vector<std::string> strategies;
  for (const json& p : core["primitives"]) {
    plugin(PluginKind::kPrimitive, p.get<std::string>());
    const std::string s = default_strategy(p.get<std::string>());
    if (!s.empty()) strategies.push_back(s);
  }
  for (const std::string& s : strategies) plugin(PluginKind::kGraspStrategy, s);
  plugin(PluginKind::kRobotAdapter, core["robot"].get<std::string>());
  plugin(PluginKind::kSegmenter, core["segmenter"].get<std::string>());
  return out.str();
}

// ---- the effective config as JSON -------------------------------------------------------------

namespace {

json vec3_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

json frame_json(const FrameOptions& f) {
  json rows = nullptr;
  if (f.has_camera_to_base) {
    rows = json::array();
    for (int r = 0; r < 4; ++r) {
      rows.push_back(json::array({f.camera_to_base(r, 0), f.camera_to_base(r, 1),
                                  f.camera_to_base(r, 2), f.camera_to_base(r, 3)}));
    }
  }
  return {
      {"mode", f.mode == FrameOptions::Mode::kCameraToBase ? "camera_to_base" : "support_plane"},
      {"camera_to_base", rows}};
}

json scene_stages_json(const DeploymentConfig& c) {
  const SupportPlaneOptions& sp = c.support_plane;
  const SmoothingOptions& sm = c.smoothing;
  return {
      {"support_plane",
       {{"requirement",
         sp.requirement == SupportPlaneOptions::Requirement::kRequired ? "required" : "optional"},
        {"distance_threshold", sp.distance_threshold},
        {"max_iterations", sp.max_iterations},
        {"ransac_points", sp.ransac_points},
        {"min_inliers", sp.min_inliers},
        {"min_extent", sp.min_extent},
        {"cropped_min_extent", sp.cropped_min_extent},
        {"seed", sp.seed}}},
      {"workspace", {{"min", vec3_json(c.workspace.min)}, {"max", vec3_json(c.workspace.max)}}},
      {"clustering",
       {{"tolerance", c.clustering.tolerance},
        {"min_points", c.clustering.min_points},
        {"max_points", c.clustering.max_points}}},
      {"outlier_removal",
       {{"enabled", c.outlier_removal.enabled},
        {"radius", c.outlier_removal.radius},
        {"min_neighbors", c.outlier_removal.min_neighbors}}},
      {"smoothing",
       {{"enabled", sm.enabled},
        {"search_radius", sm.search_radius},
        {"polynomial_order", sm.polynomial_order},
        {"support_spacing", sm.support_spacing},
        {"neighbor_spacing", sm.neighbor_spacing}}}};
}

json selection_json(const SelectionOptions& se) {
  return {{"neighbors", se.neighbors},
          {"flat_threshold", se.flat_threshold},
          {"edge_quantile", se.edge_quantile},
          {"min_points", se.min_points},
          {"radius_factor", se.radius_factor},
          {"max_points", se.max_points},
          {"queries", se.queries},
          {"method", se.method == SelectionOptions::Method::kPaper ? "paper" : "compare"},
          {"fit_tolerance", se.fit_tolerance},
          {"fit_margin", se.fit_margin}};
}

}  // namespace

json config_to_json(const DeploymentConfig& config) {
  json j = scene_stages_json(config);
  j["plugin_paths"] = config.plugin_paths;
  j["threads"] = config.threads;
  j["frame"] = frame_json(config.frame);
  j["selection"] = selection_json(config.selection);
  j["primitives"] = config.primitives;
  j["strategies"] = config.strategies;
  j["robot"] = config.robot;
  for (const auto& [name, subtree] : config.plugin_configs) j[name] = subtree;
  return j;
}

std::string config_digest(const DeploymentConfig& config) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (const unsigned char c : config_to_json(config).dump()) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return std::string("fnv1a64:") + hex;
}

}  // namespace primgrasp
