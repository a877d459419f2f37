// euclidean.h -- the paper's Sec. III clustering as a segmenter: Euclidean connected components
// of the candidate points, two points linked when at most clustering.tolerance apart
// (pcl::EuclideanClusterExtraction's clusters; docs/segmentation.md).
#pragma once

#include <memory>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/segmenter.h"

namespace primgrasp {

const char* euclidean_segmenter_schema();
std::unique_ptr<Segmenter> make_euclidean_segmenter(const nlohmann::json& config);
const PluginDescriptor* euclidean_segmenter_descriptor();

}  // namespace primgrasp
