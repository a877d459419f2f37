// Writing to stdout with every failure seen: `primgrasp detect x.pcd > /dev/full` must not exit 0
// with the output lost. std::cout would keep the error in its state until nobody looks.
#pragma once

#include <string>
#include <string_view>

namespace primgrasp::cli {

// Writes all of `text` to file descriptor 1; throws OutputError("cannot write to stdout: ...").
void write_stdout(std::string_view text);

// Lines collected and written in chunks of about 64 KiB, so that a long stream (one line per
// trajectory sample) costs neither a write per line nor its whole text in memory.
class StdoutStream {
 public:
  StdoutStream() = default;
  ~StdoutStream() = default;  // what is not flushed is dropped: flush() after success only
  StdoutStream(const StdoutStream&) = delete;
  StdoutStream& operator=(const StdoutStream&) = delete;

  void add(std::string_view text);
  void flush();

 private:
  std::string buffer_;
};

}  // namespace primgrasp::cli
