// The strategies beyond the paper executed in the grasp simulation (docs/execution.md): a
// deployment that lists cylinder_handle and cylinder_rim after Table III gets, on rendered
// mugs and cups, `handle` and `rim` grasps that the simulated MICO executes through the same
// path as the paper's (approach, close, lift, 60 s hold).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "execute.h"

namespace primgrasp::sim {
namespace {

const char* const kStrategies =
    "strategies: {cylinder: [cylinder_paper, cylinder_handle, cylinder_rim]}";

// One object alone at the table's centre (docs/synth.md), its catalogue name for its mass.
struct Case {
  std::string name;  // catalogue name (hosts/sim/masses.yaml)
  std::string object;
  std::string label;  // the group executed
};

std::string scene(const std::string& object, int yaw_deg) {
  return R"({"seed": 1, "objects": [)" + object + R"(, "position": [0, 0], "yaw_deg": )" +
         std::to_string(yaw_deg) + "}]}";
}

// The grasp labelled `label` of the detected object matched to truth object 0 (label "paper":
// the first of Table III's grasps in the object's grasp order), executed; false when the
// detection has none.
bool execute_label(const Pipeline& pipeline, const Case& c, int yaw, GraspResult& out) {
  RenderedScene s = render_scene(scene(c.object, yaw), c.name, "", {c.name},
                                 load_mass_table(default_mass_table_path()));
  attach_detection(s, pipeline.detector->detect(s.render.cloud, c.name));
  for (std::size_t k = 0; k < s.detection.objects.size(); ++k) {
    if (s.target_of[k] != 0) continue;
    const DetectedObject& o = s.detection.objects[k];
    for (int i : o.grasp_order) {
      const Grasp& g = o.grasps[static_cast<std::size_t>(i)];
      if (c.label == "paper" ? g.strategy != "cylinder_paper" : g.label != c.label) continue;
      Simulator sim(s.scene, pipeline.robot->hand_volume(), ExecuteOptions{});
      out = sim.execute(to_world(g, s.world_from_detection), 0);
      return true;
    }
  }
  return false;
}

// The catalogue's mugs and cups (hosts/cli/eval/catalogue.yaml), their features toward the
// sensor's side at yaws 0 and 60 deg (the handle at azimuth yaw; a handle at azimuth 90 deg
// faces the sensor).
const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"mug_closed",
       R"({"type": "cylinder", "radius": 0.04, "height": 0.095, "handle": {"reach": 0.03, "tube": 0.006})",
       "handle"},
      {"mug_open",
       R"({"type": "cylinder", "radius": 0.04, "height": 0.095, "open_top": true, "wall": 0.004, "handle": {"reach": 0.03, "tube": 0.006})",
       "handle"},
      {"mug_open",
       R"({"type": "cylinder", "radius": 0.04, "height": 0.095, "open_top": true, "wall": 0.004, "handle": {"reach": 0.03, "tube": 0.006})",
       "rim"},
      {"drinking_glass",
       R"({"type": "cylinder", "radius": 0.0375, "height": 0.10, "open_top": true, "wall": 0.003)",
       "rim"},
  };
  return c;
}

TEST(SimulatedStrategies, HandleAndRimGraspsOfMugsAndCupsHold) {
  const Pipeline pipeline("", "mico", kStrategies);
  int made = 0, held = 0;
  for (const Case& c : cases()) {
    for (int yaw : {0, 60}) {
      GraspResult r;
      const bool found = execute_label(pipeline, c, yaw, r);
      std::printf("%s yaw %d %s: %s\n", c.name.c_str(), yaw, c.label.c_str(),
                  !found      ? "no grasp"
                  : r.success ? "held"
                              : to_string(r.cause));
      made += found ? 1 : 0;
      held += found && r.success ? 1 : 0;
    }
  }
  EXPECT_EQ(made, 8);
  EXPECT_GE(held, 7);
}

// The measurement behind docs/primitives.md's figures, not part of the suite (about 4 min):
// --gtest_also_run_disabled_tests --gtest_filter='*Sweep*'. The catalogue's mugs and cups at
// yaws the test above does not use, with the three grippers of the execution benchmark; per
// view the handle and rim grasps and, for comparison, the first grasp of Table III's order.
TEST(SimulatedStrategies, DISABLED_SweepOfViewsAndGrippers) {
  std::vector<Case> objects = {
      cases()[0],
      cases()[1],
      cases()[3],
      {"travel_mug_handle",
       R"({"type": "cylinder", "radius": 0.0425, "height": 0.16, "handle": {"reach": 0.035, "tube": 0.007})",
       "handle"},
      {"tall_glass",
       R"({"type": "cylinder", "radius": 0.0325, "height": 0.15, "open_top": true, "wall": 0.003)",
       "rim"},
      {"paper_cup",
       R"({"type": "cylinder", "radius": 0.0425, "height": 0.11, "open_top": true, "wall": 0.001)",
       "rim"}};
  const std::string scan = PRIMGRASP_SHARED_DATA_DIR "/meshes/ycb/mug/textured.obj";
  if (std::ifstream(scan).good()) {  // the YCB mug's scan (shared data, not in the repository)
    objects.push_back(
        {"mug", R"({"type": "mesh", "file": ")" + scan + R"(", "class": "cylinder")", "handle"});
  }
  for (const char* robot : {"mico", "franka_hand", "robotiq_2f85"}) {
    const Pipeline pipeline("", robot, kStrategies);
    for (const Case& c : objects) {
      for (const std::string label : {"handle", "rim", "paper"}) {
        for (int yaw : {-135, -90, -45, 30, 45, 90, 135, 180}) {
          Case one = c;
          one.label = label;
          GraspResult r;
          const bool found = execute_label(pipeline, one, yaw, r);
          std::printf("SWEEP %s %s %s %d %s\n", robot, c.name.c_str(), label.c_str(), yaw,
                      !found      ? "no_grasp"
                      : r.success ? "held"
                                  : to_string(r.cause));
        }
      }
    }
  }
}

}  // namespace
}  // namespace primgrasp::sim
