#include "segmentation/segmentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "clustering/clustering.h"
#include "filtering/filtering.h"
#include "frame/frame.h"
#include "primgrasp/error.h"
#include "segmentation/parallel.h"
#include "support_plane/support_plane.h"

namespace primgrasp::internal {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void validate(const PointCloud& cloud) {
  if (cloud.empty()) throw InputError("invalid input cloud: empty (0 points), expected points");
  std::size_t finite = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (p.allFinite()) {
      ++finite;
    } else if (std::isinf(p.x()) || std::isinf(p.y()) || std::isinf(p.z())) {
      throw InputError("invalid input cloud: point " + std::to_string(i) +
                       " has an infinite coordinate, expected finite or NaN");
    }
  }
  if (finite == 0) {
    throw InputError("invalid input cloud: none of its " + std::to_string(cloud.size()) +
                     " points is finite, expected at least one");
  }
}

}  // namespace

SceneSegmentation segment_scene(const PointCloud& cloud, const DeploymentConfig& config) {
  SceneSegmentation s;
  auto t0 = Clock::now();
  validate(cloud);
  s.timings.push_back({"validate", ms_since(t0)});

  t0 = Clock::now();
  SupportPlaneResult plane = find_support_plane(cloud, config.support_plane);
  s.timings.push_back({"support_plane", ms_since(t0)});
  if (!plane.plane.found &&
      config.support_plane.requirement == SupportPlaneOptions::Requirement::kRequired) {
    throw InputError("no support plane (support_plane.requirement is required): " + plane.reason);
  }
  s.support_plane = std::move(plane.plane);

  t0 = Clock::now();
  const FrameResult frame = compute_frame(s.support_plane, config.frame);
  s.camera_to_base = frame.camera_to_base;
  s.frame_source = frame.source;
  s.timings.push_back({"frame", ms_since(t0)});

  t0 = Clock::now();
  const std::vector<int> candidates =
      workspace_points(cloud, s.camera_to_base, s.support_plane, config.workspace);
  const std::vector<std::vector<int>> raw = euclidean_clusters(cloud, candidates, config.clustering);
  s.timings.push_back({"clustering", ms_since(t0)});

  // Outlier removal and MLS run together per cluster; their times are split by a first pass
  // with smoothing off (cheap) so that each stage reports its own cost (with threads > 1: the
  // sum over the threads).
  const Eigen::Matrix3d r = s.camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = s.camera_to_base.topRightCorner<3, 1>();
  const Eigen::Vector3d viewpoint = t;  // camera origin in the base frame
  double ms_outliers = 0.0, ms_smoothing = 0.0;
  SmoothingOptions no_smoothing = config.smoothing;
  no_smoothing.enabled = false;
  OutlierRemovalOptions no_outliers = config.outlier_removal;
  no_outliers.enabled = false;
  // One item per raw cluster, on config.threads threads; results kept in cluster order.
  std::vector<Cluster> filtered(raw.size());
  std::vector<double> item_outliers(raw.size(), 0.0), item_smoothing(raw.size(), 0.0);
  parallel_for(raw.size(), config.threads, [&](std::size_t k) {
    const std::vector<int>& idx = raw[k];
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(idx.size());
    for (int i : idx) pts.push_back(r * cloud.points[i].cast<double>() + t);
    auto t1 = Clock::now();
    const FilteredCluster kept =
        filter_cluster(pts, idx, config.outlier_removal, no_smoothing, viewpoint);
    item_outliers[k] = ms_since(t1);
    t1 = Clock::now();
    FilteredCluster f = filter_cluster(kept.points, kept.indices, no_outliers, config.smoothing,
                                       viewpoint);
    item_smoothing[k] = ms_since(t1);
    filtered[k].points = std::move(f.points);
    filtered[k].normals = std::move(f.normals);
    filtered[k].indices = std::move(f.indices);
  });
  std::vector<Cluster> clusters;
  clusters.reserve(filtered.size());
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    ms_outliers += item_outliers[k];
    ms_smoothing += item_smoothing[k];
    if (!filtered[k].points.empty()) clusters.push_back(std::move(filtered[k]));
  }
  s.timings.push_back({"outlier_removal", ms_outliers});
  s.timings.push_back({"smoothing", ms_smoothing});
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const Cluster& a, const Cluster& b) { return a.points.size() > b.points.size(); });
  for (std::size_t i = 0; i < clusters.size(); ++i) clusters[i].id = static_cast<int>(i);
  s.clusters = std::move(clusters);
  return s;
}

}  // namespace primgrasp::internal
