#include "primgrasp/log.h"

#include <atomic>
#include <mutex>

namespace primgrasp {
namespace {

struct LogState {
  std::mutex mutex;
  LogHandler handler;
  std::atomic<int> threshold{-1};  // -1: no handler, nothing enabled
};

LogState& state() {
  static LogState s;
  return s;
}

}  // namespace

const char* to_string(LogLevel level) {
  switch (level) {
    case LogLevel::kError:
      return "error";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kDebug:
      return "debug";
  }
  return "?";
}

void set_log_handler(LogHandler handler, LogLevel threshold) {
  LogState& s = state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  s.threshold = handler ? static_cast<int>(threshold) : -1;
  s.handler = std::move(handler);
}

bool log_enabled(LogLevel level) {
  return static_cast<int>(level) <= state().threshold.load(std::memory_order_relaxed);
}

void log(LogLevel level, const std::string& message) {
  if (!log_enabled(level)) return;
  LogState& s = state();
  const std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.handler) return;
  try {
    s.handler(level, message);
  } catch (...) {  // a host's handler must not break detection
  }
}

}  // namespace primgrasp
