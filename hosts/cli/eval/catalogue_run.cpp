// Renders every catalogue view, detects, matches the truth and measures the grasps (docs/eval.md).
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <Eigen/LU>

#include "eval.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/synth.h"

namespace primgrasp::eval {
namespace {

Eigen::Matrix4d mat4(const nlohmann::json& rows) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = rows.at(r).at(c).get<double>();
  return m;
}

// Everything one worker thread needs: its own registry, detector, primitives and robot.
struct Worker {
  PluginRegistry registry;
  DeploymentConfig config;
  std::unique_ptr<Detector> detector;
  std::map<std::string, std::shared_ptr<Primitive>> primitives;
  std::shared_ptr<RobotAdapter> robot;
  Eigen::Vector3d approach_tool = Eigen::Vector3d::UnitZ();

  explicit Worker(const std::string& config_file) {
    config = config_file.empty() ? default_config(registry) : load_config(config_file, registry);
    detector = std::make_unique<Detector>(config, registry);
    for (const std::string& name : config.primitives) {
      primitives[name] = registry.create_primitive(name, config.plugin_configs.at(name));
    }
    robot = registry.create_robot_adapter(config.robot, config.plugin_configs.at(config.robot));
    // The approach axis in the tool frame, from the adapter's own convention.
    GraspRequest probe;
    probe.approach = -Eigen::Vector3d::UnitZ();
    probe.closing = Eigen::Vector3d::UnitX();
    const Grasp g = robot->make_grasp(probe);
    approach_tool = g.pose.topLeftCorner<3, 3>().transpose() * probe.approach;
  }

  ViewResult evaluate(const ViewSpec& view, const std::string& yaml, bool with_grasps) const {
    ViewResult r;
    r.object = view.entry->name;
    r.category = view.entry->category;
    r.expected = view.entry->expected;
    r.pose = view.pose;
    r.yaw_deg = view.yaw_deg;
    r.run = view.run;
    r.seed = view.seed;
    r.ideal_grasps = view.entry->ideal_grasps;
    const SynthResult scene = render_scene_string(yaml, view.entry->name);
    const nlohmann::json& truth = scene.ground_truth.at("objects").at(0);
    const auto label = truth.at("label").get<std::uint32_t>();
    for (std::uint32_t l : scene.cloud.labels) r.truth_points += l == label ? 1 : 0;
    const auto t0 = std::chrono::steady_clock::now();
    const Detection d = detector->detect(scene.cloud, view.entry->name);
    r.detect_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    // The detected object with the most pixels of the truth label.
    const DetectedObject* match = nullptr;
    for (const DetectedObject& o : d.objects) {
      int n = 0;
      for (int i : o.indices) n += scene.cloud.labels[static_cast<std::size_t>(i)] == label ? 1 : 0;
      if (n > r.matched_points) {
        r.matched_points = n;
        match = &o;
      }
    }
    if (match == nullptr) return r;
    r.delta = match->delta;
    r.detected = match->primitive ? match->primitive->type : "none";
    if (!with_grasps || r.detected != r.expected || !r.ideal_grasps) return r;

    const Eigen::Matrix4d truth_to_base =
        d.camera_to_base * mat4(scene.ground_truth.at("camera_to_base")).inverse();
    const nlohmann::json& sp = scene.ground_truth.at("sensor").at("position");
    const Eigen::Vector3d sensor =
        truth_to_base.topLeftCorner<3, 3>() *
            Eigen::Vector3d(sp[0].get<double>(), sp[1].get<double>(), sp[2].get<double>()) +
        truth_to_base.topRightCorner<3, 1>();
    PrimitiveModel model;
    Cluster cluster;
    std::string why;
    const auto prim = primitives.find(r.detected);
    if (prim == primitives.end() ||
        !ideal_model(truth, truth_to_base, sensor, model, cluster, why) ||
        model.type != r.detected) {
      r.ideal_missing.push_back("(no ideal model: " + (why.empty() ? "other type" : why) + ")");
      return r;
    }
    const std::vector<Grasp> ideal =
        detector->grasps(model, cluster).grasps;  // the configured strategies of its type
    for (const Grasp& gi : ideal) {
      const Grasp* gd = nullptr;
      for (const Grasp& g : match->grasps) gd = g.label == gi.label ? &g : gd;
      if (gd == nullptr) {
        r.ideal_missing.push_back(gi.label);
      } else {
        r.grasps.push_back(grasp_error(gi, *gd, approach_tool));
      }
    }
    for (const Grasp& g : match->grasps) {
      bool found = false;
      for (const Grasp& gi : ideal) found = found || gi.label == g.label;
      if (!found) r.detected_extra.push_back(g.label);
    }
    return r;
  }
};

}  // namespace

CatalogueRun run_catalogue(const CatalogueRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Catalogue catalogue = load_catalogue(options.catalogue);
  for (const std::string& name : options.only) {
    bool known = false;
    for (const CatalogueEntry& e : catalogue.entries) known = known || e.name == name;
    if (!known) throw ConfigError("--objects: no object '" + name + "' in " + options.catalogue);
  }
  if (options.runs < 1)
    throw ConfigError("--runs: expected an integer >= 1, got " + std::to_string(options.runs));
  CatalogueRun run;
  std::vector<std::pair<ViewSpec, std::string>> jobs;
  for (const CatalogueEntry& e : catalogue.entries) {
    if (!options.only.empty() &&
        std::find(options.only.begin(), options.only.end(), e.name) == options.only.end()) {
      continue;
    }
    // Probe: can this build render the entry at all?
    ViewSpec probe{&e, e.poses.front(), 0.0, 0, 1};
    std::string skip;
    std::string yaml = scene_yaml_for(probe, options.data_dir, skip);
    if (yaml.empty()) {
      run.skipped.push_back(e.name + ": " + skip);
      continue;
    }
    try {
      (void)render_scene_string(yaml, e.name);
    } catch (const ConfigError& err) {
      run.skipped.push_back(e.name + ": the renderer refuses it (" + std::string(err.what()) + ")");
      continue;
    }
    ++run.entries;
    for (const std::string& pose : e.poses) {
      for (std::size_t y = 0; y < options.yaws.size(); ++y) {
        for (int k = 0; k < options.runs; ++k) {
          // Every view of an entry draws its own noise, also where the yaw changes nothing
          // (spheres, bowls): seed = 1 + run * (number of yaws) + yaw index.
          const auto seed = static_cast<unsigned>(1 + k * options.yaws.size() + y);
          ViewSpec v{&e, pose, options.yaws[y], k, seed};
          jobs.emplace_back(v, scene_yaml_for(v, options.data_dir, skip));
        }
      }
    }
  }
  if (!options.quiet) {
    for (const std::string& s : run.skipped) std::cerr << "eval: skipped " << s << "\n";
  }
  run.views.resize(jobs.size());
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::exception_ptr failure;
  std::size_t done = 0;
  auto work = [&]() {
    try {
      const Worker worker(options.config);
      for (std::size_t i = next++; i < jobs.size(); i = next++) {
        run.views[i] = worker.evaluate(jobs[i].first, jobs[i].second, options.grasps);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (!options.quiet && (done % 50 == 0 || done == jobs.size())) {
          std::cerr << "eval: " << done << "/" << jobs.size() << " views\n";
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      next = jobs.size();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, options.threads); ++t) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// ---- summaries -------------------------------------------------------------------------------

std::vector<ClassRow> class_table(const std::vector<ViewResult>& views) {
  std::vector<ClassRow> rows;
  std::map<std::string, std::size_t> index;
  for (const ViewResult& v : views) {
    auto it = index.find(v.object);
    if (it == index.end()) {
      it = index.emplace(v.object, rows.size()).first;
      rows.push_back({v.object, v.category, v.expected});
    }
    ClassRow& r = rows[it->second];
    ++r.poses;
    if (v.detected == "sphere")
      ++r.sphere;
    else if (v.detected == "cylinder")
      ++r.cylinder;
    else if (v.detected == "box")
      ++r.box;
    else
      ++r.none;
  }
  for (ClassRow& r : rows) {
    if (r.expected == "other" || r.poses == 0) continue;
    const int correct = r.expected == "sphere"     ? r.sphere
                        : r.expected == "cylinder" ? r.cylinder
                                                   : r.box;
    r.percent_correct = 100.0 * correct / r.poses;
  }
  return rows;
}

Accuracy overall_accuracy(const std::vector<ClassRow>& rows) {
  Accuracy a;
  for (const ClassRow& r : rows) {
    if (r.expected == "other") continue;
    a.counted += r.poses;
    a.correct += static_cast<int>(std::lround(r.percent_correct * r.poses / 100.0));
    if (std::isnan(a.worst_percent) || r.percent_correct < a.worst_percent) {
      a.worst_percent = r.percent_correct;
      a.worst_object = r.object;
    }
  }
  if (a.counted > 0) a.percent = 100.0 * a.correct / a.counted;
  return a;
}

std::vector<std::vector<int>> confusion(const std::vector<ViewResult>& views) {
  std::vector<std::vector<int>> m(expected_classes().size(),
                                  std::vector<int>(detected_classes().size(), 0));
  for (const ViewResult& v : views) {
    const auto& ec = expected_classes();
    const auto& dc = detected_classes();
    const auto row = std::find(ec.begin(), ec.end(), v.expected) - ec.begin();
    auto col = std::find(dc.begin(), dc.end(), v.detected) - dc.begin();
    if (col == static_cast<long>(dc.size()))
      col = static_cast<long>(dc.size()) - 1;  // missed -> none
    if (row < static_cast<long>(ec.size()))
      ++m[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
  }
  return m;
}

Stat stat_of(const std::vector<double>& values) {
  Stat s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.stderr_ =
      std::sqrt(ss / (s.n - 1)) / std::sqrt(static_cast<double>(s.n));  // sample sd / sqrt(n)
  return s;
}

std::vector<GraspRow> grasp_table(const std::vector<ViewResult>& views) {
  struct Acc {
    std::vector<double> r, p, y, t;
    int missing = 0, extra = 0;
  };
  std::vector<std::string> order;
  std::map<std::string, Acc> acc;
  Acc all;
  for (const ViewResult& v : views) {
    if (v.expected == "other" || v.detected != v.expected || !v.ideal_grasps) continue;
    if (!acc.count(v.object)) order.push_back(v.object);
    Acc& a = acc[v.object];
    for (const GraspError& g : v.grasps) {
      for (Acc* x : {&a, &all}) {
        x->r.push_back(std::abs(g.d_roll_deg));
        x->p.push_back(std::abs(g.d_pitch_deg));
        x->y.push_back(std::abs(g.d_yaw_deg));
        x->t.push_back(g.d_t_cm);
      }
    }
    a.missing += static_cast<int>(v.ideal_missing.size());
    a.extra += static_cast<int>(v.detected_extra.size());
    all.missing += static_cast<int>(v.ideal_missing.size());
    all.extra += static_cast<int>(v.detected_extra.size());
  }
  std::vector<GraspRow> rows;
  auto row_of = [](const std::string& name, const Acc& a) {
    GraspRow r;
    r.object = name;
    r.grasps = static_cast<int>(a.t.size());
    r.missing = a.missing;
    r.extra = a.extra;
    r.d_roll = stat_of(a.r);
    r.d_pitch = stat_of(a.p);
    r.d_yaw = stat_of(a.y);
    r.d_t = stat_of(a.t);
    return r;
  };
  for (const std::string& name : order) rows.push_back(row_of(name, acc[name]));
  rows.push_back(row_of("all", all));
  return rows;
}

nlohmann::json to_json(const ViewResult& v) {
  nlohmann::json j = {{"object", v.object},
                      {"category", v.category},
                      {"expected", v.expected},
                      {"pose", v.pose},
                      {"yaw_deg", v.yaw_deg},
                      {"run", v.run},
                      {"seed", v.seed},
                      {"detected", v.detected},
                      {"truth_points", v.truth_points},
                      {"matched_points", v.matched_points},
                      {"detect_ms", v.detect_ms}};
  j["delta"] = std::isfinite(v.delta) ? nlohmann::json(v.delta) : nlohmann::json();
  j["grasps"] = nlohmann::json::array();
  for (const GraspError& g : v.grasps) {
    j["grasps"].push_back({{"label", g.label},
                           {"d_roll_deg", g.d_roll_deg},
                           {"d_pitch_deg", g.d_pitch_deg},
                           {"d_yaw_deg", g.d_yaw_deg},
                           {"d_t_cm", g.d_t_cm},
                           {"flipped", g.flipped}});
  }
  j["ideal_missing"] = v.ideal_missing;
  j["detected_extra"] = v.detected_extra;
  return j;
}

}  // namespace primgrasp::eval
