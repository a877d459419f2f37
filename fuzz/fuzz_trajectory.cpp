// A trajectory file (CSV rows and JSON lines) as `intent` reads it, each sample fed to both
// in-tree intent scorers through an IntentTracker over three candidate grasps.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "intent/distance_orientation/distance_orientation.h"
#include "intent/goal_inference/goal_inference.h"
#include "intent/trajectory.h"
#include "primgrasp/error.h"
#include "primgrasp/intent.h"
#include "primgrasp/registry.h"

namespace {

std::vector<primgrasp::IntentCandidate> candidates() {
  std::vector<primgrasp::IntentCandidate> out(3);
  for (int i = 0; i < 3; ++i) {
    out[i].object = i;
    out[i].position = Eigen::Vector3d(0.1 * i, 0.5, 0.1);
    out[i].orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * i, Eigen::Vector3d::UnitZ()));
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace primgrasp;
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry;
    r->add_static(goal_inference_descriptor());
    r->add_static(distance_orientation_descriptor());
    return r;
  }();
  static const auto goal = make_intent_scorer(*registry, "goal_inference", nlohmann::json());
  static const auto distance =
      make_intent_scorer(*registry, "distance_orientation", nlohmann::json());
  IntentTracker a(candidates(), goal), b(candidates(), distance);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t pos = 0;
  int line = 0;
  bool first = true;
  while (pos <= text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    try {
      cli::TrajectorySample s;
      if (cli::parse_trajectory_line(text.substr(pos, end - pos), ++line, first, "fuzz.csv", &s)) {
        a.update(s.sample);
        b.update(s.sample);
      }
    } catch (const InputError&) {
    }
    first = false;
    pos = end + 1;
  }
  return 0;
}
