// primgrasp -- the command-line host.
//
// Exit codes (docs/cli.md): 0 success, 1 an output that cannot be written or anything else,
// 2 usage or config error, 3 unreadable or invalid input, 4 plugin error.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "view_command.h"
#include "intent/intent_command.h"
#include "eval/eval_command.h"
#include "heap/heap.h"
#include "primgrasp/error.h"
#include "primgrasp/log.h"
#include "primgrasp/provenance.h"

namespace {

// "primgrasp detect --help": the help of the deepest subcommand the failed parse got to.
std::string help_command(const CLI::App& app) {
  std::string command = "primgrasp";
  const CLI::App* current = &app;
  while (!current->get_subcommands().empty()) {
    current = current->get_subcommands().front();
    command += " " + current->get_name();
  }
  return command + " --help";
}

// Every library message at or above `threshold` as one stderr line "primgrasp: [info] ...".
void install_log_handler(primgrasp::LogLevel threshold) {
  primgrasp::set_log_handler(
      [](primgrasp::LogLevel level, const std::string& message) {
        std::cerr << "primgrasp: [" << primgrasp::to_string(level) << "] " << message << "\n";
      },
      threshold);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace primgrasp::cli;
  CLI::App app{"primgrasp: grasp detection on geometric primitives from one 2.5D point cloud"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(primgrasp::library_version()));
  // Logging (primgrasp/log.h) goes to stderr: warnings and errors by default, -v adds the
  // detector's info lines, -q keeps errors only. Accepted before or after the subcommand.
  app.fallthrough();
  bool verbose = false, quiet = false;
  CLI::Option* verbose_flag = app.add_flag(
      "-v,--verbose", verbose,
      "log to stderr: per detection the plane, cluster and object counts, each object's "
      "selection decision and the stage timings");
  app.add_flag("-q,--quiet", quiet, "log errors only (the intent subcommand's own --quiet wins)")
      ->excludes(verbose_flag);

  DetectArgs detect;
  CLI::App* detect_cmd =
      app.add_subcommand("detect", "detect objects, primitives and grasps in a cloud");
  detect_cmd->add_option("input", detect.inputs,
                         "PCD or PLY files, directories of them, a pipe, or - for standard input");
  detect_cmd->add_option("--list", detect.list,
                         "a file naming one input per line (- for standard input)");
  detect_cmd->add_option("--config", detect.config, "deployment YAML (default: built-in defaults)");
  detect_cmd->add_option("--output", detect.output,
                         "write the JSON here (default: stdout); with several inputs the "
                         "directory for one INPUT_STEM.json each");
  detect_cmd->parse_complete_callback([&detect] {
    if (detect.inputs.empty() && detect.list.empty()) {
      throw CLI::RequiredError("input (or --list)");
    }
  });
  detect_cmd->add_flag("--indices", detect.indices,
                       "include each object's indices into the input cloud");
  detect_cmd->add_flag("--embed-config", detect.embed_config,
                       "write the effective config whole (config.effective), not only its digest");

  PluginsArgs plugins;
  CLI::App* plugins_cmd = app.add_subcommand("plugins", "list the plugins on the search path");
  plugins_cmd->add_option("--config", plugins.config,
                          "deployment YAML whose plugin_paths to search too");

  SynthArgs synth;
  CLI::App* synth_cmd = app.add_subcommand("synth", "render a scene with the virtual sensor");
  synth_cmd->add_option("scene", synth.scene, "scene YAML (schemas/scene.schema.json)")->required();
  synth_cmd->add_option("--output", synth.output, "organized PCD to write")->required();
  synth_cmd->add_option("--truth", synth.truth,
                        "ground-truth JSON (default: OUTPUT with .truth.json)");

  CLI::App* config_cmd = app.add_subcommand("config", "check or print a deployment config");
  config_cmd->require_subcommand(1);
  std::string config_file;
  CLI::App* check_cmd = config_cmd->add_subcommand("check", "validate a deployment YAML");
  check_cmd->add_option("file", config_file, "deployment YAML")->required();
  CLI::App* default_cmd =
      config_cmd->add_subcommand("default", "print the commented default config");

  std::string summary_file;
  CLI::App* summary_cmd =
      app.add_subcommand("summary", "print a short summary of a detection JSON");
  summary_cmd->add_option("detection", summary_file, "detection JSON")->required();

  ViewArgs view;
  CLI::App* view_cmd =
      app.add_subcommand("view", "write a detection as an interactive 3-D HTML page");
  view_cmd->add_option("detection", view.detection, "detection JSON")->required();
  view_cmd->add_option("cloud", view.cloud,
                       "the PCD or PLY file the detection was made from (optional)");
  view_cmd->add_option("--output", view.output, "the HTML page to write")->required();
  view_cmd
      ->add_option("--max-points", view.max_points,
                   "draw at most this many cloud points (decimated beyond)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{50000000}))
      ->default_val(view.max_points);

  IntentCommand intent(app);               // `intent` and `intent simulate` (hosts/cli/intent)
  primgrasp::eval::EvalCommand eval(app);  // `eval classify|grasps|scenes|report` (hosts/cli/eval)

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "primgrasp: " << e.what() << " (see " << help_command(app) << ")\n";
    return kExitUsage;
  }

  install_log_handler(verbose ? primgrasp::LogLevel::kInfo
                      : quiet ? primgrasp::LogLevel::kError
                              : primgrasp::LogLevel::kWarning);
  set_quiet(quiet);
  try {
    if (*detect_cmd) {
      prepare_heap();  // a first frame as fast as the next ones (heap.h)
      return run_detect(detect, quiet);
    }
    if (*plugins_cmd) return run_plugins(plugins);
    if (*synth_cmd) return run_synth(synth);
    if (*check_cmd) return run_config_check(config_file);
    if (*default_cmd) return run_config_default();
    if (*summary_cmd) return run_summary(summary_file);
    if (*view_cmd) {
      view.quiet = quiet;
      return run_view(view);
    }
    if (intent.parsed()) return intent.run();
    if (eval.selected()) return eval.run();
  } catch (const CliUsageError& e) {
    std::cerr << "primgrasp: " << e.what() << " (see " << help_command(app) << ")\n";
    return kExitUsage;
  } catch (const primgrasp::ConfigError& e) {
    std::cerr << "primgrasp: config error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const primgrasp::InputError& e) {
    std::cerr << "primgrasp: input error: " << e.what() << "\n";
    return kExitInput;
  } catch (const primgrasp::PluginError& e) {
    std::cerr << "primgrasp: plugin error: " << e.what() << "\n";
    return kExitPlugin;
  } catch (const primgrasp::OutputError& e) {
    std::cerr << "primgrasp: output error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "primgrasp: error: " << e.what() << "\n";
    return kExitOther;
  }
  return kExitOther;
}
