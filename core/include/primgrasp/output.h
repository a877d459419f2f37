// primgrasp/output.h -- the detection as JSON (schemas/detection.schema.json).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

inline constexpr const char* kDetectionSchemaVersion = "1.0";

// with_indices: include each object's `indices` into the input cloud.
PRIMGRASP_EXPORT nlohmann::json detection_to_json(const Detection& detection, bool with_indices);

// The inverse: a Detection from its JSON (what detection_to_json writes; null numbers become
// NaN, optional keys take the value-type defaults, the support plane's inlier indices and the
// primitive's inliers are not stored and stay empty). Throws InputError naming `source` and the
// key path, e.g. "detection 'd.json': `objects[0].grasps[1].pose`: expected a 4x4 matrix ...".
PRIMGRASP_EXPORT Detection detection_from_json(const nlohmann::json& document,
                                               const std::string& source);
// Reads and parses the file; InputError for an unreadable file or bad JSON as well.
PRIMGRASP_EXPORT Detection read_detection(const std::string& path);

}  // namespace primgrasp
