// lccp.h -- a segmenter that separates touching objects: within each Euclidean component of the
// candidates (clustering.tolerance), supervoxels (supervoxels.h: PCL SupervoxelClustering's
// steps on a hashed voxel grid) are joined by local convexity (LCCPSegmentation, Stein et al., CVPR
// 2014); segments of a surface area below min_segment_area join the neighbour they touch most
// (merge.h), and touching segments whose shared boundary has no crease are joined (crease.h;
// docs/segmentation.md). A component of less than 2 * min_segment_area stays whole.
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/segmenter.h"

namespace primgrasp {

const char* lccp_segmenter_schema();
// Throws ConfigError naming `lccp.<key>` (seed_resolution must exceed voxel_resolution).
std::unique_ptr<Segmenter> make_lccp_segmenter(const nlohmann::json& config);
const PluginDescriptor* lccp_segmenter_descriptor();

}  // namespace primgrasp
