// One benchmark per pipeline stage, through the stage functions of core/src (internal headers)
// and the public plugin interfaces. Each stage's input is prepared once, outside the timing, by
// running the stages before it on the same scene -- the same chain as segment_scene().
#include <cstdio>
#include <map>
#include <memory>

#include "bench_common.h"
#include "clustering/clustering.h"
#include "filtering/filtering.h"
#include "frame/frame.h"
#include "primgrasp/io.h"
#include "primgrasp/output.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/segmenter.h"
#include "scenes.h"
#include "segmentation/segmentation.h"
#include "selection/selection.h"
#include "support_plane/support_plane.h"

namespace bench {
namespace {

struct RawCluster {
  std::vector<Eigen::Vector3d> points;  // base frame
  std::vector<int> indices;
};

// Everything a stage needs, computed once per scene.
struct StageInputs {
  std::shared_ptr<const primgrasp::PointCloud> cloud;
  primgrasp::internal::SupportPlaneResult plane;
  primgrasp::internal::FrameResult frame;
  std::vector<int> candidates;
  std::vector<RawCluster> raw;                             // before outlier removal
  std::vector<primgrasp::internal::FilteredCluster> kept;  // after outlier removal, before MLS
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
  std::vector<primgrasp::Cluster> clusters;  // segment_scene's output
  std::vector<int> chosen;                   // per cluster: primitive index, -1 none
  std::vector<std::optional<primgrasp::PrimitiveModel>> models;  // per cluster, when fitted
  primgrasp::Detection detection;                                // for the JSON output stage
};

struct Plugins {
  std::vector<std::shared_ptr<primgrasp::Primitive>> primitives;
  std::vector<std::pair<std::string, primgrasp::Band>> bands;
  std::shared_ptr<primgrasp::RobotAdapter> robot;
  std::shared_ptr<primgrasp::Segmenter> segmenter;  // the config's
  // Every segmenter plugin on the search path, with its schema's defaults, for bm_segmenter.
  std::vector<std::shared_ptr<primgrasp::Segmenter>> segmenters;
};

const nlohmann::json& subtree(const std::string& name) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  const auto& m = env().config.plugin_configs;
  auto it = m.find(name);
  return it == m.end() ? kEmpty : it->second;
}

const Plugins& plugins() {
  static const Plugins p = [] {
    Plugins out;
    Env& e = env();
    for (const std::string& name : e.config.primitives) {
      out.primitives.push_back(e.registry.create_primitive(name, subtree(name)));
      out.bands.emplace_back(name, out.primitives.back()->band());
    }
    out.robot = e.registry.create_robot_adapter(e.config.robot, subtree(e.config.robot));
    out.segmenter = e.registry.create_segmenter(e.config.segmenter, subtree(e.config.segmenter));
    for (const primgrasp::PluginInfo& info : e.registry.list().found) {
      if (info.kind != primgrasp::PluginKind::kSegmenter) continue;
      out.segmenters.push_back(e.registry.create_segmenter(info.name, nlohmann::json::object()));
    }
    return out;
  }();
  return p;
}

const StageInputs& inputs(const SceneSpec& spec) {
  static std::map<std::string, std::unique_ptr<StageInputs>> cache;
  auto it = cache.find(spec.name);
  if (it != cache.end()) return *it->second;
  namespace pi = primgrasp::internal;
  const primgrasp::DeploymentConfig& c = env().config;
  auto in = std::make_unique<StageInputs>();
  in->cloud = load_scene(spec);
  const primgrasp::PointCloud& cloud = *in->cloud;
  in->plane = pi::find_support_plane(cloud, c.support_plane, c.workspace.max.z());
  in->frame = pi::compute_frame(in->plane.plane, c.frame);
  in->candidates =
      pi::workspace_points(cloud, in->frame.camera_to_base, in->plane.plane, c.workspace);
  const Eigen::Matrix3d r = in->frame.camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = in->frame.camera_to_base.topRightCorner<3, 1>();
  in->viewpoint = t;
  primgrasp::SmoothingOptions no_smoothing = c.smoothing;
  no_smoothing.enabled = false;
  std::vector<std::vector<int>> segmented, clusters;
  const primgrasp::SegmenterInput seg_in{cloud, in->candidates, in->plane.plane,
                                         in->frame.camera_to_base, c.clustering.tolerance};
  plugins().segmenter->segment(seg_in, segmented);
  pi::finish_clusters(cloud.size(), in->candidates, c.clustering, c.segmenter, segmented, clusters);
  for (const std::vector<int>& idx : clusters) {
    RawCluster rc;
    rc.indices = idx;
    for (int i : idx) rc.points.push_back(r * cloud.points[i].cast<double>() + t);
    in->kept.push_back(
        pi::filter_cluster(rc.points, rc.indices, c.outlier_removal, no_smoothing, in->viewpoint));
    in->raw.push_back(std::move(rc));
  }
  in->clusters = pi::segment_scene(cloud, c, *plugins().segmenter).clusters;
  const Plugins& p = plugins();
  for (const primgrasp::Cluster& cl : in->clusters) {
    const pi::SurfaceVariation sv = pi::surface_variation(cl.points, c.selection);
    const int k = sv.status.ok() ? pi::select_band(p.bands, sv.delta) : -1;
    in->chosen.push_back(k);
    std::optional<primgrasp::PrimitiveModel> model;
    if (k >= 0) {
      primgrasp::FitContext ctx;
      ctx.seed = c.support_plane.seed + static_cast<std::uint64_t>(cl.id);
      primgrasp::FitResult fit = p.primitives[static_cast<std::size_t>(k)]->fit(cl, ctx);
      if (fit.status.ok()) model = std::move(fit.model);
    }
    in->models.push_back(std::move(model));
  }
  in->detection = env().detector->detect(cloud);
  return *cache.emplace(spec.name, std::move(in)).first->second;
}

void bm_load(benchmark::State& state, const SceneSpec* spec) {
  for (auto _ : state) {
    primgrasp::PointCloud cloud = primgrasp::load_cloud(spec->path);
    benchmark::DoNotOptimize(cloud);
  }
}

// segment_scene: validation, plane, frame, clustering, outlier removal, MLS chained (Sec. III).
void bm_segment(benchmark::State& state, const SceneSpec* spec) {
  const auto cloud = load_scene(*spec);
  for (auto _ : state) {
    auto s = primgrasp::internal::segment_scene(*cloud, env().config, *plugins().segmenter);
    benchmark::DoNotOptimize(s);
  }
}

void bm_support_plane(benchmark::State& state, const SceneSpec* spec) {
  const auto cloud = load_scene(*spec);
  for (auto _ : state) {
    auto plane = primgrasp::internal::find_support_plane(*cloud, env().config.support_plane,
                                                         env().config.workspace.max.z());
    benchmark::DoNotOptimize(plane);
  }
}

void bm_frame(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  for (auto _ : state) {
    auto frame = primgrasp::internal::compute_frame(in.plane.plane, env().config.frame);
    benchmark::DoNotOptimize(frame);
  }
}

// The points above the plane in the workspace, then the config's segmenter and the core's
// checks, size limits and ordering of its clusters.
void bm_clustering(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  const primgrasp::DeploymentConfig& c = env().config;
  std::vector<std::vector<int>> segmented, clusters;
  for (auto _ : state) {
    auto candidates = primgrasp::internal::workspace_points(*in.cloud, in.frame.camera_to_base,
                                                            in.plane.plane, c.workspace);
    const primgrasp::SegmenterInput seg_in{*in.cloud, candidates, in.plane.plane,
                                           in.frame.camera_to_base, c.clustering.tolerance};
    plugins().segmenter->segment(seg_in, segmented);
    primgrasp::internal::finish_clusters(in.cloud->size(), candidates, c.clustering, c.segmenter,
                                         segmented, clusters);
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["candidates"] = static_cast<double>(in.candidates.size());
  state.counters["clusters"] = static_cast<double>(in.raw.size());
}

// One segmenter plugin's segment() alone on the scene's candidates (its defaults), one thread:
// the segmenters side by side in the same run.
void bm_segmenter(benchmark::State& state, const SceneSpec* spec, std::size_t k) {
  const StageInputs& in = inputs(*spec);
  const primgrasp::Segmenter& seg = *plugins().segmenters[k];
  const primgrasp::SegmenterInput seg_in{*in.cloud, in.candidates, in.plane.plane,
                                         in.frame.camera_to_base,
                                         env().config.clustering.tolerance};
  std::vector<std::vector<int>> clusters;
  for (auto _ : state) {
    seg.segment(seg_in, clusters);
    benchmark::DoNotOptimize(clusters);
  }
  state.counters["candidates"] = static_cast<double>(in.candidates.size());
  state.counters["clusters"] = static_cast<double>(clusters.size());
}

// Radius outlier removal of every cluster (filter_cluster with smoothing off).
void bm_outliers(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  primgrasp::SmoothingOptions off = env().config.smoothing;
  off.enabled = false;
  for (auto _ : state) {
    for (const RawCluster& rc : in.raw) {
      auto f = primgrasp::internal::filter_cluster(rc.points, rc.indices,
                                                   env().config.outlier_removal, off, in.viewpoint);
      benchmark::DoNotOptimize(f);
    }
  }
}

// MLS of every cluster's outlier-free points (filter_cluster with outlier removal off).
void bm_mls(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  primgrasp::OutlierRemovalOptions off = env().config.outlier_removal;
  off.enabled = false;
  std::size_t points = 0;
  for (const auto& k : in.kept) points += k.points.size();
  for (auto _ : state) {
    for (const auto& k : in.kept) {
      auto f = primgrasp::internal::filter_cluster(k.points, k.indices, off, env().config.smoothing,
                                                   in.viewpoint);
      benchmark::DoNotOptimize(f);
    }
  }
  state.counters["points"] = static_cast<double>(points);
}

// Surface variation and Delta (Eqs. 1-5) of every cluster.
void bm_selection(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  for (auto _ : state) {
    for (const primgrasp::Cluster& cl : in.clusters) {
      auto sv = primgrasp::internal::surface_variation(cl.points, env().config.selection);
      benchmark::DoNotOptimize(sv);
    }
  }
}

// The fit of primitive `k` on every cluster whose Delta selects it (Sec. IV-B).
void bm_fit(benchmark::State& state, const SceneSpec* spec, std::size_t k) {
  const StageInputs& in = inputs(*spec);
  const primgrasp::Primitive& primitive = *plugins().primitives[k];
  int fits = 0;
  for (auto _ : state) {
    fits = 0;
    for (std::size_t i = 0; i < in.clusters.size(); ++i) {
      if (in.chosen[i] != static_cast<int>(k)) continue;
      primgrasp::FitContext ctx;
      ctx.seed = env().config.support_plane.seed + static_cast<std::uint64_t>(in.clusters[i].id);
      auto fit = primitive.fit(in.clusters[i], ctx);
      fits += fit.status.ok() ? 1 : 0;
      benchmark::DoNotOptimize(fit);
    }
  }
  state.counters["clusters"] =
      static_cast<double>(std::count(in.chosen.begin(), in.chosen.end(), static_cast<int>(k)));
  state.counters["fitted"] = fits;
}

// Grasp generation (the configured strategies, Tables II-IV by default, with the robot adapter)
// for every fitted model of primitive k.
void bm_grasps(benchmark::State& state, const SceneSpec* spec, std::size_t k) {
  const StageInputs& in = inputs(*spec);
  std::size_t grasps = 0;
  for (auto _ : state) {
    grasps = 0;
    for (std::size_t i = 0; i < in.clusters.size(); ++i) {
      if (in.chosen[i] != static_cast<int>(k) || !in.models[i]) continue;
      auto g = env().detector->grasps(*in.models[i], in.clusters[i]).grasps;
      grasps += g.size();
      benchmark::DoNotOptimize(g);
    }
  }
  state.counters["grasps"] = static_cast<double>(grasps);
}

// Detection -> JSON text, with the per-object indices (what `primgrasp detect` writes).
void bm_json(benchmark::State& state, const SceneSpec* spec) {
  const StageInputs& in = inputs(*spec);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::string text = primgrasp::detection_to_json(in.detection, true).dump(2);
    bytes = text.size();
    benchmark::DoNotOptimize(text);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

}  // namespace

void register_stage_benchmarks() {
  const Plugins& p = plugins();
  for (const char* name : {"mug", "synth_1obj", "synth_5obj"}) {
    const SceneSpec* spec = find_scene(name);
    if (!spec || !scene_available(*spec)) continue;  // the message came from the e2e list
    const std::string n = name;
    auto reg = [&](const std::string& stage, auto fn, auto... args) {
      configure(
          benchmark::RegisterBenchmark(("stage/" + stage + "/" + n).c_str(), fn, spec, args...),
          false);
    };
    if (spec->kind == SceneKind::kReal) reg("load", bm_load);
    reg("segment_scene", bm_segment);
    reg("support_plane", bm_support_plane);
    reg("frame", bm_frame);
    reg("clustering", bm_clustering);
    for (std::size_t k = 0; k < p.segmenters.size(); ++k) {
      reg("segmenter_" + p.segmenters[k]->name(), bm_segmenter, k);
    }
    reg("outlier_removal", bm_outliers);
    reg("mls", bm_mls);
    reg("selection", bm_selection);
    for (std::size_t k = 0; k < p.primitives.size(); ++k) {
      reg("fit_" + p.primitives[k]->type(), bm_fit, k);
      reg("grasps_" + p.primitives[k]->type(), bm_grasps, k);
    }
    reg("json_output", bm_json);
  }
}

}  // namespace bench
