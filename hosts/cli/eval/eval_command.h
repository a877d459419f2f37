// `primgrasp eval classify|grasps|scenes|report|execute|execution` (docs/eval.md,
// docs/execution.md): registration with the CLI. `execute` and `execution` run the simulation's
// own executable, primgrasp_sim, from beside this one, so that `primgrasp` never loads MuJoCo.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace primgrasp::eval {

struct EvalArgs {
  std::string catalogue;  // empty: the installed catalogue
  std::string data_dir;   // empty: default_data_dir() (eval.h)
  std::string config;     // deployment YAML; empty: defaults
  std::string output;     // directory for JSON/CSV/SVG (report: where results.md goes)
  std::string expect;     // scenes: box | cylinder, overrides the mOSD subset
  std::vector<std::string> objects;
  std::vector<std::string> files;
  std::string command_line;
  int runs = 10;
  int threads = 2;
};

int run_eval_catalogue(const EvalArgs& args, bool classify_table, bool grasp_table);
int run_eval_scenes(const EvalArgs& args);
int run_eval_report(const EvalArgs& args);

// Adds the `eval` subcommand to `app`; after parsing, `selected()` says whether it was given
// and `run()` executes it (throws the exceptions of primgrasp/error.h).
class EvalCommand {
 public:
  explicit EvalCommand(CLI::App& app);
  bool selected() const;
  int run();

 private:
  EvalArgs args_;
  CLI::App* eval_ = nullptr;
  CLI::App* classify_ = nullptr;
  CLI::App* grasps_ = nullptr;
  CLI::App* scenes_ = nullptr;
  CLI::App* report_ = nullptr;
  CLI::App* execute_ = nullptr;    // -> primgrasp_sim execute
  CLI::App* execution_ = nullptr;  // -> primgrasp_sim report
};

}  // namespace primgrasp::eval
