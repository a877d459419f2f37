// The subcommands of the CLI host; each returns the process exit code and throws the
// exceptions of primgrasp/error.h, which main() maps to exit codes.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace primgrasp::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitOther = 1;
inline constexpr int kExitOutput = 1;  // an output that cannot be written (its own message)
inline constexpr int kExitUsage = 2;   // bad arguments or config
inline constexpr int kExitInput = 3;   // unreadable or invalid input
inline constexpr int kExitPlugin = 4;  // a plugin cannot be found or loaded

// Arguments that contradict each other, found after parsing: exit 2 with the command's help.
class CliUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DetectArgs {
  std::vector<std::string> inputs;  // files, directories, "-" (alone: standard input)
  std::string list;                 // a file of input paths, one per line; "-": standard input
  std::string config;
  std::string output;  // one input: the JSON file (empty: stdout); several: the directory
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

// One input (a file or "-") to stdout or --output; several inputs, a directory or a list: one
// DIR/STEM.json per input, with one detector, per-input errors and a time line per frame on
// stderr (none with `quiet`). Returns the first failed input's exit code, else 0.
int run_detect(const DetectArgs& args, bool quiet);
int run_plugins(const PluginsArgs& args);
int run_synth(const SynthArgs& args);
int run_config_check(const std::string& file);
int run_config_default();
int run_summary(const std::string& detection_file);

}  // namespace primgrasp::cli
