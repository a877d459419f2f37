// primgrasp/output.h -- the detection as JSON (schemas/detection.schema.json).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

// The version detection_to_json writes; detection_from_json reads it and every earlier one
// (kDetectionSchemaVersionsRead; docs/cli.md lists what each added).
inline constexpr const char* kDetectionSchemaVersion = "1.4";
inline constexpr const char* kDetectionSchemaVersionsRead[] = {"1.0", "1.1", "1.2", "1.3", "1.4"};

struct DetectionJsonOptions {
  bool indices = false;       // each object's `indices` into the input cloud
  bool embed_config = false;  // the effective config whole, `config.effective`
};

// The detection document (schemas/detection.schema.json). With a provenance (a Detector's
// detections have one) it names the generator, robot, plugins and config digest.
PRIMGRASP_EXPORT nlohmann::json detection_to_json(const Detection& detection,
                                                  const DetectionJsonOptions& options);
// = detection_to_json(detection, {with_indices, false}).
PRIMGRASP_EXPORT nlohmann::json detection_to_json(const Detection& detection, bool with_indices);
// The text `primgrasp detect` writes: detection_to_json indented by two spaces, one final
// newline. Every host that writes a detection (the CLI, the Python module's to_json) uses it.
PRIMGRASP_EXPORT std::string detection_json_text(const Detection& detection,
                                                 const DetectionJsonOptions& options);

// The inverse: a Detection from its JSON of any version in kDetectionSchemaVersionsRead (what
// detection_to_json writes; null numbers become NaN, optional keys take the value-type
// defaults, the support plane's inlier indices and the primitive's inliers are not stored and
// stay empty; the provenance is read when present, else null). Throws InputError naming `source`
// and the key path, e.g. "detection 'd.json': `objects[0].grasps[1].pose`: expected a 4x4 matrix
// ...".
PRIMGRASP_EXPORT Detection detection_from_json(const nlohmann::json& document,
                                               const std::string& source);
// Reads and parses the file; InputError for an unreadable file or bad JSON as well.
PRIMGRASP_EXPORT Detection read_detection(const std::string& path);
// The same on the file's text: InputError naming `source` for text that is not JSON, is nested
// more than 32 levels deep, or is not a detection.
PRIMGRASP_EXPORT Detection detection_from_text(std::string_view text, const std::string& source);

// The deepest nesting of arrays and objects in JSON text (strings and their escapes skipped;
// a stray closing bracket does not count below zero), counted up to `limit` + 1 at most: it
// stops there, so it runs in bounded time and without recursion on any text. For checking
// untrusted JSON before parsing it: nlohmann's parser does not recurse, but dump() (as used in
// messages) and a deep value's destruction do, so text deeper than a small limit must be
// refused first. read_detection refuses more than 32 levels; a trajectory's JSON line, more
// than 1.
PRIMGRASP_EXPORT std::size_t json_depth(std::string_view text, std::size_t limit);

}  // namespace primgrasp
