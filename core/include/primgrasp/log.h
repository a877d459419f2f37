// primgrasp/log.h -- what the library says while it works, through a handler the host installs.
//
// Off by default: without a handler the library writes nothing to stdout or stderr. A host
// (the CLI: --verbose, -q) installs one handler for the process; messages at or above its
// threshold's importance reach it. kInfo carries, per Detector::detect, the input, the support
// plane, the cluster and object counts, every object's selection decision (Delta, band,
// compared fits, the primitive or why none, its grasps and why any group is missing) and the
// stage timings. The handler is called from the thread that logs (a detector's worker threads
// too), one call at a time (the library serialises the calls).
//
// PCL prints its own diagnostics to stderr, not through this handler; the core sets PCL's
// console verbosity to L_ALWAYS (silent) when it reads a cloud or builds a Detector.
#pragma once

#include <functional>
#include <string>

#include "primgrasp/export.h"

namespace primgrasp {

enum class LogLevel { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

// "error", "warning", "info", "debug".
PRIMGRASP_EXPORT const char* to_string(LogLevel level);

using LogHandler = std::function<void(LogLevel level, const std::string& message)>;

// Installs `handler` for messages of `threshold` and more important (kInfo: errors, warnings
// and info). An empty handler turns logging off again. Thread-safe.
PRIMGRASP_EXPORT void set_log_handler(LogHandler handler, LogLevel threshold = LogLevel::kInfo);

// Whether a message of `level` would reach a handler (cheap: check before building one).
PRIMGRASP_EXPORT bool log_enabled(LogLevel level);

// Passes `message` (one line, no trailing newline) to the handler if `level` is enabled.
// Plugins may log through it too. A throwing handler's exception is swallowed.
PRIMGRASP_EXPORT void log(LogLevel level, const std::string& message);

}  // namespace primgrasp
