#include "commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/output.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"

namespace primgrasp::cli {
namespace {

bool g_quiet = false;

DeploymentConfig config_or_default(const std::string& file, PluginRegistry& registry) {
  return file.empty() ? default_config(registry) : load_config(file, registry);
}

std::string truth_path_for(const std::string& pcd) {
  const std::string ext = ".pcd";
  if (pcd.size() > ext.size() && pcd.compare(pcd.size() - ext.size(), ext.size(), ext) == 0) {
    return pcd.substr(0, pcd.size() - ext.size()) + ".truth.json";
  }
  return pcd + ".truth.json";
}

std::string fmt(double v, int precision = 3) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

}  // namespace

void set_quiet(bool quiet) {
  g_quiet = quiet;
}

int run_detect(const DetectArgs& args) {
  PluginRegistry registry;
  const DeploymentConfig config = config_or_default(args.config, registry);
  const Detector detector(config, registry);
  const PointCloud cloud = load_cloud(args.input);
  const Detection detection = detector.detect(cloud, args.input);
  DetectionJsonOptions options;
  options.indices = args.indices;
  options.embed_config = args.embed_config;
  const std::string text = detection_to_json(detection, options).dump(2) + "\n";
  if (args.output.empty()) {
    std::cout << text << std::flush;
  } else {
    write_file_atomic(args.output, text);
  }
  return kExitOk;
}

int run_plugins(const PluginsArgs& args) {
  PluginRegistry registry;
  if (!args.config.empty()) (void)load_config(args.config, registry);
  const PluginRegistry::Listing listing = registry.list();
  std::cout << "search path:\n";
  for (const std::string& dir : registry.search_path()) std::cout << "  " << dir << "\n";
  std::cout << std::left << std::setw(15) << "KIND" << std::setw(22) << "NAME" << std::setw(10)
            << "VERSION" << std::setw(5) << "ABI"
            << "FILE\n";
  for (const PluginInfo& p : listing.found) {
    std::cout << std::setw(15) << to_string(p.kind) << std::setw(22) << p.name << std::setw(10)
              << p.version << std::setw(5) << p.abi_version << p.file << "\n";
  }
  for (const std::string& problem : listing.problems) std::cout << "refused: " << problem << "\n";
  return kExitOk;
}

int run_synth(const SynthArgs& args) {
  const SynthResult result = render_scene_file(args.scene);
  const std::string truth = args.truth.empty() ? truth_path_for(args.output) : args.truth;
  save_pcd(args.output, result.cloud);
  write_file_atomic(truth, result.ground_truth.dump(2) + "\n");
  std::size_t valid = 0;
  for (const auto& p : result.cloud.points) valid += p.allFinite() ? 1 : 0;
  if (g_quiet) return kExitOk;
  std::cerr << "synth: wrote " << args.output << " (" << result.cloud.width << "x"
            << result.cloud.height << ", " << valid << " valid points) and " << truth << "\n";
  return kExitOk;
}

int run_config_check(const std::string& file) {
  PluginRegistry registry;
  const DeploymentConfig config = load_config(file, registry);
  std::cout << file << ": ok (" << config.primitives.size() << " primitives, robot ";
  if (config.gripper_file.empty()) {
    std::cout << config.robot;
  } else {  // `robot: franka_hand` names a gripper file run by an adapter plugin
    std::cout << std::filesystem::path(config.gripper_file).stem().string() << " (gripper file "
              << config.gripper_file << ", adapter " << config.robot << ")";
  }
  std::cout << ")\n";
  return kExitOk;
}

int run_config_default() {
  PluginRegistry registry;
  std::cout << default_config_yaml(registry);
  return kExitOk;
}

int run_summary(const std::string& detection_file) {
  std::ifstream in(detection_file);
  if (!in) throw InputError("cannot read detection '" + detection_file + "'");
  nlohmann::json d;
  try {
    d = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError("cannot parse detection '" + detection_file + "': " + e.what());
  }
  const auto& objects = d.at("objects");
  if (d.contains("robot") && d["robot"].is_object() && d.contains("generator") &&
      d.contains("config")) {  // schema 1.1; 1.0 has no provenance
    const auto& r = d["robot"];
    std::cout << "primgrasp " << d["generator"].value("version", std::string("?")) << ", robot "
              << r.value("name", std::string("?")) << " (adapter "
              << r.value("adapter", std::string("?")) << " "
              << r.value("adapter_version", std::string("?")) << ", Omega "
              << fmt(r["max_opening"].is_number() ? r["max_opening"].get<double>() : NAN)
              << " m), config " << d["config"].value("digest", std::string("?")) << "\n";
  }
  std::cout << "input " << d["input"]["path"].get<std::string>() << ": " << d["input"]["points"]
            << " points, frame from " << d["frame"]["source"].get<std::string>()
            << ", support plane " << (d["support_plane"].is_null() ? "none" : "found") << ", "
            << objects.size() << " objects, " << fmt(d["timing_ms"]["total"].get<double>(), 1)
            << " ms\n";
  for (const auto& o : objects) {
    const auto& c = o["centroid"];
    std::cout << "  object " << o["id"] << ": " << o["num_points"] << " points at ("
              << fmt(c[0].is_null() ? NAN : c[0].get<double>()) << ", "
              << fmt(c[1].is_null() ? NAN : c[1].get<double>()) << ", "
              << fmt(c[2].is_null() ? NAN : c[2].get<double>()) << ") m, delta "
              << fmt(o["delta"].is_null() ? NAN : o["delta"].get<double>()) << ": ";
    if (o["primitive"].is_null()) {
      std::cout << "no primitive (" << o.value("no_primitive_reason", std::string("?")) << ")\n";
      continue;
    }
    std::cout << o["primitive"]["type"].get<std::string>() << ", grasps:";
    if (o["grasps"].empty()) std::cout << " none";
    for (const auto& g : o["grasps"]) {
      std::cout << " " << g["label"].get<std::string>()
                << (g.value("fits_gripper", true) ? "" : "(too wide)");
    }
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace primgrasp::cli
