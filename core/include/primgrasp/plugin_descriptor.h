// primgrasp/plugin_descriptor.h -- one call that fills a PluginDescriptor (primgrasp/plugin.h).
// The kind follows from the factory's type, so kind and factory cannot disagree:
//
//   const primgrasp::PluginDescriptor* my_gripper_descriptor() {
//     static const primgrasp::PluginDescriptor d =
//         primgrasp::make_plugin_descriptor("my_gripper", "1.0.0", kSchema, &make_my_gripper);
//     return &d;
//   }
//
// A convenience over the descriptor, not part of it: it sets the same fields a plugin would set
// by hand, so the ABI (kPluginAbiVersion, the struct layout) is unchanged.
#pragma once

#include "primgrasp/plugin.h"

namespace primgrasp {

namespace detail {
constexpr PluginDescriptor descriptor_fields(PluginKind kind, const char* name, const char* version,
                                             const char* config_schema, bool thread_safe) {
  PluginDescriptor d;  // abi_version = kPluginAbiVersion
  d.kind = kind;
  d.name = name;
  d.version = version;
  d.config_schema = config_schema;
  d.thread_safe = thread_safe;
  return d;
}
}  // namespace detail

// name: [a-z0-9_]+, the config key; version: x.y.z; config_schema: JSON Schema (draft 7) text.
// The strings must outlive the descriptor (string literals or static storage).
constexpr PluginDescriptor make_plugin_descriptor(const char* name, const char* version,
                                                  const char* config_schema,
                                                  PrimitiveFactory make_primitive,
                                                  bool thread_safe = true) {
  PluginDescriptor d =
      detail::descriptor_fields(PluginKind::kPrimitive, name, version, config_schema, thread_safe);
  d.make_primitive = make_primitive;
  return d;
}

constexpr PluginDescriptor make_plugin_descriptor(const char* name, const char* version,
                                                  const char* config_schema,
                                                  RobotAdapterFactory make_robot_adapter,
                                                  bool thread_safe = true) {
  PluginDescriptor d = detail::descriptor_fields(PluginKind::kRobotAdapter, name, version,
                                                 config_schema, thread_safe);
  d.make_robot_adapter = make_robot_adapter;
  return d;
}

constexpr PluginDescriptor make_plugin_descriptor(const char* name, const char* version,
                                                  const char* config_schema,
                                                  IntentScorerFactory make_intent_scorer,
                                                  bool thread_safe = true) {
  PluginDescriptor d = detail::descriptor_fields(PluginKind::kIntentScorer, name, version,
                                                 config_schema, thread_safe);
  d.make_intent_scorer = make_intent_scorer;
  return d;
}

constexpr PluginDescriptor make_plugin_descriptor(const char* name, const char* version,
                                                  const char* config_schema,
                                                  SegmenterFactory make_segmenter,
                                                  bool thread_safe = true) {
  PluginDescriptor d =
      detail::descriptor_fields(PluginKind::kSegmenter, name, version, config_schema, thread_safe);
  d.make_segmenter = make_segmenter;
  return d;
}

// A grasp strategy also names the primitive types it serves: `serves` as in PluginDescriptor
// ("cylinder", or "box cylinder").
constexpr PluginDescriptor make_plugin_descriptor(const char* name, const char* version,
                                                  const char* config_schema, const char* serves,
                                                  GraspStrategyFactory make_grasp_strategy,
                                                  bool thread_safe = true) {
  PluginDescriptor d = detail::descriptor_fields(PluginKind::kGraspStrategy, name, version,
                                                 config_schema, thread_safe);
  d.serves = serves;
  d.make_grasp_strategy = make_grasp_strategy;
  return d;
}

}  // namespace primgrasp
