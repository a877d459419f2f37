#include "eval_command.h"

#include <CLI/CLI.hpp>

namespace primgrasp::eval {
namespace {

void common(CLI::App* cmd, EvalArgs& a, const std::string& writes) {
  cmd->add_option("--config", a.config, "deployment YAML (default: built-in defaults)");
  cmd->add_option("--output", a.output, "directory for " + writes);
}
void catalogue_options(CLI::App* cmd, EvalArgs& a) {
  cmd->add_option("--catalogue", a.catalogue,
                  "catalogue YAML (default: share/primgrasp/eval/catalogue.yaml of the install)");
  cmd->add_option(
      "--data", a.data_dir,
      "data directory the mesh paths are relative to (default: $PRIMGRASP_DATA_DIR, else "
      "share/primgrasp/data of the install)");
  cmd->add_option("--runs", a.runs,
                  "noisy runs per object pose and yaw (seed = 1 + run * yaws + yaw index)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--threads", a.threads, "worker threads, one detector each")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--objects", a.objects, "only these catalogue names (comma separated)")
      ->delimiter(',');
}

}  // namespace

EvalCommand::EvalCommand(CLI::App& app) {
  eval_ = app.add_subcommand("eval", "benchmarks: classify, grasps, scenes, report (docs/eval.md)");
  eval_->require_subcommand(1);
  classify_ =
      eval_->add_subcommand("classify", "primitive classification on the catalogue (Table V)");
  common(classify_, args_, "classify.json, classify.csv and confusion.svg");
  catalogue_options(classify_, args_);
  grasps_ = eval_->add_subcommand("grasps", "grasp pose error against the ideal grasps (Table VI)");
  common(grasps_, args_, "grasps.json and grasps.csv");
  catalogue_options(grasps_, args_);
  scenes_ = eval_->add_subcommand(
      "scenes", "support plane, segmentation and classes on labelled mOSD clouds");
  common(scenes_, args_, "scenes.json and scenes.csv");
  scenes_->add_option("files", args_.files, "mOSD-format PCD files (fields label x y z rgba)")
      ->required();
  scenes_
      ->add_option("--expect", args_.expect,
                   "expected primitive of every object (default: from the file number)")
      ->check(CLI::IsMember({"box", "cylinder", "sphere"}));
  report_ =
      eval_->add_subcommand("report", "run everything and write results.md (default: into docs/)");
  common(report_, args_, "results.md and results/ (default: docs)");
  catalogue_options(report_, args_);
  report_->add_option("--scenes", args_.files, "mOSD files (default: DATA/scenes/mosd/*.pcd)");
}

bool EvalCommand::selected() const {
  return eval_ != nullptr && eval_->parsed();
}

int EvalCommand::run() {
  if (classify_->parsed()) return run_eval_catalogue(args_, true, false);
  if (grasps_->parsed()) return run_eval_catalogue(args_, false, true);
  if (scenes_->parsed()) return run_eval_scenes(args_);
  args_.command_line = "primgrasp eval report";
  return run_eval_report(args_);
}

}  // namespace primgrasp::eval
