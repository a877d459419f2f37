// The conformance kit on the ellipsoid plugin and its grasp strategy, found by name on
// PRIMGRASP_PLUGIN_PATH.
#include <memory>

#include <gtest/gtest.h>

#include "primgrasp/testing/conformance.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Semi-axes of a few cm, seen from the paper's sensor position; grasp points are surface
  // points along +Z and +Y from the centre, both on the visible side (5 mm: noise and fit).
  const auto cases = primgrasp::testing::cases_from_json(nlohmann::json::parse(R"({
    "plugins": [{
      "name": "ellipsoid", "kind": "primitive", "strategies": ["ellipsoid_grasps"],
      "samples": [
        {"shape": "ellipsoid", "center": [0, 0, 0.03], "semi_axes": [0.05, 0.04, 0.03]},
        {"shape": "ellipsoid", "center": [0.1, 0, 0.035], "semi_axes": [0.06, 0.035, 0.035],
         "yaw_deg": 30, "seed": 4},
        {"shape": "sphere", "center": [0, 0.05, 0.04], "radius": 0.04}],
      "tolerances": {"grasp_distance": 0.005}
    }, {
      "name": "ellipsoid_grasps", "kind": "grasp_strategy", "primitive": "ellipsoid",
      "samples": [
        {"shape": "ellipsoid", "center": [0, 0, 0.03], "semi_axes": [0.05, 0.04, 0.03]}],
      "tolerances": {"grasp_distance": 0.005}
    }]})"));
  primgrasp::testing::register_conformance_tests(std::make_shared<primgrasp::PluginRegistry>(),
                                                 cases);
  return RUN_ALL_TESTS();
}
