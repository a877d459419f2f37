// Grasp strategies as their own plugin kind, seen through the Detector: the paper's tables by
// default, several strategies per type in the config's order, each grasp and missing group named
// after its strategy (in the detection JSON too), and a config whose strategies would make the
// same group for one type refused.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/output.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"

namespace primgrasp {
namespace {

// A strategy for cylinders with one group, `label`: a grasp from above at the model's point.
class OneGroup final : public GraspStrategy {
 public:
  explicit OneGroup(std::string label) : label_(std::move(label)) {}
  std::vector<std::string> labels(const std::string&) const override { return {label_}; }
  GraspSet generate(const PrimitiveModel& model, const Cluster&,
                    const RobotAdapter& robot) const override {
    GraspRequest r;
    r.label = label_;
    r.g_p = model.vec3("point");
    r.object_width = 0.02;
    return {{robot.make_grasp(r)}, {}};
  }

 private:
  std::string label_;
};

std::unique_ptr<GraspStrategy> make_rim(const nlohmann::json&) {
  return std::make_unique<OneGroup>("rim");
}
std::unique_ptr<GraspStrategy> make_second_top(const nlohmann::json&) {
  return std::make_unique<OneGroup>("top");
}
const PluginDescriptor* rim() {
  static const PluginDescriptor d =
      make_plugin_descriptor("rim", "1.0.0", "{}", "cylinder", &make_rim);
  return &d;
}
const PluginDescriptor* second_top() {
  static const PluginDescriptor d =
      make_plugin_descriptor("second_top", "1.0.0", "{}", "cylinder", &make_second_top);
  return &d;
}

// An upright can, 7 cm across and 12 cm tall, standing on the table (cylinder.h's layout).
PrimitiveModel can() {
  PrimitiveModel m;
  m.type = "cylinder";
  m.set("axis", Eigen::Vector3d(0, 0, 1), ParamType::kDirection);
  m.set("point", Eigen::Vector3d(0.1, 0.0, 0.06), ParamType::kPoint);
  m.set("radius", {0.035}, ParamType::kLength);
  m.set("height", {0.12}, ParamType::kLength);
  m.set("centroid", Eigen::Vector3d(0.1, 0.02, 0.06), ParamType::kPoint);
  m.set("upright", {1}, ParamType::kBoolean);
  m.set("protrusion", {0}, ParamType::kBoolean);
  m.set("protrusion_direction", Eigen::Vector3d::Zero(), ParamType::kDirection);
  return m;
}

class Strategies : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.add_static(rim());
    registry_.add_static(second_top());
  }
  Detector detector(const std::string& yaml) {
    return Detector(load_config_string(yaml, "deploy.yaml", registry_), registry_);
  }
  PluginRegistry registry_;
};

TEST_F(Strategies, ThePapersTableByDefaultNamesEachGrasp) {
  const Detector d = detector("");
  const GraspSet set = d.grasps(can(), Cluster{});
  ASSERT_EQ(set.grasps.size(), 2u);  // Table III, upright and within Omega: side and top
  EXPECT_EQ(set.grasps[0].label, "side");
  EXPECT_EQ(set.grasps[1].label, "top");
  for (const Grasp& g : set.grasps) EXPECT_EQ(g.strategy, "cylinder_paper");
  PrimitiveModel wide = can();
  wide.set("radius", {0.06}, ParamType::kLength);  // 12 cm > Omega 8.5 cm: pinch
  const GraspSet pinch = d.grasps(wide, Cluster{});
  ASSERT_EQ(pinch.grasps.size(), 1u);
  EXPECT_EQ(pinch.grasps[0].label, "pinch");
  ASSERT_EQ(pinch.missing.size(), 2u);
  for (const MissingGrasp& m : pinch.missing) EXPECT_EQ(m.strategy, "cylinder_paper");
  PrimitiveModel ball;
  ball.type = "sphere";
  ball.set("center", Eigen::Vector3d(0, 0, 0.04), ParamType::kPoint);
  ball.set("radius", {0.04}, ParamType::kLength);
  const GraspSet balls = d.grasps(ball, Cluster{});
  ASSERT_EQ(balls.grasps.size(), 2u);
  EXPECT_EQ(balls.grasps[0].strategy, "sphere_paper");
  // A type no strategy serves gets nothing (the detector only calls it for configured types).
  PrimitiveModel cone = ball;
  cone.type = "cone";
  EXPECT_TRUE(d.grasps(cone, Cluster{}).grasps.empty());
}

TEST_F(Strategies, SeveralStrategiesRunInTheConfigsOrder) {
  const GraspSet after =
      detector("strategies:\n  cylinder: [cylinder_paper, rim]\n").grasps(can(), Cluster{});
  ASSERT_EQ(after.grasps.size(), 3u);
  EXPECT_EQ(after.grasps[0].strategy, "cylinder_paper");
  EXPECT_EQ(after.grasps[1].strategy, "cylinder_paper");
  EXPECT_EQ(after.grasps[2].label, "rim");
  EXPECT_EQ(after.grasps[2].strategy, "rim");
  const GraspSet before =
      detector("strategies:\n  cylinder: [rim, cylinder_paper]\n").grasps(can(), Cluster{});
  ASSERT_EQ(before.grasps.size(), 3u);
  EXPECT_EQ(before.grasps[0].label, "rim");
  EXPECT_EQ(before.grasps[1].label, "side");
  // Only the listed strategies run: rim alone replaces Table III for cylinders.
  const GraspSet alone = detector("strategies:\n  cylinder: [rim]\n").grasps(can(), Cluster{});
  ASSERT_EQ(alone.grasps.size(), 1u);
  EXPECT_EQ(alone.grasps[0].label, "rim");
}

TEST_F(Strategies, TwoStrategiesMakingOneGroupAreAConfigError) {
  try {
    (void)detector("strategies:\n  cylinder: [cylinder_paper, second_top]\n");
    FAIL() << "two strategies making `top` for a cylinder were accepted";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "`strategies.cylinder`: grasp strategies `cylinder_paper` and `second_top` both "
                 "make the group 'top' for a cylinder, expected each group from one strategy, at "
                 "deploy.yaml");
  }
}

TEST_F(Strategies, TheDetectionJsonNamesTheStrategies) {
  Detection d;
  DetectedObject o;
  o.id = 0;
  o.primitive = can();
  o.grasps = detector("").grasps(can(), Cluster{}).grasps;
  o.missing_grasps = {{"pinch", MissingGraspReason::kOther, "not needed", "cylinder_paper"}};
  d.objects.push_back(o);
  const nlohmann::json j = detection_to_json(d, false);
  EXPECT_EQ(j["schema_version"], "1.4");
  EXPECT_EQ(j["objects"][0]["grasps"][0]["strategy"], "cylinder_paper");
  EXPECT_EQ(j["objects"][0]["missing_grasps"][0]["strategy"], "cylinder_paper");
  const Detection back = detection_from_json(j, "d.json");
  EXPECT_EQ(back.objects[0].grasps[1].strategy, "cylinder_paper");
  EXPECT_EQ(back.objects[0].missing_grasps[0].strategy, "cylinder_paper");
}

}  // namespace
}  // namespace primgrasp
