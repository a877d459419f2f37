#include "standard_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "primgrasp/error.h"

namespace primgrasp::cli {

void write_stdout(std::string_view text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(STDOUT_FILENO, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      throw OutputError(std::string("cannot write to stdout: ") +
                        (w < 0 ? std::strerror(errno) : "no bytes accepted"));
    }
    done += static_cast<std::size_t>(w);
  }
}

void StdoutStream::add(std::string_view text) {
  buffer_.append(text);
  if (buffer_.size() >= (std::size_t{64} << 10)) flush();
}

void StdoutStream::flush() {
  write_stdout(buffer_);
  buffer_.clear();
}

}  // namespace primgrasp::cli
