// Writing a fit's failure over an earlier result's status (Primitive::fit_into): the message is
// formatted on the stack and copied into the status' own string, which keeps its storage, so a
// fit that fails the same way every frame allocates nothing for its message. Include only from a
// plugin's .cpp.
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

#include "primgrasp/status.h"

namespace primgrasp::plugin_support {

// A length for a message, in metres at millimetre precision: "0.120 m".
inline std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f m", v);
  return text;
}

// status = {code, prefix + printf(format, ...)}; the formatted part is cut at 255 characters
// (the in-tree messages are one line, below 120).
__attribute__((format(printf, 4, 5))) inline void set_failure(Status& status, Status::Code code,
                                                              const char* prefix,
                                                              const char* format, ...) {
  char text[256];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  status.code = code;
  status.message.assign(prefix);
  status.message.append(text);
}

// status = ok, its string's storage kept for a later failure.
inline void set_ok(Status& status) {
  status.code = Status::Code::kOk;
  status.message.clear();
}

}  // namespace primgrasp::plugin_support
