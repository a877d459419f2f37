// Executing the grasps of a detection on its rendered scene (docs/execution.md): what
// `primgrasp eval execute` and the execution benchmark share.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/synth.h"
#include "sim.h"

namespace primgrasp::sim {

// A deployment config, its registry, detector, primitives and robot adapter: one per thread.
struct Pipeline {
  PluginRegistry registry;
  DeploymentConfig config;
  std::unique_ptr<Detector> detector;
  std::map<std::string, std::shared_ptr<Primitive>> primitives;
  std::shared_ptr<RobotAdapter> robot;
  // `config_file` empty: the defaults; `robot` non-empty: replaces the config's `robot`;
  // `overrides`: YAML laid over the config's top level (e.g. "collision: {margin: 0.01}").
  Pipeline(const std::string& config_file, const std::string& robot,
           const std::string& overrides = "");
};

// A rendered scene, its ground truth, its simulation model and (once detected) the detection.
struct RenderedScene {
  std::string name;
  SynthResult render;
  SimScene scene;
  Detection detection;
  Eigen::Matrix4d world_from_detection = Eigen::Matrix4d::Identity();
  std::vector<int> target_of;  // per detected object: the truth object it grasps (-1: none)
};

// Renders `scene_yaml` (docs/synth.md; mesh files relative to `base_dir`), builds the simulation
// model (names: catalogue names of the objects, for their masses).
RenderedScene render_scene(const std::string& scene_yaml, const std::string& name,
                           const std::string& base_dir, const std::vector<std::string>& names,
                           const MassTable& masses);
// The detection of the scene (or a given one), its frame mapping and the object matching: a
// detected object grasps the truth object holding most of its indexed pixels, or, without
// indices, the truth object whose centre is nearest its centroid.
void attach_detection(RenderedScene& s, Detection detection);

// A grasp moved into the world frame.
Grasp to_world(const Grasp& g, const Eigen::Matrix4d& world_from_detection);

// The naive baseline a PCL user writes first: a top-down grasp at the cluster's centroid,
// closing along its smaller horizontal principal axis (detection frame). False without indices.
bool naive_grasp(const RenderedScene& s, const DetectedObject& object, const RobotAdapter& robot,
                 Grasp& out);
// The ideal grasps of truth object `id` (world frame): its true shape through the primitive's
// grasp strategy and the robot adapter; empty when it has no ideal primitive.
std::vector<Grasp> ideal_grasps(const RenderedScene& s, int id, const Pipeline& pipeline);

// The order without the collision check: grasps that fit the gripper first, then by score,
// then the strategy's order (the detector's grasp_order with every grasp counted as free).
std::vector<int> order_without_collision(const DetectedObject& object);

// One executed grasp, as written to OUT.json.
struct ExecutedGrasp {
  int detected_object = -1;  // index into the detection's objects (-1: ideal or baseline)
  int object = -1;           // the truth object it targets
  int grasp = -1;            // index into the detected object's grasps
  int rank = -1;             // position in the object's grasp_order
  std::string kind, label, primitive;
  bool fits_gripper = true;
  bool collision_checked = false, collision_free = true;
  GraspResult result;
};
nlohmann::json to_json(const ExecutedGrasp& e);

}  // namespace primgrasp::sim
