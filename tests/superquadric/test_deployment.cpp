// A deployment whose only primitive is the superquadric, through the Detector on the demo scene
// (hosts/cli/demo/scene.yaml, rendered by the virtual sensor): every object gets a superquadric
// and grasps the gripper can close on; its strategy must be listed, as no type default exists.
#include <string>

#include <gtest/gtest.h>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/synth.h"

namespace primgrasp {
namespace {

constexpr const char* kOnlySuperquadric =
    "primitives: [superquadric]\n"
    "strategies:\n"
    "  superquadric: [superquadric_axes]\n";

TEST(SuperquadricDeployment, EveryDemoObjectGetsASuperquadricAndGraspsThatFit) {
  PluginRegistry registry;
  const Detector detector(load_config_string(kOnlySuperquadric, "deploy.yaml", registry), registry);
  const SynthResult scene =
      render_scene_file(std::string(PRIMGRASP_SOURCE_DIR) + "/hosts/cli/demo/scene.yaml");
  const Detection d = detector.detect(scene.cloud);
  ASSERT_EQ(d.objects.size(), scene.ground_truth.at("objects").size());
  const double omega = 0.085;  // the parallel gripper's default max_opening
  for (const DetectedObject& o : d.objects) {
    ASSERT_TRUE(o.primitive.has_value()) << "object " << o.id << ": " << o.no_primitive_reason;
    EXPECT_EQ(o.primitive->type, "superquadric");
    EXPECT_FALSE(o.grasps.empty()) << "object " << o.id;
    for (const Grasp& g : o.grasps) {
      EXPECT_EQ(g.strategy, "superquadric_axes");
      EXPECT_TRUE(g.fits_gripper) << "object " << o.id << " " << g.label;
      EXPECT_LE(g.object_width, omega) << "object " << o.id << " " << g.label;
    }
  }
}

TEST(SuperquadricDeployment, ItsStrategyMustBeListed) {
  PluginRegistry registry;
  EXPECT_THROW(
      (void)Detector(load_config_string("primitives: [superquadric]\n", "deploy.yaml", registry),
                     registry),
      ConfigError);
}

}  // namespace
}  // namespace primgrasp
