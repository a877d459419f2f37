// primgrasp/error.h -- exceptions thrown at the edges (files, config, plugins).
//
// Each carries a one-line message naming what was wrong and where. The CLI maps them to its
// documented exit codes: OutputError -> 1, ConfigError -> 2, InputError -> 3, PluginError -> 4.
//
// Their destructors are defined in the core, so that their vtables and type info live there: an
// exception a plugin throws stays valid after the plugin's shared object is unloaded.
#pragma once

#include <stdexcept>
#include <string>

#include "primgrasp/export.h"

namespace primgrasp {

// A YAML config or scene file that is unreadable, malformed or violates its schema.
// what() reads like "`sphere.radius_max`: expected a number > 0, got -1, at deploy.yaml:14".
class PRIMGRASP_EXPORT ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~ConfigError() override;
};

// An input cloud (or other data file) that is missing, unreadable or invalid.
class PRIMGRASP_EXPORT InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~InputError() override;
};

// An output (a file, a device, stdout) that cannot be written: a missing directory, a full disk,
// a target that is neither a regular file, a character device nor a FIFO.
class PRIMGRASP_EXPORT OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~OutputError() override;
};

// A plugin that cannot be found, loaded, or that fails its descriptor checks.
class PRIMGRASP_EXPORT PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~PluginError() override;
};

}  // namespace primgrasp
