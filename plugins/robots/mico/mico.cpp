// The Kinova MICO gripper: parallel_gripper's pose math with the MICO's defaults.
#include "mico.h"

#include <string>
#include <utility>

#include "parallel_gripper.h"
#include "primgrasp/error.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

// Kinova MICO (m1n6s200) figures; each is derived in docs/robots.md from kinova-ros'
// kinova_description URDF. Keys not listed keep parallel_gripper's generic defaults.
const nlohmann::json& defaults() {
  static const nlohmann::json kDefaults = {
      {"max_opening", 0.136},  // proximal phalanx ends at the open limit, 2 x 0.0678 m
      {"min_opening", 0.0},
      {"finger_length", 0.087},  // proximal 0.044 m + distal ~0.043 m
      {"palm_depth", 0.115},     // link_6 origin to the finger joints, 0.11482 m
      {"finger_offset", 0.0},    // the end-effector origin is where the closed fingers meet
      {"pre_grasp_distance", 0.10},
      {"finger_base_offset", -0.045},  // finger joints 0.115 m, end effector 0.160 m past link_6
      {"finger_thickness", 0.01},      // not in the URDF: assumed
      {"palm_width", 0.156},           // not in the URDF: max_opening + 2 finger_thickness
      {"palm_height", 0.08},           // not in the URDF: assumed, about the wrist's diameter
      {"closing_force", 25.0},         // not in the URDF: assumed (docs/robots.md)
      {"tool_frame", {{"approach_axis", "+z"}, {"closing_axis", "+x"}}},
  };
  return kDefaults;
}

// parallel_gripper's schema with the MICO defaults and title.
std::string build_schema() {
  nlohmann::ordered_json s = nlohmann::ordered_json::parse(parallel_gripper_schema());
  s["title"] = "mico";
  s["description"] =
      "The Kinova MICO two-finger gripper (m1n6s200). Lengths in metres; defaults from the "
      "kinova-ros URDF (docs/robots.md).";
  for (auto it = defaults().begin(); it != defaults().end(); ++it) {
    if (it.value().is_object()) {
      for (auto sub = it.value().begin(); sub != it.value().end(); ++sub) {
        s["properties"][it.key()]["properties"][sub.key()]["default"] = sub.value();
      }
    } else {
      s["properties"][it.key()]["default"] = it.value();
    }
  }
  s["properties"]["finger_offset"]["description"] =
      "|g'_p - g_p|: how far past the tool-frame origin the fingers close, m";
  return s.dump(2);
}

class Mico final : public RobotAdapter {
 public:
  explicit Mico(std::unique_ptr<RobotAdapter> hand) : hand_(std::move(hand)) {}
  const std::string& name() const override { return name_; }
  double max_opening() const override { return hand_->max_opening(); }
  double min_opening() const override { return hand_->min_opening(); }
  double finger_offset() const override { return hand_->finger_offset(); }
  Grasp make_grasp(const GraspRequest& r) const override { return hand_->make_grasp(r); }
  HandVolume hand_volume() const override { return hand_->hand_volume(); }

 private:
  std::string name_ = "mico";
  std::unique_ptr<RobotAdapter> hand_;
};

std::unique_ptr<RobotAdapter> factory(const nlohmann::json& config) {
  return make_mico(config);
}

}  // namespace

const char* mico_schema() {
  static const std::string kSchema = build_schema();
  return kSchema.c_str();
}

nlohmann::json mico_defaults(const nlohmann::json& config) {
  // null (`make_mico({})`, an empty `mico:` subtree) means no keys set.
  if (!config.is_object() && !config.is_null()) {
    throw ConfigError("`mico`: expected a mapping of gripper keys, got " + config.dump());
  }
  nlohmann::json c = config.is_null() ? nlohmann::json::object() : config;
  for (auto it = defaults().begin(); it != defaults().end(); ++it) {
    if (!c.contains(it.key()) || (it.value().is_object() && c[it.key()].is_null())) {
      c[it.key()] = it.value();
    } else if (it.value().is_object() && c[it.key()].is_object()) {
      for (auto sub = it.value().begin(); sub != it.value().end(); ++sub) {
        if (!c[it.key()].contains(sub.key())) c[it.key()][sub.key()] = sub.value();
      }
    }
  }
  return c;
}

std::unique_ptr<RobotAdapter> make_mico(const nlohmann::json& config) {
  try {
    return std::make_unique<Mico>(make_parallel_gripper(mico_defaults(config)));
  } catch (const ConfigError& e) {
    // Name the key under `mico`, where the user wrote it.
    std::string what = e.what();
    const std::string from = "`parallel_gripper";
    if (what.compare(0, from.size(), from) == 0) what = "`mico" + what.substr(from.size());
    throw ConfigError(what);
  }
}

const PluginDescriptor* mico_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("mico", "1.0.0", mico_schema(), &factory);
  return &d;
}

}  // namespace primgrasp
