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
#include "primgrasp/provenance.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"
#include "standard_output.h"

namespace primgrasp::cli {
namespace {

bool g_quiet = false;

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

int run_plugins(const PluginsArgs& args) {
  PluginRegistry registry;
  if (!args.config.empty()) (void)load_config(args.config, registry);
  const PluginRegistry::Listing listing = registry.list();
  std::ostringstream out;
  out << "search path:\n";
  for (const std::string& dir : registry.search_path()) out << "  " << dir << "\n";
  // A grasp strategy also says which primitive types it serves, after its file.
  out << std::left << std::setw(15) << "KIND" << std::setw(22) << "NAME" << std::setw(10)
      << "VERSION" << std::setw(5) << "ABI"
      << "FILE [SERVES]\n";
  for (const PluginInfo& p : listing.found) {
    out << std::setw(15) << to_string(p.kind) << std::setw(22) << p.name << std::setw(10)
        << p.version << std::setw(5) << p.abi_version << p.file;
    if (!p.serves.empty()) {
      out << "  serves:";
      for (const std::string& type : p.serves) out << " " << type;
    }
    out << "\n";
  }
  for (const std::string& problem : listing.problems) out << "refused: " << problem << "\n";
  write_stdout(out.str());
  return kExitOk;
}

int run_synth(const SynthArgs& args) {
  const std::string truth = args.truth.empty() ? truth_path_for(args.output) : args.truth;
  if (truth == args.output) {
    std::cerr << "primgrasp: synth: --truth must name another file than --output\n";
    return kExitUsage;
  }
  const SynthResult result = render_scene_file(args.scene);
  // The cloud and its ground truth are one output: both are written, or neither.
  write_files_atomic(
      {{args.output, encode_pcd(result.cloud)},
       {truth,
        result.ground_truth.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n"}});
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
  // Every check `detect` runs before it reads a cloud: the plugins' factories (their own
  // rules on their keys) and the bands of Table I. Nothing is detected.
  const Detector detector(config, registry);
  std::ostringstream out;
  out << file << ": ok (" << config.primitives.size() << " primitives, robot ";
  if (config.gripper_file.empty()) {
    out << config.robot;
  } else {  // `robot: franka_hand` names a gripper file run by an adapter plugin
    out << std::filesystem::path(config.gripper_file).stem().string() << " (gripper file "
        << config.gripper_file << ", adapter " << config.robot << ")";
  }
  out << ")\n";
  write_stdout(out.str());
  return kExitOk;
}

int run_config_default() {
  PluginRegistry registry;
  write_stdout(default_config_yaml(registry));
  return kExitOk;
}

int run_summary(const std::string& detection_file) {
  const Detection d = read_detection(detection_file);
  std::ostringstream out;
  if (d.provenance && !d.provenance->robot.adapter.empty()) {  // schema 1.1; 1.0 has none
    const Provenance& p = *d.provenance;
    const auto known = [](const std::string& v) { return v.empty() ? std::string("?") : v; };
    out << "primgrasp " << known(p.version) << ", robot " << known(p.robot.name) << " (adapter "
        << known(p.robot.adapter) << " " << known(p.robot.adapter_version) << ", Omega "
        << fmt(p.robot.max_opening) << " m), config " << known(p.config_digest) << "\n";
  }
  out << "input " << d.input.path << ": " << d.input.points << " points, frame from "
      << d.frame_source << ", support plane " << (d.support_plane.found ? "found" : "none") << ", "
      << d.objects.size() << " objects, " << fmt(d.total_ms, 1) << " ms\n";
  for (const DetectedObject& o : d.objects) {
    out << "  object " << o.id << ": " << o.num_points << " points at (" << fmt(o.centroid.x())
        << ", " << fmt(o.centroid.y()) << ", " << fmt(o.centroid.z()) << ") m, delta "
        << fmt(o.delta) << ": ";
    if (!o.primitive) {
      out << "no primitive (" << o.no_primitive_reason << ")\n";
      continue;
    }
    out << o.primitive->type << ", grasps:";
    if (o.grasps.empty()) out << " none";
    for (const Grasp& g : o.grasps) out << " " << g.label << (g.fits_gripper ? "" : "(too wide)");
    out << "\n";
    for (const MissingGrasp& m : o.missing_grasps) {
      out << "    no " << m.label << ": " << to_string(m.reason) << " (" << m.message << ")\n";
    }
  }
  write_stdout(out.str());
  return kExitOk;
}

}  // namespace primgrasp::cli
