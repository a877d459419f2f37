#include "primgrasp/detector.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "segmentation/parallel.h"
#include "segmentation/segmentation.h"
#include "selection/selection.h"

namespace primgrasp {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

void add_time(std::vector<StageTiming>& timings, const std::string& stage, double ms) {
  for (StageTiming& t : timings) {
    if (t.stage == stage) {
      t.ms += ms;
      return;
    }
  }
  timings.push_back({stage, ms});
}

const nlohmann::json& plugin_config(const DeploymentConfig& config, const std::string& name) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  auto it = config.plugin_configs.find(name);
  return it == config.plugin_configs.end() ? kEmpty : it->second;
}

}  // namespace

struct Detector::Impl {
  DeploymentConfig config;
  std::vector<std::shared_ptr<Primitive>> primitives;   // in config order
  std::vector<std::pair<std::string, Band>> bands;      // same order
  std::shared_ptr<RobotAdapter> robot;

  // The candidates of selection.method compare: the band's primitive, then those whose bands
  // touch it (the bands tile [0, 1], so the neighbours end at its lo or start at its hi).
  std::vector<int> candidates(int chosen) const {
    std::vector<int> out{chosen};
    if (config.selection.method != SelectionOptions::Method::kCompare) return out;
    const Band& b = bands[static_cast<std::size_t>(chosen)].second;
    for (std::size_t i = 0; i < bands.size(); ++i) {
      if (static_cast<int>(i) == chosen) continue;
      if (bands[i].second.hi == b.lo || bands[i].second.lo == b.hi) {
        out.push_back(static_cast<int>(i));
      }
    }
    return out;
  }

  // selection.method compare (docs/primitives.md): fit each candidate on the whole cluster
  // (each plugin bounds its own cost: the in-tree fits run RANSAC and the refinement on a fixed
  // point budget), score it by the fraction of the cluster within fit_tolerance of its solid
  // (Primitive::surface_distances; -1 when the fit fails) and return the index into `cands` of
  // the winner: the band's primitive (cands[0]) unless another explains more than fit_margin
  // more, or the band's fit fails and another's does not. The fits (FitContext::for_comparison)
  // are kept in `fits`, one per candidate: the winner's is completed, not fitted twice. A
  // primitive without distances does not take part (and when it is the band's, its band
  // decides).
  int compare_fits(const Cluster& cluster, const std::vector<int>& cands,
                   const FitContext& context, DetectedObject& object,
                   std::vector<FitResult>& fits, std::vector<StageTiming>& timings) const {
    fits.assign(cands.size(), FitResult{});
    FitContext compared = context;
    compared.for_comparison = true;
    int best = 0;
    double best_explained = -1.0;
    for (std::size_t c = 0; c < cands.size(); ++c) {
      const Primitive& primitive = *primitives[static_cast<std::size_t>(cands[c])];
      auto t0 = Clock::now();
      fits[c] = primitive.fit(cluster, compared);
      add_time(timings, "fit_" + primitive.type(), ms_since(t0));
      t0 = Clock::now();
      double explained = -1.0;
      if (fits[c].status.ok()) {
        const std::vector<double> d = primitive.surface_distances(fits[c].model, cluster.points);
        if (d.size() != cluster.points.size()) {  // does not take part
          add_time(timings, "selection_compare", ms_since(t0));
          if (c == 0) break;
          continue;
        }
        const auto within = std::count_if(d.begin(), d.end(), [&](double v) {
          return v <= config.selection.fit_tolerance;
        });
        explained = static_cast<double>(within) / static_cast<double>(d.size());
      }
      object.explained.emplace_back(primitive.type(), explained);
      add_time(timings, "selection_compare", ms_since(t0));
      if (c == 0) {
        best_explained = explained;
      } else if (explained >= 0.0 &&
                 (best_explained < 0.0 ||
                  explained > best_explained + config.selection.fit_margin)) {
        best = static_cast<int>(c);
        best_explained = explained;
      }
    }
    return best;
  }

  // Steps 5 and 6 of the pipeline for one cluster (Sec. IV).
  void detect_object(const Cluster& cluster, DetectedObject& object,
                     std::vector<StageTiming>& timings) const {
    auto t0 = Clock::now();
    const internal::SurfaceVariation sv =
        internal::surface_variation(cluster.points, config.selection);
    add_time(timings, "selection", ms_since(t0));
    object.delta = sv.delta;
    if (!sv.status.ok()) {
      object.no_primitive_reason = "selection: " + sv.status.message;
      return;
    }
    const int chosen = internal::select_band(bands, sv.delta);
    if (chosen < 0) {
      object.no_primitive_reason = "no primitive claims delta " + std::to_string(sv.delta);
      return;
    }
    object.band = bands[static_cast<std::size_t>(chosen)].first;

    FitContext context;
    context.seed = config.support_plane.seed + static_cast<std::uint64_t>(cluster.id);
    int best = 0;  // index into `cands`; the band's primitive first
    const std::vector<int> cands = candidates(chosen);
    const Primitive* chosen_primitive = primitives[static_cast<std::size_t>(cands[0])].get();
    FitResult fit;
    if (cands.size() > 1) {
      std::vector<FitResult> fits;
      best = compare_fits(cluster, cands, context, object, fits, timings);
      chosen_primitive = primitives[static_cast<std::size_t>(cands[best])].get();
      fit = std::move(fits[static_cast<std::size_t>(best)]);
      if (fit.status.ok()) {  // what only the winner needs (Primitive::complete)
        t0 = Clock::now();
        fit.status = chosen_primitive->complete(fit.model, cluster, context);
        add_time(timings, "fit_" + chosen_primitive->type(), ms_since(t0));
      }
    } else {
      t0 = Clock::now();
      fit = chosen_primitive->fit(cluster, context);
      add_time(timings, "fit_" + chosen_primitive->type(), ms_since(t0));
    }
    const Primitive& primitive = *chosen_primitive;
    if (!fit.status.ok()) {
      object.no_primitive_reason = primitive.type() + " fit failed (" +
                                   to_string(fit.status.code) + "): " + fit.status.message;
      return;
    }

    t0 = Clock::now();
    object.grasps = primitive.grasp_strategy().generate(fit.model, cluster, *robot);
    add_time(timings, "grasps", ms_since(t0));
    object.primitive = std::move(fit.model);
  }
};

Detector::Detector(const DeploymentConfig& config, const PluginRegistry& registry)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  for (const std::string& name : config.primitives) {
    std::shared_ptr<Primitive> p = registry.create_primitive(name, plugin_config(config, name));
    impl_->bands.emplace_back(name, p->band());
    impl_->primitives.push_back(std::move(p));
  }
  if (!impl_->bands.empty()) internal::check_bands(impl_->bands);  // Table I: a tiling of [0, 1]
  impl_->robot = registry.create_robot_adapter(config.robot, plugin_config(config, config.robot));
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

const DeploymentConfig& Detector::config() const { return impl_->config; }

Detection Detector::detect(const PointCloud& cloud, const std::string& source_path) const {
  const auto t_start = Clock::now();
  Detection detection;
  detection.input.path = source_path;
  detection.input.points = cloud.size();
  detection.input.organized = cloud.organized();
  detection.input.width = cloud.width;
  detection.input.height = cloud.height;

  internal::SceneSegmentation scene = internal::segment_scene(cloud, impl_->config);
  detection.camera_to_base = scene.camera_to_base;
  detection.frame_source = scene.frame_source;
  detection.support_plane = std::move(scene.support_plane);
  detection.timing_ms = std::move(scene.timings);

  // One item per cluster, on config.threads threads (default 1: in order on this thread);
  // each object keeps its own stage times, summed in object order below.
  detection.objects.resize(scene.clusters.size());
  std::vector<std::vector<StageTiming>> object_timings(scene.clusters.size());
  internal::parallel_for(scene.clusters.size(), impl_->config.threads, [&](std::size_t k) {
    const Cluster& cluster = scene.clusters[k];
    DetectedObject& object = detection.objects[k];
    object.id = cluster.id;
    object.indices = cluster.indices;
    object.num_points = cluster.points.size();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : cluster.points) sum += p;
    if (!cluster.points.empty()) object.centroid = sum / static_cast<double>(cluster.points.size());
    if (impl_->primitives.empty()) {
      object.no_primitive_reason = "no primitive plugin configured";
    } else {
      impl_->detect_object(cluster, object, object_timings[k]);
    }
  });
  for (const std::vector<StageTiming>& timings : object_timings) {
    for (const StageTiming& t : timings) add_time(detection.timing_ms, t.stage, t.ms);
  }
  detection.total_ms = ms_since(t_start);
  return detection;
}

}  // namespace primgrasp
