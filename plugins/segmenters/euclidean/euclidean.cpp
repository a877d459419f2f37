// The Euclidean segmenter's plugin: schema, factory, descriptor (euclidean_segmenter.h).
#include "euclidean.h"

#include <string>
#include <vector>

#include "euclidean_segmenter.h"
#include "primgrasp/plugin_descriptor.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "euclidean",
  "description": "The paper's Sec. III clustering: Euclidean connected components of the points above the support plane, linked within clustering.tolerance. Objects closer than that become one cluster.",
  "type": "object",
  "additionalProperties": false,
  "properties": {}
})json";

}  // namespace

const char* euclidean_segmenter_schema() {
  return kSchema;
}

std::unique_ptr<Segmenter> make_euclidean_segmenter(const nlohmann::json&) {
  return std::make_unique<EuclideanSegmenter>();
}

const PluginDescriptor* euclidean_segmenter_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("euclidean", "1.0.0", kSchema, &make_euclidean_segmenter);
  return &d;
}

}  // namespace primgrasp
