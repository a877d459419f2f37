// A plugin's descriptor as the loader checks it: ABI version, kind, name, version, config schema
// text and factory from the input; when the registry takes it, a config naming it (as a
// primitive, the robot, the segmenter or the sphere's grasp strategy) is loaded (its schema
// parsed and its defaults filled) and the Detector or scorer built, whose factory returns null,
// throws a ConfigError or returns a parallel gripper as the input says. The other plugins a
// config needs are linked statically.
//
// Input: 4 bytes ABI version, 1 byte kind, 1 byte flags (bit 0 thread_safe, bit 1 a factory,
// bits 2-3 what it does), then name, version, schema text and the served primitive types
// separated by NUL bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/intent.h"
#include "primgrasp/plugin.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/segmenter.h"
#include "primitives/sphere/sphere.h"
#include "robots/parallel_gripper/parallel_gripper.h"
#include "segmenters/euclidean/euclidean.h"
#include "strategies/sphere_paper/sphere_paper.h"

namespace {

int g_behaviour = 0;

template <typename T>
std::unique_ptr<T> factory(const nlohmann::json&) {
  if (g_behaviour == 1) throw primgrasp::ConfigError("`fuzz.key`: refused by the factory");
  return nullptr;
}

std::unique_ptr<primgrasp::RobotAdapter> robot_factory(const nlohmann::json& config) {
  if (g_behaviour == 2) return primgrasp::make_parallel_gripper(config);
  return factory<primgrasp::RobotAdapter>(config);
}

std::string take(const char*& p, const char* end) {
  const char* stop =
      static_cast<const char*>(std::memchr(p, '\0', static_cast<std::size_t>(end - p)));
  if (stop == nullptr) stop = end;
  std::string out(p, stop);
  p = stop == end ? end : stop + 1;
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace primgrasp;
  if (size < 6) return 0;
  PluginDescriptor d;
  std::memcpy(&d.abi_version, data, 4);
  d.kind = static_cast<PluginKind>(data[4]);
  d.thread_safe = (data[5] & 1) != 0;
  const bool has_factory = (data[5] & 2) != 0;
  g_behaviour = (data[5] >> 2) & 3;
  const char* p = reinterpret_cast<const char*>(data) + 6;
  const char* end = reinterpret_cast<const char*>(data) + size;
  const std::string name = take(p, end), version = take(p, end), schema = take(p, end);
  const std::string serves = take(p, end);
  d.name = name.c_str();
  d.version = version.c_str();
  d.config_schema = schema.c_str();
  d.serves = serves.c_str();
  if (has_factory) {
    d.make_primitive = &factory<Primitive>;
    d.make_robot_adapter = &robot_factory;
    d.make_intent_scorer = &factory<IntentScorer>;
    d.make_segmenter = &factory<Segmenter>;
    d.make_grasp_strategy = &factory<GraspStrategy>;
  }
  try {
    PluginRegistry registry;
    registry.add_static(parallel_gripper_descriptor());
    registry.add_static(sphere_descriptor());
    registry.add_static(euclidean_segmenter_descriptor());
    registry.add_static(sphere_paper_descriptor());
    registry.add_static(&d);
    if (d.kind == PluginKind::kIntentScorer) {
      (void)make_intent_scorer(registry, name, nlohmann::json());
      return 0;
    }
    const std::string one_sphere = "primitives: [sphere]\nsphere: {band: [0, 1]}\n";
    const std::string yaml = d.kind == PluginKind::kRobotAdapter ? one_sphere + "robot: " + name
                             : d.kind == PluginKind::kSegmenter  ? one_sphere + "segmenter: " + name
                             : d.kind == PluginKind::kGraspStrategy
                                 ? one_sphere + "strategies: {sphere: [" + name + "]}"
                                 : "primitives: [" + name + "]";
    const DeploymentConfig config = load_config_string(yaml, "fuzz.yaml", registry);
    const Detector detector(config, registry);
  } catch (const ConfigError&) {
  } catch (const PluginError&) {
  }
  return 0;
}
