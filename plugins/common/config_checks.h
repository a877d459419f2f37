// The one-line config errors of the in-tree plugins: "`<plugin>.<key>`: expected ..., got ...".
// Header-only, shared by the plugins whose factories check their config subtree by hand.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "primgrasp/error.h"

namespace primgrasp::plugin_support {

// Throws ConfigError naming `<plugin>.<key>`, what was expected and the value found.
[[noreturn]] inline void config_error(const std::string& plugin, const std::string& key,
                                      const std::string& expected, const nlohmann::json& got) {
  throw ConfigError("`" + plugin + "." + key + "`: expected " + expected + ", got " + got.dump());
}

// config[key] as a double; a missing key throws nlohmann's out_of_range (the schema's defaults
// fill every key first), anything but a finite number is a ConfigError.
inline double finite_number(const nlohmann::json& config, const std::string& plugin,
                            const char* key) {
  const nlohmann::json& v = config.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    config_error(plugin, key, "a finite number", v);
  }
  return v.get<double>();
}

}  // namespace primgrasp::plugin_support
