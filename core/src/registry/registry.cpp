// Plugin search path, descriptor checks and loading with Boost.DLL (primgrasp/registry.h).
#include "primgrasp/registry.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <utility>

#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <boost/filesystem.hpp>
#include <nlohmann/json.hpp>

#include "primgrasp/error.h"
#include "primgrasp/intent_scorer.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/segmenter.h"

namespace primgrasp {
namespace {

namespace fs = boost::filesystem;
using Library = boost::dll::shared_library;

constexpr const char* kStatic = "<static>";

bool valid_name(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  for (const char* c = name; *c != '\0'; ++c) {
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) return false;
  }
  return true;
}

bool known_kind(PluginKind kind) {
  return kind == PluginKind::kPrimitive || kind == PluginKind::kRobotAdapter ||
         kind == PluginKind::kIntentScorer || kind == PluginKind::kSegmenter ||
         kind == PluginKind::kGraspStrategy;
}

// A grasp strategy's `serves`: one or more [a-z0-9_]+ names separated by single spaces.
bool parse_serves(const char* serves, std::vector<std::string>& types) {
  types.clear();
  if (serves == nullptr) return false;
  std::string word;
  for (const char* c = serves;; ++c) {
    if (*c == ' ' || *c == '\0') {
      if (word.empty() || !valid_name(word.c_str())) return false;
      types.push_back(word);
      word.clear();
      if (*c == '\0') return true;
    } else {
      word += *c;
    }
  }
}

std::string file_name(PluginKind kind, const std::string& name) {
  return std::string("pg_") + to_string(kind) + "_" + name + ".so";
}

// What a file name promises: pg_<kind>_<name>.so.
struct Expected {
  PluginKind kind = PluginKind::kPrimitive;
  std::string name;
};

bool parse_file_name(const fs::path& file, Expected* out) {
  const std::string base = file.filename().string();
  if (base.size() < 3 || base.compare(base.size() - 3, 3, ".so") != 0) return false;
  const std::string stem = base.substr(0, base.size() - 3);
  // intent_scorer before anything shorter that could be its prefix.
  for (PluginKind kind :
       {PluginKind::kIntentScorer, PluginKind::kPrimitive, PluginKind::kRobotAdapter,
        PluginKind::kSegmenter, PluginKind::kGraspStrategy}) {
    const std::string prefix = std::string("pg_") + to_string(kind) + "_";
    if (stem.size() > prefix.size() && stem.compare(0, prefix.size(), prefix) == 0) {
      out->kind = kind;
      out->name = stem.substr(prefix.size());
      return true;
    }
  }
  return false;
}

[[noreturn]] void refuse(const std::string& where, const std::string& why) {
  throw PluginError(where + ": " + why);
}

// The checks of plugin.h, the same for files and static plugins. `where` names the file.
PluginInfo check_descriptor(const PluginDescriptor* d, const std::string& where,
                            const std::string& file, const Expected* expected) {
  if (d == nullptr) refuse(where, PRIMGRASP_PLUGIN_ENTRY_NAME "() returned no descriptor");
  // The ABI version comes first: with another version the rest of the layout is unknown.
  if (d->abi_version != kPluginAbiVersion) {
    refuse(where, "plugin ABI version " + std::to_string(d->abi_version) +
                      ", this primgrasp expects " + std::to_string(kPluginAbiVersion));
  }
  if (!known_kind(d->kind)) {
    refuse(where, "unknown plugin kind " + std::to_string(static_cast<std::uint32_t>(d->kind)) +
                      ", expected 1 (primitive), 2 (robot), 3 (intent_scorer), 4 (segmenter) or 5 "
                      "(grasp_strategy)");
  }
  const char* kind = to_string(d->kind);
  if (expected != nullptr && d->kind != expected->kind) {
    refuse(where, std::string("is a ") + kind + " plugin, expected a " + to_string(expected->kind) +
                      " plugin");
  }
  if (!valid_name(d->name)) {
    refuse(where,
           std::string("plugin name '") + (d->name ? d->name : "(null)") + "' is not [a-z0-9_]+");
  }
  if (expected != nullptr && expected->name != d->name) {
    refuse(where, std::string("descriptor name '") + d->name + "' does not match the file name, " +
                      "expected '" + expected->name + "' (or a file " +
                      file_name(d->kind, d->name) + ")");
  }
  bool has_factory = false;
  const char* factory_name = "";
  switch (d->kind) {
    case PluginKind::kPrimitive:
      has_factory = d->make_primitive != nullptr;
      factory_name = "make_primitive";
      break;
    case PluginKind::kRobotAdapter:
      has_factory = d->make_robot_adapter != nullptr;
      factory_name = "make_robot_adapter";
      break;
    case PluginKind::kIntentScorer:
      has_factory = d->make_intent_scorer != nullptr;
      factory_name = "make_intent_scorer";
      break;
    case PluginKind::kSegmenter:
      has_factory = d->make_segmenter != nullptr;
      factory_name = "make_segmenter";
      break;
    case PluginKind::kGraspStrategy:
      has_factory = d->make_grasp_strategy != nullptr;
      factory_name = "make_grasp_strategy";
      break;
  }
  if (!has_factory) {
    refuse(where,
           std::string(kind) + " plugin '" + d->name + "' has a null " + factory_name + " factory");
  }
  if (d->version == nullptr || *d->version == '\0') {
    refuse(where, std::string("plugin '") + d->name + "' has no version string");
  }
  const char* schema_text = d->config_schema ? d->config_schema : "";
  const nlohmann::json schema = nlohmann::json::parse(schema_text, nullptr, false);
  if (schema.is_discarded() || !(schema.is_object() || schema.is_boolean())) {
    refuse(where, std::string("config_schema of plugin '") + d->name +
                      "' is not a JSON object (a draft-7 JSON Schema)");
  }
  PluginInfo info;
  if (d->kind == PluginKind::kGraspStrategy && !parse_serves(d->serves, info.serves)) {
    refuse(where, std::string("grasp_strategy plugin '") + d->name + "' serves '" +
                      (d->serves ? d->serves : "(null)") +
                      "', expected primitive types [a-z0-9_]+ separated by single spaces");
  }
  info.kind = d->kind;
  info.name = d->name;
  info.version = d->version;
  info.abi_version = d->abi_version;
  info.file = file;
  info.config_schema = schema_text;
  info.thread_safe = d->thread_safe;
  return info;
}

// A checked plugin: its descriptor and, for a file, the library that holds it.
struct Loaded {
  std::shared_ptr<Library> library;  // null for a static plugin
  const PluginDescriptor* descriptor = nullptr;
  PluginInfo info;
};

Loaded load_file(const fs::path& path) {
  const std::string file = fs::absolute(path).lexically_normal().string();
  const std::string where = "plugin file " + file;
  Expected expected;
  if (!parse_file_name(path, &expected)) {
    refuse(where,
           "file name is not "
           "pg_<primitive|robot|intent_scorer|segmenter|grasp_strategy>_<name>.so");
  }
  Loaded out;
  try {
    out.library = std::make_shared<Library>(
        path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local);
  } catch (const std::exception& e) {
    refuse(where, std::string("cannot be loaded: ") + e.what());
  }
#ifdef PRIMGRASP_KEEP_PLUGINS_MAPPED
  // Sanitizer builds: the library stays mapped after its last handle closes, so that
  // LeakSanitizer at exit scans the plugin's globals and names its frames (docs/reliability.md).
  (void)dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
#endif
  if (!out.library->has(PRIMGRASP_PLUGIN_ENTRY_NAME)) {
    refuse(where, "does not export " PRIMGRASP_PLUGIN_ENTRY_NAME ": not a primgrasp plugin");
  }
  using Entry = const PluginDescriptor*();
  Entry& entry = out.library->get<Entry>(PRIMGRASP_PLUGIN_ENTRY_NAME);
  out.descriptor = entry();
  out.info = check_descriptor(out.descriptor, where, file, &expected);
  return out;
}

// The directory of the core library (build/lib or <prefix>/lib) + primgrasp/plugins. When the
// registry is linked into an executable instead (a unit test, a static host), the executable
// sits in bin/ or tests/ beside lib/, so ../lib/primgrasp/plugins is tried next.
std::string default_plugin_dir() {
  boost::dll::fs::error_code ec;
  const fs::path self = boost::dll::this_line_location(ec);
  if (ec || self.empty()) return {};
  const fs::path beside = (self.parent_path() / "primgrasp" / "plugins").lexically_normal();
  const fs::path sibling =
      (self.parent_path() / ".." / "lib" / "primgrasp" / "plugins").lexically_normal();
  boost::system::error_code dir_ec;
  if (!fs::is_directory(beside, dir_ec) && fs::is_directory(sibling, dir_ec)) {
    return sibling.string();
  }
  return beside.string();
}

std::vector<std::string> env_plugin_dirs() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("PRIMGRASP_PLUGIN_PATH");
  if (env == nullptr) return dirs;
  std::stringstream ss(env);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (!dir.empty()) dirs.push_back(dir);
  }
  return dirs;
}

// Wraps a factory's product so that it keeps its shared object loaded while it lives.
template <typename T>
std::shared_ptr<T> keep_loaded(std::unique_ptr<T> object, std::shared_ptr<Library> library) {
  T* raw = object.release();
  return std::shared_ptr<T>(raw, [library = std::move(library)](T* p) { delete p; });
}

}  // namespace

struct PluginRegistry::Impl {
  std::vector<std::string> added;  // most recent first
  std::vector<Loaded> statics;
  mutable std::mutex mutex;
  mutable std::map<std::string, Loaded> files;  // by absolute path; loaded once

  const Loaded* find_static(PluginKind kind, const std::string& name) const {
    for (const Loaded& s : statics) {
      if (s.info.kind == kind && s.info.name == name) return &s;
    }
    return nullptr;
  }

  const Loaded& load_cached(const fs::path& path) const {
    const std::string key = fs::absolute(path).lexically_normal().string();
    std::lock_guard<std::mutex> lock(mutex);
    auto it = files.find(key);
    if (it == files.end()) it = files.emplace(key, load_file(path)).first;
    return it->second;
  }

  // The search path is asked for only when no static plugin has the name: it looks at the
  // file system (default_plugin_dir), 14 times for a default config and its Detector.
  const Loaded& find(PluginKind kind, const std::string& name,
                     const PluginRegistry& registry) const {
    if (!known_kind(kind)) {
      throw PluginError("unknown plugin kind " + std::to_string(static_cast<std::uint32_t>(kind)));
    }
    if (!valid_name(name.c_str())) {
      throw PluginError(std::string(to_string(kind)) + " plugin name '" + name +
                        "' is not [a-z0-9_]+");
    }
    if (const Loaded* s = find_static(kind, name)) return *s;
    const std::vector<std::string> path = registry.search_path();
    const std::string file = file_name(kind, name);
    for (const std::string& dir : path) {
      const fs::path candidate = fs::path(dir) / file;
      boost::system::error_code ec;
      if (fs::is_regular_file(candidate, ec)) return load_cached(candidate);
    }
    std::string searched;
    for (const std::string& dir : path) searched += (searched.empty() ? "" : ", ") + dir;
    const char* env = std::getenv("PRIMGRASP_PLUGIN_PATH");
    const std::string hint = env == nullptr || *env == '\0'
                                 ? "; PRIMGRASP_PLUGIN_PATH is not set: set it to the directory "
                                   "that holds " +
                                       file
                                 : "; PRIMGRASP_PLUGIN_PATH is " + std::string(env);
    throw PluginError("no " + std::string(to_string(kind)) + " plugin '" + name + "': no file " +
                      file + " in the plugin search path [" + searched +
                      "] and no static plugin of that name" + hint);
  }
};

PluginRegistry::PluginRegistry() : impl_(std::make_unique<Impl>()) {}
PluginRegistry::~PluginRegistry() = default;

void PluginRegistry::add_search_path(const std::string& dir) {
  if (dir.empty()) return;
  impl_->added.insert(impl_->added.begin(), dir);
}

std::vector<std::string> PluginRegistry::search_path() const {
  std::vector<std::string> path = impl_->added;
  for (std::string& dir : env_plugin_dirs()) path.push_back(std::move(dir));
  const std::string def = default_plugin_dir();
  if (!def.empty()) path.push_back(def);
  return path;
}

void PluginRegistry::add_static(const PluginDescriptor* descriptor) {
  std::string where = "static plugin";
  if (descriptor != nullptr && descriptor->abi_version == kPluginAbiVersion &&
      valid_name(descriptor->name)) {
    where += std::string(" '") + descriptor->name + "'";
  }
  Loaded s;
  s.descriptor = descriptor;
  s.info = check_descriptor(descriptor, where, kStatic, nullptr);
  if (impl_->find_static(s.info.kind, s.info.name) != nullptr) {
    refuse(where, std::string("a static ") + to_string(s.info.kind) + " plugin '" + s.info.name +
                      "' is already registered");
  }
  impl_->statics.push_back(std::move(s));
}

PluginRegistry::Listing PluginRegistry::list() const {
  Listing listing;
  std::set<std::pair<PluginKind, std::string>> seen;
  for (const Loaded& s : impl_->statics) {
    seen.insert({s.info.kind, s.info.name});
    listing.found.push_back(s.info);
  }
  for (const std::string& dir : search_path()) {
    boost::system::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string base = it->path().filename().string();
      if (base.size() > 6 && base.compare(0, 3, "pg_") == 0 &&
          base.compare(base.size() - 3, 3, ".so") == 0 && fs::is_regular_file(it->path(), ec)) {
        files.push_back(it->path());
      }
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      Expected expected;
      // First wins per (kind, name), as find() would: a shadowed file is not opened, and a
      // broken first file shadows later ones too (find() reports it rather than going on).
      if (parse_file_name(file, &expected)) {
        if (!seen.insert({expected.kind, expected.name}).second) continue;
      }
      try {
        const Loaded& loaded = impl_->load_cached(file);
        seen.insert({loaded.info.kind, loaded.info.name});
        listing.found.push_back(loaded.info);
      } catch (const PluginError& e) {
        listing.problems.emplace_back(e.what());
      }
    }
  }
  return listing;
}

PluginInfo PluginRegistry::find(PluginKind kind, const std::string& name) const {
  return impl_->find(kind, name, *this).info;
}

namespace {

// Runs a factory of the plugin `p`: a ConfigError passes through, any other failure becomes a
// PluginError naming the plugin and its file.
template <typename T, typename Factory>
std::shared_ptr<T> create(const Loaded& p, Factory factory, const std::string& name,
                          const nlohmann::json& config) {
  const std::string what =
      std::string(to_string(p.info.kind)) + " plugin '" + name + "' (" + p.info.file + ")";
  std::unique_ptr<T> object;
  try {
    object = factory(config);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(what + ": factory failed: " + e.what());
  } catch (...) {
    throw PluginError(what + ": factory threw a non-standard exception");
  }
  if (!object) throw PluginError(what + ": factory returned null");
  return keep_loaded(std::move(object), p.library);
}

}  // namespace

std::shared_ptr<Primitive> PluginRegistry::create_primitive(const std::string& name,
                                                            const nlohmann::json& config) const {
  const Loaded& p = impl_->find(PluginKind::kPrimitive, name, *this);
  return create<Primitive>(p, p.descriptor->make_primitive, name, config);
}

std::shared_ptr<RobotAdapter> PluginRegistry::create_robot_adapter(
    const std::string& name, const nlohmann::json& config) const {
  const Loaded& p = impl_->find(PluginKind::kRobotAdapter, name, *this);
  return create<RobotAdapter>(p, p.descriptor->make_robot_adapter, name, config);
}

std::shared_ptr<IntentScorer> PluginRegistry::create_intent_scorer(
    const std::string& name, const nlohmann::json& config) const {
  const Loaded& p = impl_->find(PluginKind::kIntentScorer, name, *this);
  return create<IntentScorer>(p, p.descriptor->make_intent_scorer, name, config);
}

std::shared_ptr<Segmenter> PluginRegistry::create_segmenter(const std::string& name,
                                                            const nlohmann::json& config) const {
  const Loaded& p = impl_->find(PluginKind::kSegmenter, name, *this);
  return create<Segmenter>(p, p.descriptor->make_segmenter, name, config);
}

std::shared_ptr<GraspStrategy> PluginRegistry::create_grasp_strategy(
    const std::string& name, const nlohmann::json& config) const {
  const Loaded& p = impl_->find(PluginKind::kGraspStrategy, name, *this);
  return create<GraspStrategy>(p, p.descriptor->make_grasp_strategy, name, config);
}

PluginInfo PluginRegistry::inspect(const std::string& file) {
  return load_file(file).info;
}

}  // namespace primgrasp
