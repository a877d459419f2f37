// The lccp segmenter (lccp.h): Euclidean components, then supervoxels (supervoxels.h) joined by
// local convexity (PCL's LCCPSegmentation) within each, then small segments joined to their
// neighbours (merge.h). PCL's templates stay in this file.
#include "lccp.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include "common/plugin_config.h"
#include "merge.h"
#include "primgrasp/error.h"
#include "primgrasp/euclidean_components.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/thread_scratch.h"
#include "supervoxels.h"

namespace primgrasp {
namespace {

const char* const kSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "lccp",
  "description": "Separates touching objects: within each Euclidean component (clustering.tolerance), supervoxels (PCL SupervoxelClustering's steps on a hashed voxel grid) joined across convex edges (PCL LCCPSegmentation); segments of less than min_segment_area join the neighbour they touch most, and touching segments whose shared boundary has no crease are joined.",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "voxel_resolution": {"type": "number", "exclusiveMinimum": 0, "default": 0.0075,
      "description": "Side of the supervoxels' voxels, m (scaled with depth: the camera is at the origin, z forward)"},
    "seed_resolution": {"type": "number", "exclusiveMinimum": 0, "default": 0.03,
      "description": "Spacing of the supervoxel seeds, m; above voxel_resolution"},
    "normal_importance": {"type": "number", "minimum": 0, "default": 4.0,
      "description": "Weight of the normal difference in the supervoxels' distance"},
    "spatial_importance": {"type": "number", "minimum": 0, "default": 1.0,
      "description": "Weight of the spatial distance in the supervoxels' distance"},
    "color_importance": {"type": "number", "minimum": 0, "default": 0.0,
      "description": "Weight of the colour difference in the supervoxels' distance (0: colour unused)"},
    "concavity_tolerance": {"type": "number", "minimum": 0, "maximum": 90, "default": 20.0,
      "description": "A concave edge between two supervoxels whose normals differ by less than this still joins them, degrees"},
    "smoothness_threshold": {"type": "number", "minimum": 0, "default": 0.1,
      "description": "LCCP's smoothness check: adjacent supervoxels whose planes step apart by more than this (relative) do not join"},
    "extended_convexity": {"type": "boolean", "default": true,
      "description": "An edge counts as convex only when the supervoxels' common neighbours agree (LCCP's k-factor 1)"},
    "min_segment_area": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
      "description": "Segments of a smaller surface area join the neighbouring segment they touch most (a mug's handle, a box's edge), m^2 (the area of the 5 mm voxels their points occupy)"},
    "contact_radius": {"type": "number", "exclusiveMinimum": 0, "default": 0.01,
      "description": "Points of two segments closer than this touch, m"},
    "crease_angle": {"type": "number", "minimum": 0, "maximum": 90, "default": 30.0,
      "description": "Two touching segments join when, at most of their boundary, the surfaces on either side meet at less than this angle (no crease), degrees; 0: never"},
    "crease_step": {"type": "number", "exclusiveMinimum": 0, "default": 0.005,
      "description": "...and neither side steps more than this out of the other's tangent plane, m"},
    "crease_radius": {"type": "number", "exclusiveMinimum": 0, "default": 0.015,
      "description": "Neighbourhood of each side's tangent plane at the boundary, m"}
  }
})json";

struct Params {
  lccp::SupervoxelParams supervoxel;
  float concavity = 20.0f, smoothness = 0.1f;
  bool extended = true;
  double min_area = 0.01;
  lccp::CreaseParams crease;
};

using PointT = pcl::PointXYZRGBA;

// Kept per thread across frames.
struct LccpScratch {
  std::vector<float> xyz;
  EuclideanComponents components;
  std::vector<std::vector<int>> members;  // per component: its candidates' positions
  std::vector<int> component, segment;
  std::vector<std::uint32_t> rgb;
  lccp::Voxels voxels;
  lccp::Supervoxels supervoxels;
};

class LccpSegmenter final : public Segmenter {
 public:
  explicit LccpSegmenter(const Params& p) : p_(p) {}
  const std::string& name() const override { return name_; }

  void segment(const SegmenterInput& in, std::vector<std::vector<int>>& clusters) const override {
    clusters.clear();
    if (in.candidates.empty()) return;
    LccpScratch& s = thread_scratch<LccpScratch>();
    components(in, s);
    const std::vector<std::uint32_t> label = convex_segments(in, s);
    for (const std::vector<int>& member : s.members) {
      s.component.clear();
      s.segment.clear();
      for (int k : member) {
        s.component.push_back(in.candidates[static_cast<std::size_t>(k)]);
        const std::uint32_t l = label[static_cast<std::size_t>(k)];
        s.segment.push_back(l == 0 ? -1 : static_cast<int>(l));
      }
      lccp::merge_segments(in.cloud, s.component, s.segment, p_.min_area, p_.crease, clusters);
    }
  }

 private:
  // Euclidean components of the candidates, as positions into in.candidates.
  void components(const SegmenterInput& in, LccpScratch& s) const {
    const std::size_t n = in.candidates.size();
    s.xyz.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Map<Eigen::Vector3f>(s.xyz.data() + 3 * k) =
          in.cloud.points[static_cast<std::size_t>(in.candidates[k])];
    }
    const int count = s.components.compute(s.xyz.data(), n, 3, in.tolerance);
    s.members.resize(static_cast<std::size_t>(count));
    for (std::vector<int>& m : s.members) m.clear();
    for (std::size_t k = 0; k < n; ++k) {
      s.members[static_cast<std::size_t>(s.components.labels()[k])].push_back(static_cast<int>(k));
    }
  }

  // Per candidate: its LCCP segment (> 0), or 0 when it has no supervoxel.
  std::vector<std::uint32_t> convex_segments(const SegmenterInput& in, LccpScratch& s) const {
    const std::size_t n = in.candidates.size();
    const bool colour = in.cloud.rgb.size() == in.cloud.size();
    s.rgb.resize(colour ? n : 0);
    for (std::size_t k = 0; colour && k < n; ++k) {
      s.rgb[k] = in.cloud.rgb[static_cast<std::size_t>(in.candidates[k])];
    }
    lccp::compute_supervoxels(s.xyz.data(), colour ? s.rgb.data() : nullptr, n, p_.supervoxel,
                              s.voxels, s.supervoxels);
    std::map<std::uint32_t, pcl::Supervoxel<PointT>::Ptr> supervoxels;
    for (std::size_t i = 0; i < s.supervoxels.centre.size(); ++i) {
      auto sv = std::make_shared<pcl::Supervoxel<PointT>>();
      sv->centroid_.getVector3fMap() = s.supervoxels.centre[i];
      sv->normal_.getNormalVector3fMap() = s.supervoxels.normal[i];
      supervoxels.emplace(static_cast<std::uint32_t>(i + 1), std::move(sv));
    }
    std::multimap<std::uint32_t, std::uint32_t> adjacency;
    for (const auto& [a, b] : s.supervoxels.adjacent) {
      adjacency.emplace(static_cast<std::uint32_t>(a + 1), static_cast<std::uint32_t>(b + 1));
      adjacency.emplace(static_cast<std::uint32_t>(b + 1), static_cast<std::uint32_t>(a + 1));
    }
    pcl::LCCPSegmentation<PointT> lccp;
    lccp.setConcavityToleranceThreshold(p_.concavity);
    lccp.setSanityCheck(false);
    lccp.setSmoothnessCheck(true, p_.supervoxel.voxel, p_.supervoxel.seed, p_.smoothness);
    lccp.setKFactor(p_.extended ? 1 : 0);
    lccp.setMinSegmentSize(0);
    lccp.setInputSupervoxels(supervoxels, adjacency);
    lccp.segment();
    std::map<std::uint32_t, std::uint32_t> segment_of;
    lccp.getSupervoxelToSegmentMap(segment_of);
    std::vector<std::uint32_t> out(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const int voxel = s.voxels.of_point[k];
      const int sv = voxel < 0 ? -1 : s.supervoxels.of_voxel[static_cast<std::size_t>(voxel)];
      if (sv >= 0) out[k] = segment_of[static_cast<std::uint32_t>(sv + 1)];
    }
    return out;
  }

  std::string name_ = "lccp";
  Params p_;
};

}  // namespace

const char* lccp_segmenter_schema() {
  return kSchema;
}

std::unique_ptr<Segmenter> make_lccp_segmenter(const nlohmann::json& config) {
  const nlohmann::json c = plugin_support::with_schema_defaults(config, kSchema);
  Params p;
  lccp::SupervoxelParams& sv = p.supervoxel;
  sv.voxel = c.at("voxel_resolution").get<float>();
  sv.seed = c.at("seed_resolution").get<float>();
  if (!(sv.seed > sv.voxel)) {
    throw ConfigError("`lccp.seed_resolution`: expected a number > voxel_resolution (" +
                      std::to_string(sv.voxel) + "), got " + std::to_string(sv.seed));
  }
  sv.normal = c.at("normal_importance").get<float>();
  sv.spatial = c.at("spatial_importance").get<float>();
  sv.color = c.at("color_importance").get<float>();
  p.concavity = c.at("concavity_tolerance").get<float>();
  p.smoothness = c.at("smoothness_threshold").get<float>();
  p.extended = c.at("extended_convexity").get<bool>();
  p.min_area = c.at("min_segment_area").get<double>();
  p.crease.contact_radius = c.at("contact_radius").get<double>();
  p.crease.angle_deg = c.at("crease_angle").get<double>();
  p.crease.step = c.at("crease_step").get<double>();
  p.crease.normal_radius = c.at("crease_radius").get<double>();
  return std::make_unique<LccpSegmenter>(p);
}

const PluginDescriptor* lccp_segmenter_descriptor() {
  static const PluginDescriptor d =
      make_plugin_descriptor("lccp", "1.0.0", kSchema, &make_lccp_segmenter);
  return &d;
}

}  // namespace primgrasp
