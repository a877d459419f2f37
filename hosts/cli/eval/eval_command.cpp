#include "eval_command.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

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

// A subcommand whose arguments all go to primgrasp_sim (its --help too).
CLI::App* forwarded(CLI::App* eval, const char* name, const char* what) {
  CLI::App* cmd = eval->add_subcommand(name, what);
  cmd->set_help_flag();
  cmd->allow_extras();
  cmd->prefix_command();
  cmd->fallthrough(false);  // its options are primgrasp_sim's, not the top level's
  return cmd;
}

// Replaces this process by primgrasp_sim beside it; returns only when that fails.
int run_simulator(const char* command, const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path sim = self.parent_path() / "primgrasp_sim";
  if (ec || !std::filesystem::exists(sim)) {
    std::cerr << "primgrasp: error: the simulation executable " << sim.string()
              << " is missing (it is built with MuJoCo, libmujoco-dev)\n";
    return 1;
  }
  std::vector<std::string> words{sim.string(), command};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  std::cout.flush();
  execv(sim.c_str(), argv.data());
  std::cerr << "primgrasp: error: cannot run " << sim.string() << ": " << std::strerror(errno)
            << "\n";
  return 1;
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
  execute_ = forwarded(eval_, "execute",
                       "execute a scene's grasps in the MuJoCo simulation (docs/execution.md)");
  execution_ =
      forwarded(eval_, "execution",
                "the execution benchmark: writes results-execution.md (docs/execution.md)");
}

bool EvalCommand::selected() const {
  return eval_ != nullptr && eval_->parsed();
}

int EvalCommand::run() {
  if (classify_->parsed()) return run_eval_catalogue(args_, true, false);
  if (grasps_->parsed()) return run_eval_catalogue(args_, false, true);
  if (scenes_->parsed()) return run_eval_scenes(args_);
  if (execute_->parsed()) return run_simulator("execute", execute_->remaining());
  if (execution_->parsed()) return run_simulator("report", execution_->remaining());
  args_.command_line = "primgrasp eval report";
  return run_eval_report(args_);
}

}  // namespace primgrasp::eval
