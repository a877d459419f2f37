// The grasps of a detection executed on its rendered scene (docs/execution.md).
#include "execute.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "eval.h"
#include "primgrasp/error.h"

namespace primgrasp::sim {
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

// The config text: the file (or nothing), `robot` replaced, the overrides laid over it.
std::string config_text(const std::string& file, const std::string& robot,
                        const std::string& overrides) {
  YAML::Node root(YAML::NodeType::Map);
  if (!file.empty()) {
    try {
      root = YAML::LoadFile(file);
    } catch (const YAML::BadFile&) {
      throw ConfigError("cannot read config '" + file + "'");
    } catch (const YAML::Exception& e) {
      throw ConfigError("config '" + file + "': " + e.what());
    }
    if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  }
  if (!robot.empty()) root["robot"] = robot;
  if (!overrides.empty()) {
    const YAML::Node over = YAML::Load(overrides);
    for (auto it = over.begin(); it != over.end(); ++it) {
      const std::string key = it->first.as<std::string>();
      if (it->second.IsMap() && root[key].IsMap()) {
        for (auto sub = it->second.begin(); sub != it->second.end(); ++sub) {
          root[key][sub->first.as<std::string>()] = sub->second;
        }
      } else {
        root[key] = it->second;
      }
    }
  }
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace

Pipeline::Pipeline(const std::string& config_file, const std::string& robot_name,
                   const std::string& overrides) {
  if (config_file.empty() && robot_name.empty() && overrides.empty()) {
    config = default_config(registry);
  } else {
    config = load_config_string(config_text(config_file, robot_name, overrides),
                                config_file.empty() ? "<defaults>" : config_file, registry);
  }
  detector = std::make_unique<Detector>(config, registry);
  for (const std::string& name : config.primitives) {
    primitives[name] = registry.create_primitive(name, config.plugin_configs.at(name));
  }
  robot = registry.create_robot_adapter(config.robot, config.plugin_configs.at(config.robot));
}

RenderedScene render_scene(const std::string& scene_yaml, const std::string& name,
                           const std::string& base_dir, const std::vector<std::string>& names,
                           const MassTable& masses) {
  RenderedScene s;
  s.name = name;
  s.render = render_scene_string(scene_yaml, name, base_dir);
  s.scene = scene_from_truth(s.render.ground_truth, names, masses);
  return s;
}

void attach_detection(RenderedScene& s, Detection detection) {
  s.detection = std::move(detection);
  s.world_from_detection = world_from_detection(s.render.ground_truth, s.detection.camera_to_base);
  const nlohmann::json& truth = s.render.ground_truth.at("objects");
  const std::vector<std::uint32_t>& labels = s.render.cloud.labels;
  s.target_of.assign(s.detection.objects.size(), -1);
  for (std::size_t k = 0; k < s.detection.objects.size(); ++k) {
    const DetectedObject& o = s.detection.objects[k];
    std::map<int, int> votes;
    for (int i : o.indices) {
      if (i < 0 || static_cast<std::size_t>(i) >= labels.size()) continue;
      const std::uint32_t l = labels[static_cast<std::size_t>(i)];
      if (l >= 10) ++votes[static_cast<int>(l / 10) - 1];
    }
    int best = -1, most = 0;
    for (const auto& [id, n] : votes) {
      if (n > most) std::tie(best, most) = std::make_tuple(id, n);
    }
    if (best < 0 && !truth.empty()) {  // no indices: the nearest truth centre
      const Eigen::Vector3d c = s.world_from_detection.topLeftCorner<3, 3>() * o.centroid +
                                s.world_from_detection.topRightCorner<3, 1>();
      double nearest = 1e300;
      for (const nlohmann::json& t : truth) {
        const double dist = (vec3(t.at("center")) - c).norm();
        if (dist < nearest) std::tie(nearest, best) = std::make_tuple(dist, t.at("id").get<int>());
      }
    }
    s.target_of[k] = best;
  }
}

Grasp to_world(const Grasp& g, const Eigen::Matrix4d& M) {
  Grasp w = g;
  w.pose = M * g.pose;
  w.pre_grasp = M * g.pre_grasp;
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = M.topRightCorner<3, 1>();
  w.g_p = R * g.g_p + t;
  w.g_p_offset = R * g.g_p_offset + t;
  w.g1 = R * g.g1 + t;
  w.g2 = R * g.g2 + t;
  return w;
}

bool naive_grasp(const RenderedScene& s, const DetectedObject& object, const RobotAdapter& robot,
                 Grasp& out) {
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Matrix3d R = s.detection.camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = s.detection.camera_to_base.topRightCorner<3, 1>();
  for (int i : object.indices) {
    if (i < 0 || static_cast<std::size_t>(i) >= s.render.cloud.size()) continue;
    const Eigen::Vector3f& p = s.render.cloud.points[static_cast<std::size_t>(i)];
    if (p.allFinite()) pts.push_back(R * p.cast<double>() + t);
  }
  if (pts.size() < 3) return false;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : pts) {
    const Eigen::Vector2d d = (p - c).head<2>();
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector3d minor(es.eigenvectors()(0, 0), es.eigenvectors()(1, 0), 0.0);
  double lo = 1e300, hi = -1e300;
  for (const Eigen::Vector3d& p : pts) {
    lo = std::min(lo, (p - c).dot(minor));
    hi = std::max(hi, (p - c).dot(minor));
  }
  GraspRequest q;
  q.kind = GraspKind::kTop;
  q.label = "naive_top";
  q.g_p = c;
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = minor;
  q.object_width = hi - lo;
  out = robot.make_grasp(q);
  return true;
}

std::vector<Grasp> ideal_grasps(const RenderedScene& s, int id, const Pipeline& pipeline) {
  const nlohmann::json& truth = s.render.ground_truth;
  for (const nlohmann::json& t : truth.at("objects")) {
    if (t.at("id").get<int>() != id) continue;
    PrimitiveModel model;
    Cluster cluster;
    std::string why;
    const Eigen::Vector3d sensor = vec3(truth.at("sensor").at("position"));
    if (!eval::ideal_model(t, Eigen::Matrix4d::Identity(), sensor, model, cluster, why)) return {};
    const auto prim = pipeline.primitives.find(model.type);
    if (prim == pipeline.primitives.end()) return {};
    return pipeline.detector->grasps(model, cluster).grasps;
  }
  return {};
}

std::vector<int> order_without_collision(const DetectedObject& object) {
  std::vector<int> order(object.grasps.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto rank = [&object](int i) {
    const Grasp& g = object.grasps[static_cast<std::size_t>(i)];
    return std::make_tuple(g.fits_gripper ? 0 : 1, -(std::isfinite(g.score) ? g.score : 0.0), i);
  };
  std::sort(order.begin(), order.end(), [&rank](int a, int b) { return rank(a) < rank(b); });
  return order;
}

nlohmann::json to_json(const ExecutedGrasp& e) {
  nlohmann::json j = {{"detected_object", e.detected_object},
                      {"object", e.object},
                      {"grasp", e.grasp},
                      {"rank", e.rank},
                      {"kind", e.kind},
                      {"label", e.label},
                      {"fits_gripper", e.fits_gripper},
                      {"success", e.result.success},
                      {"cause", to_string(e.result.cause)},
                      {"lift_height", e.result.lift_height},
                      {"object_width", e.result.object_width},
                      {"sim_time_s", e.result.end_time},
                      {"cpu_s", e.result.cpu_s}};
  if (!e.primitive.empty()) j["primitive"] = e.primitive;
  if (!e.result.hit.empty()) j["hit"] = e.result.hit;
  if (e.collision_checked) j["collision_free"] = e.collision_free;
  return j;
}

}  // namespace primgrasp::sim
