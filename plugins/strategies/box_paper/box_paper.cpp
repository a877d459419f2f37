// The box_paper plugin: its schema, options and descriptor (the grasps: box_grasps.cpp).
#include "box_paper.h"

#include "box_grasps.h"
#include "common/plugin_config.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "box_paper",
  "description": "Grasps of a box (Table IV): Side on the faces along +-v1, Top on the face along +Z.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "direction_tolerance_deg": {
      "description": "max angle between a plane normal and +-v1 (side) or +z (top), degrees",
      "type": "number", "exclusiveMinimum": 0, "exclusiveMaximum": 45, "default": 25
    },
    "clear_support": {"type": "boolean", "default": true,
      "description": "raise the grasps until the hand clears the table (docs/primitives.md, Clear of the table); false: the grasp positions of Table IV exactly"}
  }
})json";

}  // namespace

const char* box_paper_schema() {
  return kSchema;
}

std::unique_ptr<GraspStrategy> make_box_paper(const nlohmann::json& config) {
  const plugin_support::PluginConfig c(config, kSchema, "box_paper");
  return std::make_unique<box::BoxGraspStrategy>(c.number("direction_tolerance_deg"),
                                                 c.boolean("clear_support"));
}

const PluginDescriptor* box_paper_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("box_paper", "1.0.0", kSchema, "box", &make_box_paper);
  return &d;
}

}  // namespace primgrasp
