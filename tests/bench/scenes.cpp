#include "scenes.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>

#include "primgrasp/io.h"
#include "primgrasp/synth.h"

namespace bench {
namespace {

// Objects placed 0.6-0.9 m in front of the sensor as in the paper's set-up (docs/synth.md),
// at least 10 cm apart; sizes of household objects (DATA.md's YCB table).
const char* const kObjects[] = {
    "  - {type: cylinder, radius: 0.034, height: 0.10, position: [-0.07, -0.05]}\n",
    "  - {type: sphere, radius: 0.035, position: [-0.22, 0.04]}\n",
    "  - {type: box, size: [0.09, 0.05, 0.17], position: [0.22, -0.06], yaw_deg: 30}\n",
    "  - {type: cylinder, radius: 0.04, height: 0.095, position: [0.08, 0.05],"
    " handle: {direction_deg: 45, reach: 0.03, tube: 0.006}}\n",
    "  - {type: cylinder, radius: 0.03, height: 0.12, position: [0.02, 0.17], pose: lateral,"
    " yaw_deg: 20}\n",
    "  - {type: sphere, radius: 0.048, position: [-0.33, -0.15]}\n",
    "  - {type: box, size: [0.16, 0.07, 0.21], position: [0.36, 0.14], yaw_deg: -15}\n",
    "  - {type: cylinder, radius: 0.051, height: 0.14, position: [-0.25, 0.2]}\n",
    "  - {type: box, size: [0.09, 0.073, 0.03], position: [0.2, -0.22], yaw_deg: 45}\n",
    "  - {type: sphere, radius: 0.033, position: [0.0, -0.25]}\n",
};

std::string scene_yaml(int objects, int width, int height) {
  // 1280x720 keeps the vertical field of view of the 640x480 Kinect (fy scaled by 720/480) and
  // square pixels, so the frame sees the same table wider, at 1.5x the point density.
  const double f = 525.0 * height / 480.0;
  std::ostringstream y;
  y << "seed: 7\nsensor:\n  width: " << width << "\n  height: " << height << "\n  fx: " << f
    << "\n  fy: " << f << "\n  cx: " << (width - 1) / 2.0 << "\n  cy: " << (height - 1) / 2.0
    << "\n  elevation: 0.75\n  distance: 0.75\n  look_at: [0, 0]\n  noise: kinect\n"
    << "table:\n  size: [1.2, 0.8]\n  center: [0, 0]\nobjects:\n";
  for (int i = 0; i < objects; ++i) y << kObjects[i];
  return y.str();
}

// An unorganized cloud of n points from the finite points of the 5-object frame: a shuffled
// subsample when n is smaller, else every point repeated with 1 mm Gaussian jitter (below the
// sensor noise at 1 m, so the scene's geometry is kept while the density grows). Seeded.
primgrasp::PointCloud unorganized(const primgrasp::PointCloud& frame, std::size_t n) {
  std::vector<Eigen::Vector3f> finite;
  for (const Eigen::Vector3f& p : frame.points)
    if (p.allFinite()) finite.push_back(p);
  std::mt19937_64 rng(1234);
  std::shuffle(finite.begin(), finite.end(), rng);
  std::normal_distribution<float> jitter(0.0f, 0.001f);
  primgrasp::PointCloud out;
  out.points.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = finite[i % finite.size()];
    if (i < finite.size()) {
      out.points.push_back(p);
    } else {
      out.points.push_back(p + Eigen::Vector3f(jitter(rng), jitter(rng), jitter(rng)));
    }
  }
  std::shuffle(out.points.begin(), out.points.end(), rng);
  out.width = static_cast<std::uint32_t>(out.points.size());
  out.height = 1;
  return out;
}

}  // namespace

std::string shared_data_dir() {
  return PRIMGRASP_SHARED_DATA_DIR;
}

const std::vector<SceneSpec>& all_scenes() {
  static const std::vector<SceneSpec> scenes = [] {
    std::vector<SceneSpec> s;
    const std::string data = shared_data_dir() + "/scenes/";
    s.push_back({"mug", SceneKind::kReal, data + "pcl/table_scene_mug_stereo_textured.pcd", true});
    for (const char* n : {"learn0", "learn8", "learn16", "learn17", "learn25", "learn33", "learn36",
                          "learn39", "learn42"}) {
      s.push_back({n, SceneKind::kReal, data + "mosd/" + n + ".pcd", true});
    }
    s.push_back({"synth_1obj", SceneKind::kSynthetic, "", true});
    s.push_back({"synth_5obj", SceneKind::kSynthetic, "", true});
    s.push_back({"synth_10obj", SceneKind::kSynthetic, "", false});
    s.push_back({"synth_5obj_1280x720", SceneKind::kSynthetic, "", false});
    s.push_back({"unorg_50k", SceneKind::kUnorganized, "", false});
    s.push_back({"unorg_300k", SceneKind::kUnorganized, "", false});
    s.push_back({"unorg_1M", SceneKind::kUnorganized, "", false});
    return s;
  }();
  return scenes;
}

const SceneSpec* find_scene(const std::string& name) {
  for (const SceneSpec& s : all_scenes())
    if (s.name == name) return &s;
  return nullptr;
}

std::string synthetic_scene_yaml(const std::string& name) {
  if (name == "synth_1obj") return scene_yaml(1, 640, 480);
  if (name == "synth_5obj") return scene_yaml(5, 640, 480);
  if (name == "synth_10obj") return scene_yaml(10, 640, 480);
  if (name == "synth_5obj_1280x720") return scene_yaml(5, 1280, 720);
  throw std::invalid_argument("no synthetic scene " + name);
}

std::shared_ptr<const primgrasp::PointCloud> load_scene(const SceneSpec& spec) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const primgrasp::PointCloud>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(spec.name);
  if (it != cache.end()) return it->second;
  std::shared_ptr<const primgrasp::PointCloud> cloud;
  switch (spec.kind) {
    case SceneKind::kReal:
      if (std::filesystem::exists(spec.path)) {
        cloud = std::make_shared<primgrasp::PointCloud>(primgrasp::load_cloud(spec.path));
      }
      break;
    case SceneKind::kSynthetic:
      cloud = std::make_shared<primgrasp::PointCloud>(
          primgrasp::render_scene_string(synthetic_scene_yaml(spec.name), spec.name).cloud);
      break;
    case SceneKind::kUnorganized: {
      const primgrasp::PointCloud frame =
          primgrasp::render_scene_string(synthetic_scene_yaml("synth_5obj"), "synth_5obj").cloud;
      const std::size_t n = spec.name == "unorg_50k"    ? 50000
                            : spec.name == "unorg_300k" ? 300000
                                                        : 1000000;
      cloud = std::make_shared<primgrasp::PointCloud>(unorganized(frame, n));
      break;
    }
  }
  cache[spec.name] = cloud;
  return cloud;
}

bool scene_available(const SceneSpec& spec) {
  return spec.kind != SceneKind::kReal || std::filesystem::exists(spec.path);
}

const SceneSpec* child_scene(const std::string& name) {
  const SceneSpec* spec = find_scene(name);
  if (spec == nullptr || !scene_available(*spec)) {
    std::fprintf(stderr, "primgrasp_bench: no scene '%s' (or its file is absent)\n", name.c_str());
    return nullptr;
  }
  return spec;
}

std::size_t finite_points(const primgrasp::PointCloud& cloud) {
  std::size_t n = 0;
  for (const Eigen::Vector3f& p : cloud.points) n += p.allFinite() ? 1 : 0;
  return n;
}

}  // namespace bench
