// superquadric_axes.h -- the grasp strategy of the superquadric primitive: the fingers close
// along one of its axes, where its extent 2 a_k fits the gripper, approaching from the top or
// from the sensor side; ranked by how much of the fingers' contact region holds points
// (docs/primitives.md, "Superquadric").
//
// Tests and static builds use this header directly: link
// pg_grasp_strategy_superquadric_axes_impl and call
//
//   auto grasps = primgrasp::make_superquadric_axes({{"clear_support", false}});
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/grasp_strategy.h"
#include "primgrasp/plugin.h"

namespace primgrasp {

// JSON Schema (draft 7) of the `superquadric_axes` config subtree, with every default.
const char* superquadric_axes_schema();

// The plugin factory; missing keys take their defaults.
std::unique_ptr<GraspStrategy> make_superquadric_axes(const nlohmann::json& config);

// The descriptor exported by pg_grasp_strategy_superquadric_axes.so; for
// PluginRegistry::add_static().
const PluginDescriptor* superquadric_axes_descriptor();

}  // namespace primgrasp
