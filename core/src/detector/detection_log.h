// The kInfo lines of one Detector::detect (primgrasp/log.h).
#pragma once

#include <cstddef>

#include "primgrasp/types.h"

namespace primgrasp::internal {

// Logs, at kInfo: the input and support plane, raw clusters and objects, one line per object
// (Delta, band, compared fits, the primitive with its grasps or why none), the stage timings.
// Does nothing when kInfo is not enabled.
void log_detection(const Detection& detection, std::size_t raw_clusters);

}  // namespace primgrasp::internal
