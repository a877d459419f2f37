// primgrasp/segmenter.h -- the segmenter plugin kind: groups the points above the support plane
// into object clusters (the paper's Sec. III clustering step; docs/segmentation.md).
//
// Frames and units: the cloud is the detector's input as read, in the camera frame, metres; the
// support plane is in the same frame (SupportPlane in primgrasp/types.h); camera_to_base maps
// the camera frame to the base frame (docs/frames.md). An organized cloud keeps its row-major
// layout (index = row * width + col) and its colour (PointCloud::rgb) when it has them, so a
// segmenter may use image neighbourhoods and colour; it must also work without either.
//
// Output: clusters as indices into the input cloud, each index one of `candidates`, no index in
// two clusters; points left out of every cluster are dropped. The core then drops clusters
// outside [clustering.min_points, clustering.max_points], sorts each cluster's indices and
// orders the clusters by size (largest first, ties by their lowest index), so a segmenter need
// not. An output that breaks these rules is refused with a PluginError naming the segmenter.
//
// Failure: a segmenter throws (any std::exception) only when it cannot run at all; the detector
// reports it as a PluginError (exit 4) naming the segmenter. An empty result is no failure.
// segment() is const and, when the descriptor says thread_safe, may run on several threads at
// once (a detector per thread).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/cloud.h"
#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

struct SegmenterInput {
  const PointCloud& cloud;  // the whole input cloud, camera frame, metres
  // Indices into `cloud`, ascending: the finite points inside the workspace box and -- when
  // support_plane.found -- above the plane within the workspace heights.
  const std::vector<int>& candidates;
  const SupportPlane& support_plane;      // camera frame; found == false when there is none
  const Eigen::Matrix4d& camera_to_base;  // camera frame -> base frame
  // clustering.tolerance, metres: the largest gap between neighbouring points of one object
  // (the paper's 2 cm). Points farther apart than this from every other point of a cluster
  // should not join it.
  double tolerance = 0.02;
};

class PRIMGRASP_EXPORT Segmenter {
 public:
  virtual ~Segmenter();
  virtual const std::string& name() const = 0;
  // Writes the clusters into `clusters` (its entries' vectors may be reused; the segmenter sets
  // its size). See the header comment for the rules and failure.
  virtual void segment(const SegmenterInput& input,
                       std::vector<std::vector<int>>& clusters) const = 0;
};

}  // namespace primgrasp
