#include "segmentation/segmentation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "clustering/clustering.h"
#include "filtering/filtering.h"
#include "frame/frame.h"
#include "primgrasp/error.h"
#include "primgrasp/thread_scratch.h"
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

// The segmenter's clusters of `candidates` into `clusters`; its exceptions become PluginError.
void run_segmenter(const Segmenter& segmenter, const SegmenterInput& input,
                   std::vector<std::vector<int>>& clusters) {
  try {
    segmenter.segment(input, clusters);
  } catch (const std::exception& e) {
    throw PluginError("segmenter plugin '" + segmenter.name() + "' failed: " + e.what());
  } catch (...) {
    throw PluginError("segmenter plugin '" + segmenter.name() + "' threw a non-standard exception");
  }
}

}  // namespace

void finish_clusters(std::size_t num_points, const std::vector<int>& candidates,
                     const ClusteringOptions& options, const std::string& segmenter,
                     std::vector<std::vector<int>>& clusters, std::vector<std::vector<int>>& kept) {
  struct Scratch {
    std::vector<unsigned char> state;  // per point: 0 not a candidate, 1 free, 2 taken
    std::vector<std::size_t> order;    // the kept clusters by rank
  };
  std::vector<unsigned char>& state = thread_scratch<Scratch>().state;
  state.assign(num_points, 0);
  for (int i : candidates) state[static_cast<std::size_t>(i)] = 1;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c]) {
      const bool inside = i >= 0 && static_cast<std::size_t>(i) < num_points;
      if (inside && state[static_cast<std::size_t>(i)] == 1) {
        state[static_cast<std::size_t>(i)] = 2;
        continue;
      }
      throw PluginError("segmenter plugin '" + segmenter + "': cluster " + std::to_string(c) +
                        " holds index " + std::to_string(i) +
                        (inside && state[static_cast<std::size_t>(i)] == 2
                             ? ", which is in an earlier cluster too"
                             : ", which is not a candidate point") +
                        " (primgrasp/segmenter.h)");
    }
  }
  // The kept clusters ranked by size (ties: lowest index first), then copied into `kept` by
  // rank: both lists keep their buffers, so a frame like the last one allocates nothing.
  std::vector<std::size_t>& order = thread_scratch<Scratch>().order;
  order.clear();
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    std::vector<int>& v = clusters[c];
    const long size = static_cast<long>(v.size());
    if (size < options.min_points || size > options.max_points) continue;
    if (!std::is_sorted(v.begin(), v.end())) std::sort(v.begin(), v.end());
    order.push_back(c);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const std::vector<int>&va = clusters[a], &vb = clusters[b];
    return va.size() > vb.size() || (va.size() == vb.size() && va.front() < vb.front());
  });
  kept.resize(order.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    const std::vector<int>& c = clusters[order[r]];
    kept[r].assign(c.begin(), c.end());
  }
}

void segment_prefix(const PointCloud& cloud, const DeploymentConfig& config,
                    const Segmenter& segmenter, ScenePrefix& out, const FrameOptions* frame) {
  out.scene = SceneSegmentation{};  // what the last frame left (its parts moved to the output)
  SceneSegmentation& s = out.scene;
  auto t0 = Clock::now();
  validate(cloud);
  // validate, support_plane, frame, clustering, outlier_removal, smoothing, and the detector's
  // per-object stages after them (selection, selection_compare, grasps, a fit_* per primitive)
  s.timings.reserve(16);
  s.timings.push_back({"validate", ms_since(t0)});

  t0 = Clock::now();
  SupportPlaneResult plane =
      find_support_plane(cloud, config.support_plane, config.workspace.max.z());
  s.timings.push_back({"support_plane", ms_since(t0)});
  if (!plane.plane.found &&
      config.support_plane.requirement == SupportPlaneOptions::Requirement::kRequired) {
    throw InputError("no support plane (support_plane.requirement is required): " + plane.reason);
  }
  s.support_plane = std::move(plane.plane);

  t0 = Clock::now();
  const FrameResult base = compute_frame(s.support_plane, frame ? *frame : config.frame);
  s.camera_to_base = base.camera_to_base;
  s.frame_source = base.source;
  s.timings.push_back({"frame", ms_since(t0)});

  t0 = Clock::now();
  struct WorkspaceScratch {
    std::vector<int> candidates;  // reused across frames
  };
  std::vector<int>& candidates = thread_scratch<WorkspaceScratch>().candidates;
  workspace_points(cloud, s.camera_to_base, s.support_plane, config.workspace, candidates);
  const SegmenterInput input{cloud, candidates, s.support_plane, s.camera_to_base,
                             config.clustering.tolerance};
  run_segmenter(segmenter, input, out.segmented);
  finish_clusters(cloud.size(), candidates, config.clustering, segmenter.name(), out.segmented,
                  out.raw);
  s.timings.push_back({"clustering", ms_since(t0)});
}

ScenePrefix segment_prefix(const PointCloud& cloud, const DeploymentConfig& config,
                           const Segmenter& segmenter) {
  ScenePrefix out;
  segment_prefix(cloud, config, segmenter, out);
  return out;
}

// Outlier removal and MLS run as two filter_cluster passes so that each stage reports its own
// cost: the first with smoothing off (cheap), the second with outlier removal off. Their
// buffers are kept per thread (docs/architecture.md, "Buffers across frames").
void filter_raw_cluster(const PointCloud& cloud, const ScenePrefix& prefix, std::size_t k,
                        const DeploymentConfig& config, Cluster& out, double& ms_outliers,
                        double& ms_smoothing) {
  struct Scratch {
    std::vector<Eigen::Vector3d> pts;  // the raw cluster in the base frame
    FilteredCluster kept;              // after outlier removal
  };
  Scratch& s = thread_scratch<Scratch>();
  const Eigen::Matrix4d& base = prefix.scene.camera_to_base;
  const Eigen::Matrix3d r = base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = base.topRightCorner<3, 1>();
  const Eigen::Vector3d& viewpoint = t;  // camera origin in the base frame
  SmoothingOptions no_smoothing = config.smoothing;
  no_smoothing.enabled = false;
  OutlierRemovalOptions no_outliers = config.outlier_removal;
  no_outliers.enabled = false;
  const std::vector<int>& idx = prefix.raw[k];
  std::vector<Eigen::Vector3d>& pts = s.pts;
  pts.clear();
  for (int i : idx) pts.push_back(r * cloud.points[i].cast<double>() + t);
  auto t1 = Clock::now();
  filter_cluster(pts, idx, config.outlier_removal, no_smoothing, viewpoint, s.kept);
  ms_outliers = ms_since(t1);
  t1 = Clock::now();
  filter_cluster(s.kept.points, s.kept.indices, no_outliers, config.smoothing, viewpoint, out);
  ms_smoothing = ms_since(t1);
}

Cluster filter_raw_cluster(const PointCloud& cloud, const ScenePrefix& prefix, std::size_t k,
                           const DeploymentConfig& config, double& ms_outliers,
                           double& ms_smoothing) {
  Cluster c;
  filter_raw_cluster(cloud, prefix, k, config, c, ms_outliers, ms_smoothing);
  return c;
}

void cluster_order(const std::vector<Cluster>& filtered, std::vector<std::size_t>& order) {
  order.clear();
  for (std::size_t k = 0; k < filtered.size(); ++k) {
    if (!filtered[k].points.empty()) order.push_back(k);
  }
  // Ties by index, as a stable sort of the ascending indices would leave them (std::sort: no
  // temporary buffer).
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const std::size_t na = filtered[a].points.size(), nb = filtered[b].points.size();
    return na > nb || (na == nb && a < b);
  });
}

std::vector<std::size_t> cluster_order(const std::vector<Cluster>& filtered) {
  std::vector<std::size_t> order;
  cluster_order(filtered, order);
  return order;
}

void add_filter_timings(SceneSegmentation& scene, const std::vector<double>& ms_outliers,
                        const std::vector<double>& ms_smoothing) {
  double outliers = 0.0, smoothing = 0.0;  // with threads > 1: the sum over the threads
  for (std::size_t k = 0; k < ms_outliers.size(); ++k) {
    outliers += ms_outliers[k];
    smoothing += ms_smoothing[k];
  }
  scene.timings.push_back({"outlier_removal", outliers});
  scene.timings.push_back({"smoothing", smoothing});
}

SceneSegmentation finish_segmentation(ScenePrefix&& prefix, std::vector<Cluster>&& filtered,
                                      const std::vector<std::size_t>& order,
                                      const std::vector<double>& ms_outliers,
                                      const std::vector<double>& ms_smoothing) {
  SceneSegmentation s = std::move(prefix.scene);
  add_filter_timings(s, ms_outliers, ms_smoothing);
  s.clusters.clear();
  s.clusters.reserve(order.size());
  for (std::size_t k : order) {
    s.clusters.push_back(std::move(filtered[k]));
    s.clusters.back().id = static_cast<int>(s.clusters.size() - 1);
  }
  return s;
}

SceneSegmentation segment_scene(const PointCloud& cloud, const DeploymentConfig& config,
                                const Segmenter& segmenter) {
  ScenePrefix prefix = segment_prefix(cloud, config, segmenter);
  const std::size_t n = prefix.raw.size();
  std::vector<Cluster> filtered(n);
  std::vector<double> ms_outliers(n, 0.0), ms_smoothing(n, 0.0);
  parallel_for(n, config.threads, [&](std::size_t k) {
    filtered[k] = filter_raw_cluster(cloud, prefix, k, config, ms_outliers[k], ms_smoothing[k]);
  });
  const std::vector<std::size_t> order = cluster_order(filtered);
  return finish_segmentation(std::move(prefix), std::move(filtered), order, ms_outliers,
                             ms_smoothing);
}

}  // namespace primgrasp::internal
