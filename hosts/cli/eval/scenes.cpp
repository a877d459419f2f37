// `eval scenes`: labelled real clouds in the mOSD format (docs/eval.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <vector>

#include "eval.h"
#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/io.h"
#include "primgrasp/point_grid.h"
#include "primgrasp/registry.h"

namespace primgrasp::eval {

std::string mosd_subset(const std::string& file) {
  static const std::regex number("learn([0-9]+)\\.pcd$");
  std::smatch m;
  const std::string name = std::filesystem::path(file).filename().string();
  if (!std::regex_search(name, m, number)) return "";
  const int n = std::stoi(m[1]);
  if (n >= 0 && n <= 16) return "box";
  if (n >= 33 && n <= 44) return "cylinder";
  return "";  // 17-24 stacked, 25-32 occluded: no class check
}

std::string mosd_group(const std::string& file, int* number) {
  static const std::regex pattern("learn([0-9]+)\\.pcd$");
  std::smatch m;
  const std::string name = std::filesystem::path(file).filename().string();
  if (number != nullptr) *number = -1;
  if (!std::regex_search(name, m, pattern)) return "";
  const int n = std::stoi(m[1]);
  if (number != nullptr) *number = n;
  if (n >= 0 && n <= 16) return "boxes";
  if (n <= 24) return "stacked";
  if (n <= 32) return "occluded";
  if (n <= 44) return "cylindric";
  return "";
}

namespace {

// Object id -> indices of its finite points (id = label / 10 for labels >= 10).
std::map<int, std::vector<int>> labelled_objects(const PointCloud& cloud) {
  std::map<int, std::vector<int>> objects;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (cloud.labels[i] >= 10 && cloud.points[i].allFinite()) {
      objects[static_cast<int>(cloud.labels[i] / 10)].push_back(static_cast<int>(i));
    }
  }
  return objects;
}

// Whether any point of `object` lies within `tolerance` of a point of another labelled object:
// such objects are touching (stacked ones included) and one Euclidean clustering cluster.
bool touches_another(const PointCloud& cloud, const std::vector<int>& object,
                     const std::map<int, std::vector<int>>& all, int id, double tolerance) {
  std::vector<float> others;  // x y z of every other labelled object's points
  for (const auto& [other_id, indices] : all) {
    if (other_id == id) continue;
    for (int i : indices) {
      const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(i)];
      others.insert(others.end(), {p.x(), p.y(), p.z()});
    }
  }
  if (others.empty()) return false;
  PointGrid grid;
  grid.build(others.data(), others.size() / 3, 3, tolerance);
  const float limit = static_cast<float>(tolerance * tolerance);
  for (int i : object) {
    bool near = false;
    grid.for_each_within(cloud.points[static_cast<std::size_t>(i)], tolerance,
                         [&](int, float d2) { return !(near = d2 < limit); });
    if (near) return true;
  }
  return false;
}

// The segmentation figures of `s` (SceneResult): one-to-one matches at IoU >= iou (greedy by
// IoU; above 0.5 a match is unique anyway), over- and under-segmented objects.
void score_segmentation(SceneResult& s, const std::map<int, std::vector<int>>& objects,
                        double iou) {
  const std::vector<DetectedObject>& clusters = s.detection.objects;
  std::vector<int> owner(s.cloud.size(), -1);
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (int i : clusters[c].indices) owner[static_cast<std::size_t>(i)] = static_cast<int>(c);
  }
  std::vector<std::vector<int>> inter;  // [object][cluster]
  std::vector<double> size;
  for (const auto& entry : objects) {
    inter.emplace_back(clusters.size(), 0);
    size.push_back(static_cast<double>(entry.second.size()));
    for (int i : entry.second) {
      const int c = owner[static_cast<std::size_t>(i)];
      if (c >= 0) ++inter.back()[static_cast<std::size_t>(c)];
    }
  }
  struct Pair {
    double iou;
    std::size_t o, c;
  };
  std::vector<Pair> pairs;
  for (std::size_t o = 0; o < inter.size(); ++o) {
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      const double u = size[o] + static_cast<double>(clusters[c].indices.size()) - inter[o][c];
      if (inter[o][c] > 0 && inter[o][c] / u >= iou) pairs.push_back({inter[o][c] / u, o, c});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  std::vector<bool> used_o(inter.size(), false), used_c(clusters.size(), false);
  for (const Pair& p : pairs) {
    if (used_o[p.o] || used_c[p.c]) continue;
    used_o[p.o] = used_c[p.c] = true;
    ++s.matched;
  }
  for (std::size_t o = 0; o < inter.size(); ++o) {
    int parts = 0;
    bool shared = false;
    for (std::size_t c = 0; c < clusters.size(); ++c) {
      if (inter[o][c] < 0.1 * size[o]) continue;
      ++parts;
      for (std::size_t q = 0; q < inter.size(); ++q) {
        shared = shared || (q != o && inter[q][c] >= 0.1 * size[q]);
      }
    }
    s.over_segmented += parts >= 2 ? 1 : 0;
    s.under_segmented += shared ? 1 : 0;
  }
  for (const StageTiming& t : s.detection.timing_ms) {
    if (t.stage == "clustering") s.clustering_ms = t.ms;
  }
}

}  // namespace

std::vector<SceneResult> run_scenes(const SceneRunOptions& options) {
  if (!options.expect.empty() && options.expect != "box" && options.expect != "cylinder" &&
      options.expect != "sphere") {
    throw ConfigError("--expect: expected one of box, cylinder, sphere, got '" + options.expect +
                      "'");
  }
  PluginRegistry registry;
  DeploymentConfig config;
  if (!options.config.empty()) {
    config = load_config(options.config, registry);
    if (!options.segmenter.empty()) config.segmenter = options.segmenter;
  } else if (!options.segmenter.empty()) {
    config = load_config_string("segmenter: " + options.segmenter + "\n",
                                "segmenter " + options.segmenter, registry);
  } else {
    config = default_config(registry);
  }
  const Detector detector(config, registry);
  std::vector<SceneResult> results;
  for (const std::string& file : options.files) {
    SceneResult s;
    s.file = file;
    s.expect = options.expect.empty() ? mosd_subset(file) : options.expect;
    s.cloud = load_cloud(file);
    if (s.cloud.labels.size() != s.cloud.size()) {
      throw InputError("'" + file +
                       "': no `label` field, not an mOSD-format cloud (fields label x y z rgba)");
    }
    const auto t0 = std::chrono::steady_clock::now();
    s.detection = detector.detect(s.cloud, file);
    s.detect_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    s.detected_objects = static_cast<int>(s.detection.objects.size());

    // Support plane: inliers against the finite points labelled 1-9 (the table).
    s.plane_found = s.detection.support_plane.found;
    std::size_t table = 0, hit = 0;
    for (std::size_t i = 0; i < s.cloud.size(); ++i) {
      table += (s.cloud.labels[i] >= 1 && s.cloud.labels[i] <= 9 && s.cloud.points[i].allFinite())
                   ? 1
                   : 0;
    }
    const std::vector<int>& inliers = s.detection.support_plane.inliers;
    for (int i : inliers) {
      const std::uint32_t l = s.cloud.labels[static_cast<std::size_t>(i)];
      hit += (l >= 1 && l <= 9) ? 1 : 0;
    }
    if (!inliers.empty()) s.plane_precision = static_cast<double>(hit) / inliers.size();
    if (table > 0) s.plane_recall = static_cast<double>(hit) / table;

    // Objects: best IoU with a detected object's indices.
    const auto objects = labelled_objects(s.cloud);
    for (const auto& [id, indices] : objects) {
      SceneObjectResult o;
      o.id = id;
      o.points = static_cast<int>(indices.size());
      o.touching = touches_another(s.cloud, indices, objects, id, config.clustering.tolerance);
      const std::set<int> truth(indices.begin(), indices.end());
      o.detected = "missed";
      for (const DetectedObject& d : s.detection.objects) {
        std::size_t inter = 0;
        for (int i : d.indices) inter += truth.count(i);
        const double uni = static_cast<double>(truth.size() + d.indices.size() - inter);
        const double iou = uni > 0 ? inter / uni : 0.0;
        if (iou > o.best_iou) {
          o.best_iou = iou;
          o.detected = d.primitive ? d.primitive->type : "none";
        }
      }
      o.segmented = o.best_iou >= options.iou;
      if (o.best_iou == 0) o.detected = "missed";
      s.objects.push_back(o);
    }
    score_segmentation(s, objects, options.iou);
    results.push_back(std::move(s));
  }
  return results;
}

nlohmann::json to_json(const SceneResult& s) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j = {{"file", s.file},
                      {"expect", s.expect.empty() ? nlohmann::json() : nlohmann::json(s.expect)},
                      {"support_plane",
                       {{"found", s.plane_found},
                        {"precision", num(s.plane_precision)},
                        {"recall", num(s.plane_recall)}}},
                      {"detected_objects", s.detected_objects},
                      {"matched_one_to_one", s.matched},
                      {"over_segmented", s.over_segmented},
                      {"under_segmented", s.under_segmented},
                      {"clustering_ms", s.clustering_ms},
                      {"detect_ms", s.detect_ms}};
  j["objects"] = nlohmann::json::array();
  for (const SceneObjectResult& o : s.objects) {
    j["objects"].push_back({{"id", o.id},
                            {"points", o.points},
                            {"touching", o.touching},
                            {"best_iou", o.best_iou},
                            {"segmented", o.segmented},
                            {"detected", o.detected}});
  }
  return j;
}

}  // namespace primgrasp::eval
