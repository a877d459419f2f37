// A deployment config YAML as `config check` takes it: parsed, validated against the core
// schema and the in-tree plugins' schemas (linked statically: the default segmenter too, or no
// config would get past it), then the Detector built -- the plugins' factories and the band
// checks -- without detecting.
#include <cstddef>
#include <cstdint>
#include <string>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/registry.h"
#include "primitives/box/box.h"
#include "primitives/cylinder/cylinder.h"
#include "primitives/sphere/sphere.h"
#include "robots/mico/mico.h"
#include "robots/parallel_gripper/parallel_gripper.h"
#include "segmenters/euclidean/euclidean.h"
#include "strategies/box_paper/box_paper.h"
#include "strategies/cylinder_paper/cylinder_paper.h"
#include "strategies/sphere_paper/sphere_paper.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace primgrasp;
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry;  // kept for the process: the plugins are registered once
    r->add_static(sphere_descriptor());
    r->add_static(cylinder_descriptor());
    r->add_static(box_descriptor());
    r->add_static(sphere_paper_descriptor());
    r->add_static(cylinder_paper_descriptor());
    r->add_static(box_paper_descriptor());
    r->add_static(parallel_gripper_descriptor());
    r->add_static(mico_descriptor());
    r->add_static(euclidean_segmenter_descriptor());
    return r;
  }();
  try {
    const DeploymentConfig config = load_config_string(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", *registry);
    const Detector detector(config, *registry);
  } catch (const ConfigError&) {
  } catch (const PluginError&) {
  }
  return 0;
}
