// The subcommands of the CLI host; each returns the process exit code and throws the
// exceptions of primgrasp/error.h, which main() maps to exit codes.
#pragma once

#include <string>

namespace primgrasp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitOther = 1;
inline constexpr int kExitOutput = 1;  // an output that cannot be written (its own message)
inline constexpr int kExitUsage = 2;   // bad arguments or config
inline constexpr int kExitInput = 3;   // unreadable or invalid input
inline constexpr int kExitPlugin = 4;  // a plugin cannot be found or loaded

struct DetectArgs {
  std::string input;
  std::string config;
  std::string output;
  bool indices = false;
  bool embed_config = false;
};
struct PluginsArgs {
  std::string config;
};
struct SynthArgs {
  std::string scene;
  std::string output;
  std::string truth;
};

// -q: the commands' own progress lines on stderr (e.g. synth's "wrote ...") are left out.
void set_quiet(bool quiet);

int run_detect(const DetectArgs& args);
int run_plugins(const PluginsArgs& args);
int run_synth(const SynthArgs& args);
int run_config_check(const std::string& file);
int run_config_default();
int run_summary(const std::string& detection_file);

}  // namespace primgrasp::cli
