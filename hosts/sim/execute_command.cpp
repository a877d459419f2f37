// `primgrasp eval execute SCENE.yaml [--detection DET.json] [--robot NAME] [--output OUT.json]`
// (docs/execution.md).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.h"
#include "execute.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/output.h"

namespace primgrasp::sim {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read scene '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The robot as the user named it: --robot, the config's gripper file, or the plugin.
std::string robot_name(const ExecuteArgs& args, const DeploymentConfig& config) {
  if (!args.robot.empty()) return args.robot;
  if (!config.gripper_file.empty()) {
    return std::filesystem::path(config.gripper_file).stem().string();
  }
  return config.robot;
}

}  // namespace

int run_execute(const ExecuteArgs& args) {
  const MassTable masses = load_mass_table(default_mass_table_path());
  const Pipeline pipeline(args.config, args.robot);
  const std::string base_dir = std::filesystem::path(args.scene).parent_path().string();
  RenderedScene s = render_scene(read_text(args.scene), args.scene, base_dir, {}, masses);
  attach_detection(s, args.detection.empty() ? pipeline.detector->detect(s.render.cloud, args.scene)
                                             : read_detection(args.detection));
  ExecuteOptions options;
  Simulator sim(s.scene, pipeline.robot->hand_volume(), options);
  nlohmann::json grasps = nlohmann::json::array();
  int succeeded = 0;
  double cpu = 0;
  for (std::size_t k = 0; k < s.detection.objects.size(); ++k) {
    const DetectedObject& o = s.detection.objects[k];
    if (s.target_of[k] < 0) continue;
    std::vector<int> order = o.grasp_order;
    if (order.size() != o.grasps.size()) order = order_without_collision(o);
    for (std::size_t r = 0; r < order.size(); ++r) {
      const Grasp& g = o.grasps[static_cast<std::size_t>(order[r])];
      ExecutedGrasp e;
      e.detected_object = static_cast<int>(k);
      e.object = s.target_of[k];
      e.grasp = order[r];
      e.rank = static_cast<int>(r);
      e.kind = to_string(g.kind);
      e.label = g.label;
      e.primitive = o.primitive ? o.primitive->type : "";
      e.fits_gripper = g.fits_gripper;
      e.collision_checked = g.collision.checked;
      e.collision_free = g.collision.free;
      e.result = sim.execute(to_world(g, s.world_from_detection), e.object);
      succeeded += e.result.success ? 1 : 0;
      cpu += e.result.cpu_s;
      grasps.push_back(to_json(e));
    }
  }
  nlohmann::json out = {{"scene", args.scene},
                        {"detection", args.detection.empty() ? "detected" : args.detection},
                        {"robot", robot_name(args, pipeline.config)},
                        {"executed", grasps.size()},
                        {"succeeded", succeeded},
                        {"cpu_s", cpu},
                        {"grasps", grasps}};
  out["success_rate"] =
      grasps.empty()
          ? nlohmann::json()
          : nlohmann::json(static_cast<double>(succeeded) / static_cast<double>(grasps.size()));
  const std::string text = out.dump(2) + "\n";
  if (args.output.empty()) {
    std::cout << text;
  } else {
    write_file_atomic(args.output, text);
  }
  return 0;
}

}  // namespace primgrasp::sim
