// Robot adapters: mico and the shipped gripper files load through the config and the registry,
// give valid poses, and switching the robot is a config change only.
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cylinder.h"
#include "cylinder_paper.h"
#include "mico.h"
#include "parallel_gripper.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/synth.h"
#include "synthetic_clusters.h"

namespace primgrasp {
namespace {

const std::string kGripperDir =
    std::string(PRIMGRASP_SOURCE_DIR) + "/plugins/robots/parallel_gripper/grippers/";

// Omega as the robot's own source says: mico's defaults, or the shipped gripper file.
double documented_omega(const std::string& robot) {
  if (robot == "mico") return mico_defaults()["max_opening"].get<double>();
  return YAML::LoadFile(kGripperDir + robot + ".yaml")["max_opening"].as<double>();
}

// A gripper file's settings as the parallel_gripper factory takes them (without the registry).
nlohmann::json file_settings(const std::string& gripper) {
  const YAML::Node f = YAML::LoadFile(kGripperDir + gripper + ".yaml");
  nlohmann::json c = nlohmann::json::object();
  for (auto it = f.begin(); it != f.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (key == "plugin") continue;
    if (it->second.IsMap()) {
      for (auto t = it->second.begin(); t != it->second.end(); ++t) {
        c[key][t->first.as<std::string>()] = t->second.as<std::string>();
      }
    } else {
      c[key] = it->second.as<double>();
    }
  }
  return c;
}

// How far the robot's pose lies past g_p along the approach: grasp_depth - the tips' reach.
double depth_shift(const std::string& robot) {
  const nlohmann::json c =
      parallel_gripper_defaults(robot == "mico" ? mico_defaults() : file_settings(robot));
  return c["grasp_depth"].get<double>() -
         (c["finger_base_offset"].get<double>() + c["finger_length"].get<double>());
}

std::string error_text(const std::string& yaml, PluginRegistry& registry) {
  try {
    load_config_string(yaml, "deploy.yaml", registry);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::set<GraspKind> kinds(const std::vector<Grasp>& grasps) {
  std::set<GraspKind> out;
  for (const Grasp& g : grasps) out.insert(g.kind);
  return out;
}

class Robots : public ::testing::TestWithParam<std::string> {};

// Loaded by name through load_config + the registry, as the detector does.
TEST_P(Robots, LoadsByNameAndGivesValidPoses) {
  PluginRegistry registry;
  const DeploymentConfig c =
      load_config_string("robot: " + GetParam() + "\n", "deploy.yaml", registry);
  ASSERT_TRUE(c.plugin_configs.count(c.robot)) << c.robot;
  const auto robot = registry.create_robot_adapter(c.robot, c.plugin_configs.at(c.robot));
  ASSERT_TRUE(robot);
  const double omega = documented_omega(GetParam());
  EXPECT_DOUBLE_EQ(robot->max_opening(), omega);
  if (GetParam() == "mico") {
    EXPECT_EQ(robot->name(), "mico");
    EXPECT_TRUE(c.gripper_file.empty());
  } else {
    EXPECT_EQ(c.robot, "parallel_gripper");
    EXPECT_EQ(std::filesystem::path(c.gripper_file).filename(), GetParam() + ".yaml");
  }

  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    GraspRequest r;
    r.g_p = {n(rng) * 0.3, n(rng) * 0.3, n(rng) * 0.1};
    r.approach = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    r.closing = r.approach.unitOrthogonal();
    r.object_width = 0.03;
    const Grasp g = robot->make_grasp(r);
    const Eigen::Matrix3d R = g.pose.topLeftCorner<3, 3>();
    // Double-precision products of unit vectors: 1e-12 is far above rounding (~1e-15).
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_NEAR((g.g2 - g.g1).norm(), omega, 1e-12);
    const Eigen::Vector3d origin = r.g_p + depth_shift(GetParam()) * r.approach;
    EXPECT_LT((g.pose.topRightCorner<3, 1>() - origin).norm(), 1e-12);
    EXPECT_LT((g.g_p_offset - (origin + robot->finger_offset() * r.approach)).norm(), 1e-12);
    // Every shipped hand approaches along tool +z (Kinova end effector, Franka TCP, Robotiq
    // base link; docs/robots.md).
    EXPECT_LT((R.col(2) - r.approach).norm(), 1e-12);
    EXPECT_TRUE(g.fits_gripper);
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, Robots, ::testing::Values("mico", "franka_hand", "robotiq_2f85"));

// The hand volume from the adapter's numbers (docs/robots.md, "Hand volume"): the Franka hand's
// fingertips 0.0095 m past the TCP (finger joints 0.0584 m, TCP 0.1034 m, fingers 0.0545 m),
// the inner faces Omega apart through g1 and g2, the palm behind the fingers' base.
TEST(RobotsHand, FrankaHandVolumeFollowsItsFile) {
  const auto robot = make_parallel_gripper(file_settings("franka_hand"));
  const HandVolume h = robot->hand_volume();
  // Double arithmetic on O(0.1) lengths: 1e-12 is far above rounding.
  EXPECT_LT((h.approach - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((h.closing - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  const HandBox& f1 = h.fingers[1];
  EXPECT_NEAR(f1.center.z() + f1.half_size.z(), -0.045 + 0.0545, 1e-12);  // the tip
  EXPECT_NEAR(f1.center.y() - f1.half_size.y(), 0.04, 1e-12);             // inner face: Omega / 2
  EXPECT_NEAR(h.fingers[0].center.y() + h.fingers[0].half_size.y(), -0.04, 1e-12);
  EXPECT_NEAR(2 * f1.half_size.y(), 0.0152, 1e-12);
  EXPECT_NEAR(h.palm.center.z() + h.palm.half_size.z(), -0.045, 1e-12);  // the fingers' base
  EXPECT_NEAR(2 * h.palm.half_size.z(), 0.0584, 1e-12);
  EXPECT_NEAR(2 * h.palm.half_size.y(), 0.18, 1e-12);
  EXPECT_NEAR(h.finger_travel, 0.04, 1e-12);
  EXPECT_EQ(h.closing_force, 70.0);
}

TEST(RobotsHand, MicoClosesAlongItsXWithTheFingertips42mmPastTheEndEffector) {
  const HandVolume h = make_mico(nlohmann::json::object())->hand_volume();
  EXPECT_LT((h.closing - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_NEAR(h.fingers[1].center.z() + h.fingers[1].half_size.z(), -0.045 + 0.087, 1e-12);
  EXPECT_NEAR(h.fingers[1].center.x() - h.fingers[1].half_size.x(), 0.068, 1e-12);
}

TEST(RobotsConfig, MicoClosesAlongKinovaX) {
  // kinova-ros m1n6s200: the fingers sit at +/-y of link_6, which is x of the end effector.
  const auto mico = make_mico(nlohmann::json::object());
  GraspRequest r;
  r.approach = -Eigen::Vector3d::UnitZ();
  r.closing = Eigen::Vector3d::UnitX();
  const Eigen::Matrix3d R = mico->make_grasp(r).pose.topLeftCorner<3, 3>();
  EXPECT_LT((R.col(0) - r.closing).norm(), 1e-12);
  EXPECT_LT((R.col(2) - r.approach).norm(), 1e-12);
}

TEST(RobotsConfig, UserSubtreeOverridesSingleKeysOfAGripperFile) {
  PluginRegistry registry;
  const DeploymentConfig c = load_config_string(
      "robot: franka_hand\nfranka_hand:\n  max_opening: 0.07\n  tool_frame: {closing_axis: "
      "\"-y\"}\n",
      "deploy.yaml", registry);
  const nlohmann::json& pg = c.plugin_configs.at("parallel_gripper");
  const YAML::Node file = YAML::LoadFile(kGripperDir + "franka_hand.yaml");
  EXPECT_DOUBLE_EQ(pg["max_opening"].get<double>(), 0.07);
  EXPECT_DOUBLE_EQ(pg["finger_width"].get<double>(), file["finger_width"].as<double>());
  EXPECT_EQ(pg["tool_frame"]["closing_axis"], "-y");
  EXPECT_EQ(pg["tool_frame"]["approach_axis"],
            file["tool_frame"]["approach_axis"].as<std::string>());
}

TEST(RobotsConfig, ErrorsNameTheKeyAndWhere) {
  PluginRegistry registry;
  EXPECT_EQ(error_text("robot: franka_hand\nfranka_hand:\n  max_openin: 0.07\n", registry)
                .find("`franka_hand.max_openin`: unknown key"),
            0u);
  EXPECT_NE(error_text("robot: franka_hand\nfranka_hand:\n  max_openin: 0.07\n", registry)
                .find("deploy.yaml:3"),
            std::string::npos);
  EXPECT_NE(error_text("robot: franka_hand\nfranka_hand:\n  max_opening: -1\n", registry)
                .find("`franka_hand.max_opening`"),
            std::string::npos);
  // Neither a plugin nor a gripper file: a PluginError that says where it looked.
  EXPECT_THROW(load_config_string("robot: no_such_hand\n", "deploy.yaml", registry), PluginError);
  EXPECT_NE(error_text("robot: no_such_hand\n", registry).find("gripper file no_such_hand.yaml"),
            std::string::npos);
  // `parallel_gripper:` is not a configured plugin's key when the robot is a gripper file.
  EXPECT_NE(error_text("robot: franka_hand\nparallel_gripper: {max_opening: 0.1}\n", registry)
                .find("`parallel_gripper`: unknown key"),
            std::string::npos);
  EXPECT_THROW(make_mico({{"min_opening", 0.5}}), ConfigError);
}

// A 10 cm can: r = 0.05 m lies between Omega/2 of the Franka Hand (0.04) and the MICO (0.068).
constexpr double kCanRadius = 0.05;
constexpr double kCanHeight = 0.12;

TEST(RobotSwitch, StrategyLevelWithTheCylinderPlugin) {
  ASSERT_LT(documented_omega("franka_hand") / 2, kCanRadius);
  ASSERT_GT(documented_omega("mico") / 2, kCanRadius);
  const Cluster can = testing::sample_cylinder({0, 0, kCanHeight / 2}, Eigen::Vector3d::UnitZ(),
                                               kCanRadius, kCanHeight);
  const CylinderOptions options = cylinder_options(cylinder_defaults());
  const FitResult fit = fit_cylinder(can, options, 1);
  const CylinderGraspOptions grasping;  // cylinder_paper's defaults
  ASSERT_TRUE(fit.status.ok()) << fit.status.message;
  const auto mico = make_mico(nlohmann::json::object());
  const auto franka = make_parallel_gripper(file_settings("franka_hand"));
  EXPECT_EQ(kinds(cylinder_grasps(fit.model, grasping, *mico).grasps),
            (std::set<GraspKind>{GraspKind::kSide, GraspKind::kTop}));
  EXPECT_EQ(kinds(cylinder_grasps(fit.model, grasping, *franka).grasps),
            std::set<GraspKind>{GraspKind::kPinch});
}

const char* kCanScene = R"(
seed: 3
objects:
  - {type: cylinder, radius: 0.05, height: 0.12, position: [0.0, 0.0]}
)";

// The same scene, only `robot:` changed.
TEST(RobotSwitch, EndToEndSameSceneDifferentRobot) {
  const SynthResult scene = render_scene_string(kCanScene, "can.yaml");
  std::map<std::string, std::set<GraspKind>> got;
  for (const std::string robot : {"mico", "franka_hand"}) {
    PluginRegistry registry;
    const DeploymentConfig c =
        load_config_string("robot: " + robot + "\n", "deploy.yaml", registry);
    const Detector detector(c, registry);
    const Detection d = detector.detect(scene.cloud);
    ASSERT_EQ(d.objects.size(), 1u) << robot;
    const DetectedObject& o = d.objects[0];
    ASSERT_TRUE(o.primitive.has_value()) << robot << ": " << o.no_primitive_reason;
    EXPECT_EQ(o.primitive->type, "cylinder") << robot << ": delta " << o.delta;
    got[robot] = kinds(o.grasps);
  }
  EXPECT_EQ(got["mico"], (std::set<GraspKind>{GraspKind::kSide, GraspKind::kTop}));
  EXPECT_EQ(got["franka_hand"], std::set<GraspKind>{GraspKind::kPinch});
}

}  // namespace
}  // namespace primgrasp
