#include "primgrasp/detector.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include "primgrasp/error.h"
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/segmenter.h"
#include "primgrasp/thread_scratch.h"
#include "collision/collision.h"
#include "detector/detection_log.h"
#include "detector/provenance.h"
#include "detector/task_queue.h"
#include "segmentation/pcl_console.h"
#include "segmentation/segmentation.h"
#include "selection/selection.h"

namespace primgrasp {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// An object's stage time while the frame runs: the name a view of a literal or of
// Impl::fit_stage, so that recording it allocates nothing; only the output's StageTiming owns
// a string.
struct ObjectStageTime {
  std::string_view stage;
  double ms;
};

// Adds `ms` to the entry named `stage`, or appends one: a string_view, so a name is turned
// into a std::string only when it is new in an output's `timings`.
template <typename Timing>
void add_time(std::vector<Timing>& timings, std::string_view stage, double ms) {
  for (Timing& t : timings) {
    if (t.stage == stage) {
      t.ms += ms;
      return;
    }
  }
  using Name = decltype(Timing::stage);  // std::string or std::string_view
  timings.push_back({Name(stage), ms});
}

const nlohmann::json& plugin_config(const DeploymentConfig& config, const std::string& name) {
  static const nlohmann::json kEmpty = nlohmann::json::object();
  auto it = config.plugin_configs.find(name);
  return it == config.plugin_configs.end() ? kEmpty : it->second;
}

}  // namespace

struct Detector::Impl {
  DeploymentConfig config;
  std::vector<std::shared_ptr<Primitive>> primitives;  // in config order
  std::vector<std::pair<std::string, Band>> bands;     // same order
  std::vector<std::string> fit_stage;                  // same order: "fit_" + type
  // Per primitive type, its grasp strategies in config order, with their plugin names.
  std::map<std::string, std::vector<std::pair<std::string, std::shared_ptr<GraspStrategy>>>>
      strategies;
  std::shared_ptr<RobotAdapter> robot;
  std::shared_ptr<Segmenter> segmenter;
  std::shared_ptr<const Provenance> provenance;  // given to every Detection

  // The candidates of selection.method compare: the band's primitive, then those whose bands
  // touch it (the bands tile [0, 1], so the neighbours end at its lo or start at its hi).
  void candidates(int chosen, std::vector<int>& out) const {
    out.assign(1, chosen);
    if (config.selection.method != SelectionOptions::Method::kCompare) return;
    const Band& b = bands[static_cast<std::size_t>(chosen)].second;
    for (std::size_t i = 0; i < bands.size(); ++i) {
      if (static_cast<int>(i) == chosen) continue;
      if (bands[i].second.hi == b.lo || bands[i].second.lo == b.hi) {
        out.push_back(static_cast<int>(i));
      }
    }
  }

  // Phase B's schedule only (never its results): per primitive, the highest fit time per
  // cluster point among the compared fits of the last frame that had any (0: not seen yet), so
  // that the items expected to take longest start first. A compared fit that fails runs its
  // whole RANSAC budget and is the slowest item by far (a cylinder on a ball: 39 ms of a
  // 115 ms frame), so which primitive it is tells more than the cluster's size. Guarded:
  // detect() is const and may run on several threads.
  mutable std::mutex cost_mutex;
  mutable std::vector<double> ms_per_point;

  // With threads > 1, the helper threads, kept from frame to frame so that their buffers are
  // (docs/architecture.md, "Buffers across frames"); started by the first frame that needs
  // them. One frame uses them at a time: a detect() that finds them busy (another thread's
  // frame on the same detector) starts threads of its own for its frame, as before.
  mutable std::mutex pool_mutex;
  mutable std::unique_ptr<internal::WorkerPool> pool;

  // One fit of selection.method compare's candidates, or the band's only fit: the work item of
  // the detector's phase B (below), independent of every other.
  struct FitItem {
    FitResult fit;
    double explained = -1.0;  // compare: the fraction within fit_tolerance; -1: fit failed
    bool takes_part = true;   // compare: false when the primitive gives no distances
    double fit_ms = 0.0, compare_ms = 0.0;
    std::exception_ptr error;  // rethrown in phase C where the serial loop would have met it
    // A fresh item but for `fit`, which Primitive::fit_into writes over (kept from frame to
    // frame).
    void reset() {
      FitItem fresh;
      fresh.fit = std::move(fit);
      *this = std::move(fresh);
    }
  };

  // selection.method compare (docs/primitives.md): fit each candidate on the whole cluster
  // (each plugin bounds its own cost: the in-tree fits run RANSAC and the refinement on a fixed
  // point budget) and score it by the fraction of the cluster within fit_tolerance of its solid
  // (Primitive::surface_distances; -1 when the fit fails). `compared` sets
  // FitContext::for_comparison: the winner's fit is completed later, not fitted twice.
  void run_fit(const Cluster& cluster, const Primitive& primitive, const FitContext& context,
               bool compared, FitItem& item) const {
    try {
      FitContext ctx = context;
      ctx.for_comparison = compared;
      auto t0 = Clock::now();
      primitive.fit_into(cluster, ctx, item.fit);  // over the slot's earlier fit, its buffers
      item.fit_ms = ms_since(t0);
      if (!compared) return;
      t0 = Clock::now();
      if (item.fit.status.ok()) {
        struct Distances {
          std::vector<double> d;  // this thread's, kept from fit to fit
        };
        std::vector<double>& d = thread_scratch<Distances>().d;
        primitive.surface_distances_into(item.fit.model, cluster.points, d);
        if (d.size() != cluster.points.size()) {  // does not take part
          item.takes_part = false;
        } else {
          const auto within = std::count_if(
              d.begin(), d.end(), [&](double v) { return v <= config.selection.fit_tolerance; });
          item.explained = static_cast<double>(within) / static_cast<double>(d.size());
        }
      }
      item.compare_ms = ms_since(t0);
    } catch (...) {
      item.error = std::current_exception();
    }
  }

  // The decision of selection.method compare over the candidates' fit items, in candidate
  // order as if they had been fitted one after another: the winner is the band's primitive
  // (cands[0]) unless another explains more than fit_margin more, or the band's fit fails and
  // another's does not. A primitive without distances does not take part (and when it is the
  // band's, its band decides and the later candidates count as not run). Returns the index into
  // `cands` of the winner; fills object.explained and the stage times in that order.
  int decide(const std::vector<int>& cands, std::vector<FitItem>& items, DetectedObject& object,
             std::vector<ObjectStageTime>& timings) const {
    int best = 0;
    double best_explained = -1.0;
    object.explained.reserve(cands.size());
    for (std::size_t c = 0; c < cands.size(); ++c) {
      FitItem& item = items[c];
      if (item.error) std::rethrow_exception(item.error);
      const std::size_t prim = static_cast<std::size_t>(cands[c]);
      const std::string& type = primitives[prim]->type();
      add_time(timings, fit_stage[prim], item.fit_ms);
      if (!item.takes_part) {
        add_time(timings, "selection_compare", item.compare_ms);
        if (c == 0) break;
        continue;
      }
      object.explained.emplace_back(type, item.explained);
      add_time(timings, "selection_compare", item.compare_ms);
      if (c == 0) {
        best_explained = item.explained;
      } else if (item.explained >= 0.0 &&
                 (best_explained < 0.0 ||
                  item.explained > best_explained + config.selection.fit_margin)) {
        best = static_cast<int>(c);
        best_explained = item.explained;
      }
    }
    return best;
  }

  // The model's index parameters (ParamType::kIndices), into the cluster's points as the fit
  // returns them, made indices into the input cloud, as the object's own indices are; one
  // outside the cluster becomes NaN (a plugin's bug, not data).
  static void to_input_indices(const Cluster& cluster, PrimitiveModel& model) {
    for (NamedParam& p : model.params) {
      if (p.type != ParamType::kIndices) continue;
      for (double& v : p.values) {
        const bool inside = v >= 0.0 && v < static_cast<double>(cluster.indices.size());
        v = inside ? cluster.indices[static_cast<std::size_t>(v)] : kNaN;
      }
    }
  }

  // Phase C for one object, once all its fit items are done: the decision (compare), the
  // winner's completion (Primitive::complete) and the grasps (Sec. IV-B).
  void finish_object(const Cluster& cluster, const std::vector<int>& cands,
                     const FitContext& context, std::vector<FitItem>& items, DetectedObject& object,
                     std::vector<ObjectStageTime>& timings) const {
    int best = 0;
    if (cands.size() > 1) {
      best = decide(cands, items, object, timings);
    } else if (items[0].error) {
      std::rethrow_exception(items[0].error);
    }
    // The winner's slot itself: only a successful model moves into the output, so a fit that
    // fails every frame keeps its buffers (message, inliers) for the next.
    FitResult& fit = items[static_cast<std::size_t>(best)].fit;
    const Primitive& primitive = *primitives[static_cast<std::size_t>(cands[best])];
    if (cands.size() > 1 && fit.status.ok()) {  // what only the winner needs
      const auto t0 = Clock::now();
      fit.status = primitive.complete(fit.model, cluster, context);
      add_time(timings, fit_stage[static_cast<std::size_t>(cands[best])], ms_since(t0));
    } else if (cands.size() == 1) {
      add_time(timings, fit_stage[static_cast<std::size_t>(cands[best])], items[0].fit_ms);
    }
    if (!fit.status.ok()) {
      object.no_primitive_reason = primitive.type() + " fit failed (" + to_string(fit.status.code) +
                                   "): " + fit.status.message;
      return;
    }
    const auto t0 = Clock::now();
    GraspSet made = grasps(fit.model, cluster);
    object.grasps = std::move(made.grasps);
    object.missing_grasps = std::move(made.missing);
    add_time(timings, "grasps", ms_since(t0));
    to_input_indices(cluster, fit.model);
    object.primitive = std::move(fit.model);
  }

  // The strategies of `strategies` (config.h), created per configured primitive type; two
  // strategies of one type whose labels overlap are a ConfigError naming the type, both
  // strategies and the label. (load_config has checked the rest: every type listed.)
  void load_strategies(const PluginRegistry& registry) {
    std::map<std::string, std::shared_ptr<GraspStrategy>> made;  // one instance per plugin
    for (const auto& [type, names] : config.strategies) {
      const auto& p = config.primitives;
      if (std::find(p.begin(), p.end(), type) == p.end()) continue;  // no such objects
      std::map<std::string, std::string> owner;                      // label -> strategy
      for (const std::string& name : names) {
        std::shared_ptr<GraspStrategy>& s = made[name];
        if (!s) s = registry.create_grasp_strategy(name, plugin_config(config, name));
        for (const std::string& label : s->labels(type)) {
          const auto [at, fresh] = owner.emplace(label, name);
          if (!fresh) {
            throw ConfigError("`strategies." + type + "`: grasp strategies `" + at->second +
                              "` and `" + name + "` both make the group '" + label + "' for a " +
                              type + ", expected each group from one strategy, at " +
                              config.source);
          }
        }
        strategies[type].emplace_back(name, s);
      }
    }
  }

  // Each strategy of model.type in order, its grasps and missing groups named after it. One
  // strategy's set is returned as it made it (no copy, no allocation beyond its own).
  GraspSet grasps(const PrimitiveModel& model, const Cluster& cluster) const {
    GraspSet out;
    const auto it = strategies.find(model.type);
    if (it == strategies.end()) return out;
    for (const auto& [name, strategy] : it->second) {
      GraspSet made = strategy->generate(model, cluster, *robot);
      for (Grasp& g : made.grasps) g.strategy = name;
      for (MissingGrasp& m : made.missing) m.strategy = name;
      if (it->second.size() == 1) return made;
      out.grasps.insert(out.grasps.end(), std::make_move_iterator(made.grasps.begin()),
                        std::make_move_iterator(made.grasps.end()));
      out.missing.insert(out.missing.end(), std::make_move_iterator(made.missing.begin()),
                         std::make_move_iterator(made.missing.end()));
    }
    return out;
  }

  // One of detect()'s work items (below).
  struct WorkItem {
    enum Kind { kFilter, kVariation, kFit } kind;
    std::size_t a, b;  // kFilter, kVariation: raw cluster; kFit: object, candidate
  };

  // detect()'s per-frame bookkeeping, kept per calling thread from frame to frame
  // (docs/architecture.md, "Buffers across frames"): each frame resets what it uses, and a
  // buffer allocates again only when a frame has more clusters, objects or points than before.
  struct FrameScratch {
    internal::TaskQueue<WorkItem> queue{0};
    internal::ScenePrefix prefix;                       // the raw clusters' vectors reused
    std::vector<Cluster> filtered;                      // per raw cluster
    std::vector<internal::SurfaceVariation> variation;  // per raw cluster
    std::vector<double> ms_outliers, ms_smoothing, ms_selection;
    std::vector<std::exception_ptr> errors, object_errors;
    std::vector<std::atomic<int>> pending;  // grown only: atomics do not move
    std::vector<std::atomic<std::size_t>> remaining;
    std::vector<std::size_t> order, object_of;
    std::vector<std::vector<ObjectStageTime>> object_timings;
    std::vector<std::vector<int>> cands;
    std::vector<FitContext> contexts;
    std::vector<std::vector<FitItem>> items;
    std::vector<double> cost_rate, rate;
  };

  class FrameRun;
};

namespace {

// The first n of `slots`, which grows (never shrinks) to hold them.
template <typename T>
std::atomic<T>* atomic_slots(std::vector<std::atomic<T>>& slots, std::size_t n) {
  if (slots.size() < n) slots = std::vector<std::atomic<T>>(n);
  return slots.data();
}

}  // namespace

Detector::Detector(const DeploymentConfig& config, const PluginRegistry& registry)
    : impl_(std::make_unique<Impl>()) {
  internal::quiet_pcl_console();  // PCL would print RANSAC diagnostics to stderr (log.h)
  impl_->config = config;
  for (const std::string& name : config.primitives) {
    std::shared_ptr<Primitive> p = registry.create_primitive(name, plugin_config(config, name));
    impl_->bands.emplace_back(name, p->band());
    impl_->fit_stage.push_back("fit_" + p->type());
    impl_->primitives.push_back(std::move(p));
  }
  if (!impl_->bands.empty()) internal::check_bands(impl_->bands);  // Table I: a tiling of [0, 1]
  impl_->load_strategies(registry);
  impl_->robot = registry.create_robot_adapter(config.robot, plugin_config(config, config.robot));
  impl_->segmenter =
      registry.create_segmenter(config.segmenter, plugin_config(config, config.segmenter));
  impl_->provenance = internal::describe(config, registry, *impl_->robot);
}

Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

GraspSet Detector::grasps(const PrimitiveModel& model, const Cluster& cluster) const {
  return impl_->grasps(model, cluster);
}

const DeploymentConfig& Detector::config() const {
  return impl_->config;
}

// One frame of Detector::detect: its state in members, its steps in methods. The work items of the
// frame each run on one thread, every item writing its own slot, and the results are reduced in a
// fixed order, so the Detection does not depend on the thread count or the schedule
// (docs/architecture.md, Threads). After the serial segment_prefix (validation .. clustering):
//  A1. per raw cluster: outlier removal and MLS (filter). The last A1 to finish gives the objects
//      their ids (by filtered size, which needs every cluster's MLS) and their seeds (assign_ids);
//  A2. per raw cluster, after its A1: the surface variation and Delta (Eq. 1-5; vary);
//  B.  per (object, candidate primitive), once the object has its id and Delta: its band and
//      candidates are set (ready_object), then each candidate's fit and compare score is an item
//      (fit);
//  C.  per object, by the thread that finishes its last B item: the decision, completion and
//      grasps (Impl::finish_object).
// The items are taken by priority (TaskQueue): A1 then A2 (most points first), then B (the
// compared alternatives first, the longest expected first), so B starts as soon as an object is
// ready instead of after every cluster's surface variation.
class Detector::Impl::FrameRun {
 public:
  FrameRun(const Impl& im, const PointCloud& cloud, const std::string& source_path,
           const FrameOptions* frame)
      : im_(im), cloud_(cloud), frame_(frame), fs_(thread_scratch<FrameScratch>()) {
    detection_.provenance = im.provenance;
    detection_.input.path = source_path;
    detection_.input.points = cloud.size();
    detection_.input.organized = cloud.organized();
    detection_.input.width = cloud.width;
    detection_.input.height = cloud.height;
  }

  Detection run() {
    internal::segment_prefix(cloud_, im_.config, *im_.segmenter, fs_.prefix, frame_);
    start_clusters();
    start_objects();
    read_schedule();
    run_items();
    rethrow_errors();
    take_scene();
    write_schedule();
    sum_object_times();
    check_collisions();
    detection_.total_ms = ms_since(t_start_);
    internal::log_detection(detection_, num_raw_);
    return std::move(detection_);
  }

 private:
  using Item = WorkItem;
  // Priorities: A1 > A2 > B; within A by raw points, within B as in queue_fits.
  static constexpr double kA1 = 3e12, kA2 = 2e12, kAlternative = 1e12;

  // The per raw cluster slots (A1, A2) reset for this frame's clusters.
  void start_clusters() {
    num_raw_ = fs_.prefix.raw.size();
    fs_.filtered.resize(num_raw_);
    fs_.variation.resize(num_raw_);
    fs_.ms_outliers.assign(num_raw_, 0.0);
    fs_.ms_smoothing.assign(num_raw_, 0.0);
    fs_.ms_selection.assign(num_raw_, 0.0);
    fs_.errors.assign(num_raw_, nullptr);
    // Per raw cluster: 2 until its Delta and every object id are known; the one who brings it to 0
    // readies its object.
    pending_ = atomic_slots(fs_.pending, num_raw_);
    for (std::size_t r = 0; r < num_raw_; ++r) pending_[r] = 2;
    a1_left_ = num_raw_;
  }

  // Per object k, known once every A1 is done (assign_ids): its raw cluster, and raw -> object.
  void start_objects() {
    fs_.order.clear();
    fs_.object_of.assign(num_raw_, 0);
  }

  // B's order (never its results): the compared alternatives (c > 0) first -- the fits that tend to
  // fail and so run a RANSAC's whole iteration budget, the longest items -- among them the longest
  // expected (the last frame's time per point of that primitive times the cluster's points), then
  // by cluster size.
  void read_schedule() {
    {
      const std::lock_guard<std::mutex> lock(im_.cost_mutex);
      fs_.cost_rate.assign(im_.ms_per_point.begin(), im_.ms_per_point.end());
    }
    fs_.cost_rate.resize(im_.primitives.size(), 0.0);
  }

  // Every A1 queued, then the items run on `threads` threads: the detector's kept helpers when no
  // other frame holds them, else helpers of this frame's own.
  void run_items() {
    fs_.queue.reset(5 * num_raw_ + 1);  // A1, A2 and at most 3 fits per cluster
    for (std::size_t r = 0; r < num_raw_; ++r) {
      fs_.queue.add(kA1 + static_cast<double>(fs_.prefix.raw[r].size()), Item{Item::kFilter, r, 0});
    }
    const int threads = im_.config.threads;
    std::unique_lock<std::mutex> pool_lock;
    internal::WorkerPool* pool = nullptr;
    if (threads > 1) {
      pool_lock = std::unique_lock<std::mutex>(im_.pool_mutex, std::try_to_lock);
      if (pool_lock.owns_lock()) {
        if (!im_.pool) im_.pool = std::make_unique<internal::WorkerPool>();
        pool = im_.pool.get();
      }
    }
    fs_.queue.run(
        threads, [this](const Item& item) { execute(item); }, pool);
  }

  void execute(const Item& item) {
    switch (item.kind) {
      case Item::kFilter:
        filter(item.a);
        break;
      case Item::kVariation:
        vary(item.a);
        break;
      case Item::kFit:
        fit(item.a, item.b);
        break;
    }
  }

  // A1: raw cluster r's outlier removal and MLS; then its A2, or nothing to wait for.
  void filter(std::size_t r) {
    Cluster& filtered = fs_.filtered[r];
    try {
      internal::filter_raw_cluster(cloud_, fs_.prefix, r, im_.config, filtered, fs_.ms_outliers[r],
                                   fs_.ms_smoothing[r]);
    } catch (...) {
      fs_.errors[r] = std::current_exception();
      failed_a_ = true;
    }
    if (!failed_a_ && selects() && !filtered.points.empty()) {
      fs_.queue.add(kA2 + static_cast<double>(filtered.points.size()),
                    Item{Item::kVariation, r, 0});
    } else {
      pending_[r].fetch_sub(1,
                            std::memory_order_acq_rel);  // no Delta to wait for
    }
    if (a1_left_.fetch_sub(1, std::memory_order_acq_rel) == 1) assign_ids();
  }

  // A2: raw cluster r's surface variation and Delta.
  void vary(std::size_t r) {
    try {
      const auto t0 = Clock::now();
      internal::surface_variation(fs_.filtered[r].points, im_.config.selection, fs_.variation[r]);
      fs_.ms_selection[r] = ms_since(t0);
    } catch (...) {
      fs_.errors[r] = std::current_exception();
      failed_a_ = true;
    }
    condition_met(r);
  }

  // B: candidate c of object k, and C once it is the object's last.
  void fit(std::size_t k, std::size_t c) {
    const Cluster& cluster = fs_.filtered[fs_.order[k]];
    const std::vector<int>& cands = fs_.cands[k];
    const Primitive& primitive = *im_.primitives[static_cast<std::size_t>(cands[c])];
    im_.run_fit(cluster, primitive, fs_.contexts[k], cands.size() > 1, fs_.items[k][c]);
    if (remaining_[k].fetch_sub(1, std::memory_order_acq_rel) != 1) return;  // more to come
    try {
      im_.finish_object(cluster, cands, fs_.contexts[k], fs_.items[k], detection_.objects[k],
                        fs_.object_timings[k]);
    } catch (...) {
      fs_.object_errors[k] = std::current_exception();
    }
  }

  // The last A1: ids by filtered size (cluster_order drops the empty ones), the objects' slots.
  void assign_ids() {
    if (failed_a_) return;
    internal::cluster_order(fs_.filtered, fs_.order);
    const std::size_t n = fs_.order.size();
    detection_.objects.resize(n);
    fs_.object_timings.resize(n);
    for (std::vector<ObjectStageTime>& t : fs_.object_timings) t.clear();
    fs_.cands.resize(n);
    for (std::vector<int>& c : fs_.cands) c.clear();
    fs_.contexts.assign(n, FitContext{});
    fs_.items.resize(n);
    fs_.object_errors.assign(n, nullptr);
    remaining_ = atomic_slots(fs_.remaining, n);
    for (std::size_t k = 0; k < n; ++k) {
      fs_.filtered[fs_.order[k]].id = static_cast<int>(k);
      fs_.object_of[fs_.order[k]] = k;
    }
    for (std::size_t k = 0; k < n; ++k) condition_met(fs_.order[k]);
  }

  // One of raw cluster r's two conditions (its Delta, every object id) is met.
  void condition_met(std::size_t r) {
    if (pending_[r].fetch_sub(1, std::memory_order_acq_rel) == 1 && !failed_a_) {
      ready_object(fs_.object_of[r]);
    }
  }

  // Object k's output fields, band and candidates; called once, when its id and Delta are known.
  // Steps 5 and 6 of the pipeline (Sec. IV).
  void ready_object(std::size_t k) {
    const std::size_t r = fs_.order[k];
    const Cluster& cluster = fs_.filtered[r];
    DetectedObject& object = detection_.objects[k];
    object.id = cluster.id;
    object.indices = cluster.indices;
    object.num_points = cluster.points.size();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : cluster.points) sum += p;
    object.centroid = sum / static_cast<double>(cluster.points.size());
    if (!selects()) {
      object.no_primitive_reason = "no primitive plugin configured";
      return;
    }
    const internal::SurfaceVariation& sv = fs_.variation[r];
    add_time(fs_.object_timings[k], "selection", fs_.ms_selection[r]);
    object.delta = sv.delta;
    if (!sv.status.ok()) {
      object.no_primitive_reason = "selection: " + sv.status.message;
      return;
    }
    const int chosen = internal::select_band(im_.bands, sv.delta);
    if (chosen < 0) {
      object.no_primitive_reason = "no primitive claims delta " + std::to_string(sv.delta);
      return;
    }
    object.band = im_.bands[static_cast<std::size_t>(chosen)].first;
    fs_.contexts[k].seed = im_.config.support_plane.seed + static_cast<std::uint64_t>(cluster.id);
    im_.candidates(chosen, fs_.cands[k]);
    queue_fits(k);
  }

  // Object k's B items. Each slot's fit is written over by fit_into, its buffers reused; the rest
  // starts anew.
  void queue_fits(std::size_t k) {
    const std::vector<int>& cands = fs_.cands[k];
    fs_.items[k].resize(cands.size());
    for (FitItem& item : fs_.items[k]) item.reset();
    remaining_[k].store(cands.size());
    const double points = static_cast<double>(fs_.filtered[fs_.order[k]].points.size());
    for (std::size_t c = 0; c < cands.size(); ++c) {
      const std::size_t prim = static_cast<std::size_t>(cands[c]);
      // Expected ms scaled far above any point count, then the point count breaks ties.
      const double priority =
          (c > 0 ? kAlternative : 0.0) + 1e6 * fs_.cost_rate[prim] * points + points;
      fs_.queue.add(priority, Item{Item::kFit, k, c});
    }
  }

  // The error the serial order meets first: a cluster's, then an object's.
  void rethrow_errors() const {
    for (const std::exception_ptr& e : fs_.errors) {
      if (e) std::rethrow_exception(e);
    }
    for (std::size_t k = 0; k < fs_.order.size(); ++k) {
      if (fs_.object_errors[k]) std::rethrow_exception(fs_.object_errors[k]);
    }
  }

  // The scene's results into the output (the clusters stay in fs_.filtered).
  void take_scene() {
    internal::SceneSegmentation& scene = fs_.prefix.scene;
    internal::add_filter_timings(scene, fs_.ms_outliers, fs_.ms_smoothing);
    detection_.camera_to_base = scene.camera_to_base;
    detection_.frame_source = scene.frame_source;
    detection_.support_plane = std::move(scene.support_plane);
    detection_.timing_ms = std::move(scene.timings);
  }

  // The next frame's schedule: this frame's time per point of each primitive's compared fits.
  void write_schedule() {
    std::vector<double>& rate = fs_.rate;
    rate.assign(im_.primitives.size(), 0.0);
    for (std::size_t k = 0; k < fs_.order.size(); ++k) {
      const std::vector<int>& cands = fs_.cands[k];
      if (cands.size() < 2) continue;
      const double points =
          static_cast<double>(std::max<std::size_t>(1, fs_.filtered[fs_.order[k]].points.size()));
      for (std::size_t c = 0; c < cands.size(); ++c) {
        const std::size_t prim = static_cast<std::size_t>(cands[c]);
        rate[prim] = std::max(rate[prim], fs_.items[k][c].fit_ms / points);
      }
    }
    const std::lock_guard<std::mutex> lock(im_.cost_mutex);
    im_.ms_per_point.resize(rate.size(), 0.0);
    for (std::size_t p = 0; p < rate.size(); ++p) {
      if (rate[p] > 0.0) im_.ms_per_point[p] = rate[p];
    }
  }

  // Each grasp's hand against the scene, and each object's grasp order (core/src/collision).
  void check_collisions() {
    const auto t0 = Clock::now();
    internal::check_collisions(cloud_, im_.config.collision, im_.config.workspace.min.z(),
                               *im_.robot, detection_, &fs_.prefix.raw);
    add_time(detection_.timing_ms, "collision", ms_since(t0));
  }

  // Each object's stage times, summed in object order.
  void sum_object_times() {
    for (std::size_t k = 0; k < fs_.order.size(); ++k) {
      for (const ObjectStageTime& t : fs_.object_timings[k]) {
        add_time(detection_.timing_ms, t.stage, t.ms);
      }
    }
  }

  bool selects() const { return !im_.primitives.empty(); }

  const Clock::time_point t_start_ = Clock::now();
  const Impl& im_;
  const PointCloud& cloud_;
  const FrameOptions* frame_;  // null: the config's
  FrameScratch& fs_;           // the calling thread's, kept from frame to frame
  Detection detection_;
  std::size_t num_raw_ = 0;
  std::atomic<bool> failed_a_{false};              // an A1 or A2 threw: no object gets ready
  std::atomic<int>* pending_ = nullptr;            // per raw cluster, see start_clusters
  std::atomic<std::size_t> a1_left_{0};            // A1 items not yet done
  std::atomic<std::size_t>* remaining_ = nullptr;  // per object: its fit items not yet done
};

Detection Detector::detect(const PointCloud& cloud, const std::string& source_path) const {
  Impl::FrameRun frame(*impl_, cloud, source_path, nullptr);
  return frame.run();
}

Detection Detector::detect(const PointCloud& cloud, const std::string& source_path,
                           const FrameOptions& frame) const {
  Impl::FrameRun run(*impl_, cloud, source_path, &frame);
  return run.run();
}

}  // namespace primgrasp
