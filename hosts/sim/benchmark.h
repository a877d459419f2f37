// The execution benchmark (docs/execution.md, "Benchmark"): single catalogue objects with every
// gripper, seeded multi-object scenes, the naive baseline and the ideal grasps. Internal to
// primgrasp_sim: benchmark.cpp runs it, benchmark_report.cpp writes results-execution.md.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "eval.h"
#include "sim.h"

namespace primgrasp::sim {

// One executed grasp of the benchmark, or one object that got none (`executed` false; its
// cause then "not_detected" or "no_grasp").
struct Row {
  std::string set;       // single | multi | multi_dev
  std::string gripper;   // mico | franka_hand | robotiq_2f85
  std::string object;    // catalogue name
  std::string expected;  // the catalogue's primitive (sphere, cylinder, box, other)
  std::string pose;
  double yaw_deg = 0;
  int scene = -1;      // multi: the scene's seed
  std::string method;  // detected | ideal | naive | with_check | without_check | margin_<mm>
  std::string kind, label, primitive;
  int rank = -1;
  bool fits_gripper = true, collision_free = true, view_fits = true;
  bool executed = true;
  std::string cause;  // to_string(Cause), not_detected or no_grasp
  GraspResult result;
};
nlohmann::json to_json(const Row& r);

// A before/after picture of one executed grasp.
struct Picture {
  std::string file, title;
  Snapshot before, after;
  Eigen::Vector3d focus = Eigen::Vector3d::Zero();  // world point the view is centred on
  int target = -1;
  double zoom = 3;  // the camera stands 0.45 m * 3 / zoom from the focus
};

struct BenchmarkRun {
  std::vector<Row> rows;
  std::vector<Picture> pictures;
  std::vector<std::string> skipped;  // catalogue entries that could not be built
  std::vector<std::pair<std::string, std::string>> approximations;  // object -> how
  std::vector<std::pair<std::string, std::string>> masses;          // object -> "kg (source)"
  double chosen_margin = 0;  // collision.margin of the default config
  std::vector<double> dev_margins;
  double wall_s = 0, single_s = 0, multi_s = 0;
};

BenchmarkRun run_execution_benchmark(const BenchmarkArgs& args);
// Writes OUTPUT/results-execution.md, OUTPUT/results/execution.json and the SVGs.
void write_execution_report(const BenchmarkRun& run, const BenchmarkArgs& args);

}  // namespace primgrasp::sim
