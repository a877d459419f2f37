// The superquadric deployment executed in the grasp simulation (docs/execution.md): with
// `primitives: [superquadric]`, rendered ellipsoids get superquadric_axes grasps, and the
// simulated MICO executes the first of each object's grasp order (approach, close, lift, 60 s
// hold).
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "execute.h"

namespace primgrasp::sim {
namespace {

const char* const kOnlySuperquadric =
    "primitives: [superquadric]\nstrategies: {superquadric: [superquadric_axes]}";

// The first grasp of the detected object matched to truth object 0, executed; false when the
// detection has none.
bool execute_first(const Pipeline& pipeline, const std::string& object, int yaw, GraspResult& out) {
  const std::string scene = R"({"seed": 1, "objects": [)" + object +
                            R"(, "position": [0, 0], "yaw_deg": )" + std::to_string(yaw) + "}]}";
  // The plum's density (hosts/sim/masses.yaml), 1000 kg/m^3, for every ellipsoid.
  RenderedScene s = render_scene(scene, "plum_ellipsoid", "", {"plum_ellipsoid"},
                                 load_mass_table(default_mass_table_path()));
  attach_detection(s, pipeline.detector->detect(s.render.cloud, "plum_ellipsoid"));
  for (std::size_t k = 0; k < s.detection.objects.size(); ++k) {
    if (s.target_of[k] != 0) continue;
    const DetectedObject& o = s.detection.objects[k];
    if (o.grasp_order.empty()) return false;
    const Grasp& g = o.grasps[static_cast<std::size_t>(o.grasp_order.front())];
    Simulator sim(s.scene, pipeline.robot->hand_volume(), ExecuteOptions{});
    out = sim.execute(to_world(g, s.world_from_detection), 0);
    return true;
  }
  return false;
}

TEST(SimulatedSuperquadric, FirstGraspsOnEllipsoidsHold) {
  const Pipeline pipeline("", "mico", kOnlySuperquadric);
  const char* const objects[] = {
      R"({"type": "ellipsoid", "radii": [0.025, 0.023, 0.022])",  // the catalogue's plum
      R"({"type": "ellipsoid", "radii": [0.045, 0.03, 0.028])",   // an egg-like 9 x 6 cm
      R"({"type": "ellipsoid", "radii": [0.035, 0.035, 0.05])",   // standing, 10 cm tall
  };
  int made = 0, held = 0;
  for (const char* object : objects) {
    for (int yaw : {0, 60}) {
      GraspResult r;
      const bool found = execute_first(pipeline, object, yaw, r);
      std::printf("%s yaw %d: %s\n", object, yaw,
                  !found      ? "no grasp"
                  : r.success ? "held"
                              : to_string(r.cause));
      made += found ? 1 : 0;
      held += found && r.success ? 1 : 0;
    }
  }
  EXPECT_EQ(made, 6);
  EXPECT_GE(held, 5);  // the target: at least 80 % of the superquadric grasps hold
}

}  // namespace
}  // namespace primgrasp::sim
