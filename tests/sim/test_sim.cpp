// The grasp simulation (docs/execution.md): one detected grasp on a can holds for 60 s; the
// failure causes that are cheap to provoke are reached with the right cause; the command.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cli_runner.h"
#include "execute.h"
#include "common/support_clearance.h"
#include "primgrasp/output.h"

namespace primgrasp::sim {
namespace {

// A 330 ml can upright at the table's centre (docs/synth.md), alone.
const char* const kCan =
    R"({"seed": 1, "objects": [{"type": "cylinder", "radius": 0.033, "height": 0.115,
        "position": [0, 0]}]})";

MassTable masses() {
  return load_mass_table(default_mass_table_path());
}

// The can rendered and detected once with the MICO, for every test.
struct Can {
  Pipeline pipeline{"", "mico"};
  RenderedScene scene = render_scene(kCan, "can", "", {"can_330ml"}, masses());
  Can() { attach_detection(scene, pipeline.detector->detect(scene.render.cloud, "can")); }
  const DetectedObject& object() const { return scene.detection.objects.at(0); }
  // The object's grasp labelled `label`, in the world frame.
  Grasp grasp(const std::string& label) const {
    for (const Grasp& g : object().grasps) {
      if (g.label == label) return to_world(g, scene.world_from_detection);
    }
    ADD_FAILURE() << "no grasp " << label;
    return {};
  }
};
const Can& can() {
  static const Can c;
  return c;
}

Grasp moved(Grasp g, const Eigen::Vector3d& by) {
  g.pose.topRightCorner<3, 1>() += by;
  g.pre_grasp.topRightCorner<3, 1>() += by;
  return g;
}

TEST(Simulation, TheFirstDetectedGraspOfACanHoldsItFor60s) {
  const Can& c = can();
  ASSERT_EQ(c.scene.detection.objects.size(), 1u);
  ASSERT_FALSE(c.object().grasp_order.empty());
  const Grasp& first = c.object().grasps[static_cast<std::size_t>(c.object().grasp_order[0])];
  Simulator sim(c.scene.scene, c.pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(to_world(first, c.scene.world_from_detection), 0);
  EXPECT_TRUE(r.success) << to_string(r.cause);
  // Lifted by the 10 cm of the lift; held to the end of the 60 s hold.
  EXPECT_GT(r.lift_height, 0.08);
  EXPECT_GT(r.end_time, 60.0);
  // The same grasp again: the same result, bit for bit (deterministic).
  const GraspResult again = sim.execute(to_world(first, c.scene.world_from_detection), 0);
  EXPECT_EQ(again.lift_height, r.lift_height);
  EXPECT_EQ(again.steps, r.steps);
}

TEST(Simulation, AGraspMoved8cmOffItsObjectHasNothingBetweenItsFingers) {
  const Can& c = can();
  const Grasp top = c.grasp("top");
  // Across the closing direction, horizontally: the fingers close on air beside the can.
  const Eigen::Vector3d closing = (top.g2 - top.g1).normalized();
  const Eigen::Vector3d off = Eigen::Vector3d::UnitZ().cross(closing).normalized() * 0.08;
  Simulator sim(c.scene.scene, c.pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(moved(top, off), 0);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.cause, Cause::kEmptyAtClosing);
  EXPECT_LT(r.lift_height, 0.001);  // still on the table
}

TEST(Simulation, AHandDrivenAlongTheTableIsAnApproachCollision) {
  const Can& c = can();
  Simulator sim(c.scene.scene, c.pipeline.robot->hand_volume(), ExecuteOptions{});
  // The side grasp 5 cm lower: the palm (8 cm high) and the fingers sweep through the table.
  const GraspResult r = sim.execute(moved(c.grasp("side"), {0, 0, -0.05}), 0);
  EXPECT_EQ(r.cause, Cause::kApproachCollision);
  EXPECT_EQ(r.hit, "table");
}

TEST(Simulation, AnObjectTooHeavyForTheGripSlipsDuringTheLift) {
  const Can& c = can();
  SimScene heavy = c.scene.scene;
  heavy.objects.at(0).mass = 20.0;  // 196 N against the MICO's 2 x 25 N x friction 1
  Simulator sim(heavy, c.pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(c.grasp("top"), 0);
  EXPECT_EQ(r.cause, Cause::kSlippedDuringLift);
}

// The can with a 10 cm tall block beside it, `outside` m beyond the inner face of finger 1 of
// the top grasp pre-shaped for the can (2 x 1 cm across, along the closing direction).
SimScene can_and_block(const Grasp& top, const HandVolume& hand, double outside) {
  SimScene two = can().scene.scene;
  const double inner = 0.5 * pre_shape_opening(hand, top.object_width);
  const Eigen::Vector3d closing = (top.g2 - top.g1).normalized();
  SimObject block;
  block.id = 1;
  block.mass = 0.2;
  Part p;
  p.type = Part::Type::kBox;
  p.size = {0.01, 0.01, 0.05};  // 10 cm tall: the fingers reach 4.2 cm below the can's top
  p.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), closing);
  p.position = top.g_p_offset + (inner + outside + 0.01) * closing;
  p.position.z() = 0.05;
  block.parts.push_back(p);
  block.center_of_mass = p.position;
  two.objects.push_back(block);
  return two;
}

TEST(Simulation, AnotherObjectInAFingersPathIsAnApproachCollision) {
  const Can& c = can();
  const Grasp top = c.grasp("top");
  const HandVolume hand = c.pipeline.robot->hand_volume();
  Simulator sim(can_and_block(top, hand, 0.003), hand, ExecuteOptions{});  // under finger 1
  const GraspResult r = sim.execute(top, 0);
  EXPECT_EQ(r.cause, Cause::kApproachCollision);
  EXPECT_EQ(r.hit, "object 1");
}

TEST(Simulation, TheHandPreShapedToTheObjectsWidthPassesANeighbourTheOpenHandHits) {
  const Can& c = can();
  const Grasp top = c.grasp("top");
  ASSERT_NEAR(top.object_width, 0.066, 0.006);  // the can's diameter as detected
  const HandVolume hand = c.pipeline.robot->hand_volume();
  // The block 2 cm beyond the pre-shaped finger's inner face (1 cm beyond the 1 cm thick
  // finger), in the path of the finger open at Omega (inner face at 6.8 cm, outer at 7.8 cm).
  ASSERT_LT(0.5 * pre_shape_opening(hand, top.object_width) + 0.02,
            0.5 * hand_opening(hand) + 0.01);
  Simulator sim(can_and_block(top, hand, 0.02), hand, ExecuteOptions{});
  const GraspResult pre_shaped_grasp = sim.execute(top, 0);
  EXPECT_TRUE(pre_shaped_grasp.success) << to_string(pre_shaped_grasp.cause);
  Grasp unknown_width = top;  // another detector's grasp without a width: opens to Omega
  unknown_width.object_width = std::nan("");
  const GraspResult open = sim.execute(unknown_width, 0);
  EXPECT_EQ(open.cause, Cause::kApproachCollision);
  EXPECT_EQ(open.hit, "object 1");
}

TEST(Simulation, AHoldThatDivergesRunsAgainAtTheShorterStep) {
  const Can& c = can();
  const Pipeline robotiq("", "robotiq_2f85");  // 235 N: a stiff finger servo
  GraspRequest q;                              // top-down on the can, 3 cm deep
  q.g_p = {0, 0, 0.115 - 0.03 + 0.0186};
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  q.object_width = 0.066;
  ExecuteOptions o;
  o.hold_timestep = 0.03;  // far beyond what the servo is stable at
  Simulator sim(c.scene.scene, robotiq.robot->hand_volume(), o);
  const GraspResult r = sim.execute(robotiq.robot->make_grasp(q), 0);
  EXPECT_NE(r.cause, Cause::kSimulationError);
  EXPECT_TRUE(r.success) << to_string(r.cause);
  // The hold that counts ran at the motion's 5 ms: 12000 steps (at 30 ms it would be 2000).
  EXPECT_GT(r.steps, static_cast<int>(o.hold_time / o.timestep));
}

TEST(Simulation, ABoxWiderThanOmegaIsNamedSo) {
  const RenderedScene s = render_scene(
      R"({"seed": 1, "objects": [{"type": "box", "size": [0.20, 0.05, 0.10], "position": [0, 0]}]})",
      "wide box", "", {}, masses());
  const Pipeline pipeline("", "mico");
  GraspRequest q;  // top-down, closing across the 20 cm side (Omega 13.6 cm)
  q.g_p = {0, 0, 0.10};
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  Simulator sim(s.scene, pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(pipeline.robot->make_grasp(q), 0);
  EXPECT_EQ(r.cause, Cause::kWiderThanOmega);
  EXPECT_NEAR(r.object_width, 0.20, 0.002);
}

// A scene of one box-shaped object: half sizes and centre (its centre of mass) in m, base
// frame; mass in kg.
SimScene one_box(const Eigen::Vector3d& half_size, const Eigen::Vector3d& position, double mass,
                 const Eigen::Quaterniond& orientation = Eigen::Quaterniond::Identity()) {
  Part p;
  p.type = Part::Type::kBox;
  p.size = half_size;
  p.position = position;
  p.orientation = orientation;
  SimObject box;
  box.id = 0;
  box.mass = mass;
  box.parts.push_back(p);
  box.center_of_mass = position;
  SimScene scene;
  scene.objects.push_back(box);
  return scene;
}

// A 19 x 4.5 x 3.8 cm box lying flat on the table at a yaw of 136 deg, off the table's centre:
// where it rests face to face on a box-shaped table MuJoCo's box-box collider reports a
// contact 66 cm deep at the first step, and the box is thrown off the table.
TEST(Simulation, ABoxLyingFlatOnTheTableStaysAtRest) {
  const SimScene scene = one_box({0.095, 0.0225, 0.019}, {0.161017294, -0.123579042, 0.019}, 0.11,
                                 Eigen::Quaterniond(0.374606593416, 0, 0, 0.927183854567));
  const Part& p = scene.objects[0].parts[0];
  const Pipeline pipeline("", "mico");
  GraspRequest q;  // top-down, 10 cm beside the box: the fingers close on air
  q.g_p = p.position + Eigen::Vector3d(0, 0.10, 0.08);
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  Simulator sim(scene, pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(pipeline.robot->make_grasp(q), 0);
  EXPECT_EQ(r.cause, Cause::kEmptyAtClosing) << to_string(r.cause);
  EXPECT_NEAR(r.lift_height, 0.0, 0.001);  // still resting on the table
}

// A hand that starts inside an object of many convex pieces (a scan cut into cells, here 216
// small spheres filling the palm at the pre-grasp): each piece is a contact, 864 constraint
// rows against MuJoCo's 600, so the first step overflows. The contacts themselves are complete:
// the grasp is an approach collision with that object, not a simulation error.
TEST(Simulation, AHandStartedInsideAManyPieceObjectIsAnApproachCollision) {
  SimScene scene = one_box({0.02, 0.02, 0.02}, {0.0, 0.35, 0.02}, 0.1);  // the target, aside
  const Pipeline pipeline("", "mico");
  const HandVolume hand = pipeline.robot->hand_volume();
  GraspRequest q;  // top-down at the table's centre
  q.g_p = {0, 0, 0.10};
  q.approach = -Eigen::Vector3d::UnitZ();
  q.closing = Eigen::Vector3d::UnitX();
  const Grasp g = pipeline.robot->make_grasp(q);
  const Eigen::Affine3d world_from_tool(g.pre_grasp);
  constexpr int kCells = 6;  // per axis, inside 80 % of the palm
  const Eigen::Vector3d step = 2 * 0.8 * hand.palm.half_size / kCells;
  SimObject pieces;
  pieces.id = 1;
  pieces.mass = 0.2;
  for (int i = 0; i < kCells * kCells * kCells; ++i) {
    const Eigen::Vector3d cell(i % kCells, (i / kCells) % kCells, i / (kCells * kCells));
    Part p;
    p.type = Part::Type::kSphere;
    p.size.x() = 0.3 * step.minCoeff();
    p.position = world_from_tool * (hand.palm.center - 0.8 * hand.palm.half_size +
                                    (cell.array() + 0.5).matrix().cwiseProduct(step));
    pieces.parts.push_back(p);
  }
  pieces.center_of_mass = world_from_tool * hand.palm.center;
  scene.objects.push_back(pieces);
  Simulator sim(scene, hand, ExecuteOptions{});
  const GraspResult r = sim.execute(g, 0);
  EXPECT_EQ(r.cause, Cause::kApproachCollision) << to_string(r.cause);
  EXPECT_EQ(r.hit, "object 1");
}

// The simulated hand is the adapter's hand volume: for every shipped gripper, a grasp whose
// hand (by the strategies' clearance arithmetic, common/support_clearance.h) ends 3 mm above
// the table sweeps free in MuJoCo, and the same grasp 6 mm lower meets the table. From the
// side, the palm's height across is what reaches lowest; from above, the fingertips.
TEST(Simulation, TheSimulatedHandMeetsTheTableWhereTheClearanceSaysItDoes) {
  // One small block out of the hand's way, as the target.
  const SimScene far = one_box({0.02, 0.02, 0.02}, {0.0, 0.35, 0.02}, 0.1);
  for (const char* robot : {"mico", "franka_hand", "robotiq_2f85"}) {
    const Pipeline pipeline("", robot);
    const HandVolume hand = pipeline.robot->hand_volume();
    Simulator sim(far, hand, ExecuteOptions{});
    for (const Eigen::Vector3d& approach : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1)}) {
      GraspRequest q;
      q.g_p = {0, 0, 0.10};
      q.approach = approach;
      q.closing = Eigen::Vector3d::UnitY();
      const Grasp g = pipeline.robot->make_grasp(q);
      const double low = std::min(plugin_support::hand_bottom(hand, g.pose),
                                  plugin_support::hand_bottom(hand, g.pre_grasp));
      const std::string what = std::string(robot) + (approach.z() < 0 ? " from above" : " side");
      q.g_p.z() += 0.003 - low;
      EXPECT_TRUE(sim.sweep_free(pipeline.robot->make_grasp(q))) << what;
      q.g_p.z() -= 0.006;
      EXPECT_FALSE(sim.sweep_free(pipeline.robot->make_grasp(q))) << what;
    }
  }
}

// A cereal bowl's shell is the lower cap of a sphere whose centre lies above the rim. Fitted as
// that sphere, its Side and Top grasps closed on air above it (empty_at_closing in every view);
// it is a cylinder (Table V), and its pinch at the rim lifts it and holds it for 60 s.
TEST(Simulation, ABowlIsPinchedAtItsRimAndHeld) {
  RenderedScene s = render_scene(
      R"({"seed": 1, "objects": [{"type": "bowl", "radius": 0.075, "height": 0.06,
          "wall": 0.004, "position": [0, 0]}]})",
      "bowl", "", {"cereal_bowl"}, masses());
  const Pipeline pipeline("", "mico");
  attach_detection(s, pipeline.detector->detect(s.render.cloud, "bowl"));
  ASSERT_EQ(s.detection.objects.size(), 1u);
  const DetectedObject& o = s.detection.objects[0];
  ASSERT_TRUE(o.primitive.has_value()) << o.no_primitive_reason;
  EXPECT_EQ(o.primitive->type, "cylinder");
  ASSERT_FALSE(o.grasp_order.empty());
  const Grasp first =
      to_world(o.grasps.at(static_cast<std::size_t>(o.grasp_order[0])), s.world_from_detection);
  EXPECT_EQ(first.kind, GraspKind::kPinch);
  EXPECT_NEAR(first.pose(2, 3), 0.06, 0.01);  // at the rim, 6 cm above the table
  Simulator sim(s.scene, pipeline.robot->hand_volume(), ExecuteOptions{});
  const GraspResult r = sim.execute(first, 0);
  EXPECT_TRUE(r.success) << to_string(r.cause);
  EXPECT_GE(r.lift_height, 0.05);
}

TEST(Simulation, TheMugScanIsCutIntoConvexPieces) {
  const std::string mesh = std::string(PRIMGRASP_SHARED_DATA_DIR) + "/meshes/ycb/mug/textured.obj";
  if (!std::filesystem::exists(mesh)) GTEST_SKIP() << "no shared data: " << mesh;
  const RenderedScene s =
      render_scene(R"({"seed": 1, "objects": [{"type": "mesh", "file": ")" + mesh +
                       R"(", "position": [0, 0], "class": "cylinder"}]})",
                   "mug", "", {"ycb_mug"}, masses());
  const SimObject& o = s.scene.objects.at(0);
  EXPECT_NEAR(o.mass, 0.118, 1e-9);  // YCB 025
  EXPECT_GT(o.parts.size(), 20u);    // not one hull, which would fill the mug
  for (const Part& p : o.parts) EXPECT_EQ(p.type, Part::Type::kMesh);
}

// `primgrasp eval execute` runs primgrasp_sim: a scene, a detection of it moved 8 cm, errors.
TEST(ExecuteCommand, ExecutesADetectionFileAndNamesBadInput) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(PRIMGRASP_BINARY_DIR) / "tests" / "sim_cli";
  fs::create_directories(dir);
  std::ofstream(dir / "can.yaml") << kCan;
  const std::string cli = std::string(PRIMGRASP_BINARY_DIR) + "/bin/primgrasp";
  using cli_support::run_cli;
  // The can's detection with every grasp moved 8 cm horizontally (diagonally, base frame).
  Detection d = can().scene.detection;
  for (DetectedObject& o : d.objects) {
    for (Grasp& g : o.grasps) {
      const Eigen::Vector3d by(0.0566, 0.0566, 0.0);
      g.pose.topRightCorner<3, 1>() += by;
      g.pre_grasp.topRightCorner<3, 1>() += by;
    }
  }
  std::ofstream(dir / "moved.json") << detection_to_json(d, true).dump();
  const auto r = run_cli(cli, dir,
                         "eval execute '" + (dir / "can.yaml").string() +
                             "' --robot mico --detection '" + (dir / "moved.json").string() +
                             "' --output '" + (dir / "out.json").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(cli_support::slurp(dir / "out.json"));
  ASSERT_GE(out.at("executed").get<int>(), 1);
  EXPECT_EQ(out.at("succeeded").get<int>(), 0);
  for (const nlohmann::json& g : out.at("grasps")) EXPECT_NE(g.at("cause"), "none");
  const auto missing = run_cli(cli, dir, "eval execute '" + (dir / "none.yaml").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("none.yaml"), std::string::npos) << missing.err;
  const auto bad_robot =
      run_cli(cli, dir, "eval execute '" + (dir / "can.yaml").string() + "' --robot no_such_hand");
  EXPECT_EQ(bad_robot.code, 4) << bad_robot.err;
}

}  // namespace
}  // namespace primgrasp::sim
