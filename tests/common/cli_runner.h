// Runs the `primgrasp` executable as a user would, for the CLI tests: shell words in, exit code
// and the whole of stdout and stderr out (through files in the test's own folder).
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace primgrasp::cli_support {

struct RunResult {
  int code = -1;  // the exit code; -1 when the process did not exit normally
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `cli` with `args` (shell words, quoted by the caller), stdin from /dev/null; the captures go
// to dir/stdout.txt and dir/stderr.txt.
inline RunResult run_cli(const std::string& cli, const std::filesystem::path& dir,
                         const std::string& args) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      "'" + cli + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

// A shell command (the caller's quoting, redirections and limits), run in a subshell so that
// its own redirections win; stdin from /dev/null, captures as run_cli's.
inline RunResult run_shell(const std::string& command, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd =
      "( " + command + " ) >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace primgrasp::cli_support
