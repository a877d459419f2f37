// config.threads changes the schedule only: a synthetic multi-object frame gives the
// same Detection, field by field and bit for bit, with 1, 2 and 3 threads. Every work item of
// the detector computes on one thread in a fixed order and the items are reduced in object
// order, so no tolerance is needed: any difference is a bug (a seed, a shared buffer, an order).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/error.h"
#include "primgrasp/output.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"

namespace primgrasp {
namespace {

// Seven objects of every primitive, a mug with a handle and a lying can among them, 0.6-0.9 m
// from a Kinect-like sensor with its noise (docs/synth.md). Not the benchmark's frame.
const char* const kScene = R"(seed: 11
sensor: {width: 640, height: 480, fx: 525, fy: 525, cx: 319.5, cy: 239.5, elevation: 0.7,
         distance: 0.8, look_at: [0, 0], noise: kinect}
table: {size: [1.2, 0.8], center: [0, 0]}
objects:
  - {type: cylinder, radius: 0.037, height: 0.09, position: [0.06, 0.04],
     handle: {direction_deg: -60, reach: 0.028, tube: 0.006}}
  - {type: sphere, radius: 0.04, position: [-0.2, -0.08]}
  - {type: box, size: [0.12, 0.06, 0.15], position: [0.25, 0.1], yaw_deg: 25}
  - {type: cylinder, radius: 0.028, height: 0.11, position: [-0.1, 0.18], pose: lateral,
     yaw_deg: -30}
  - {type: box, size: [0.08, 0.08, 0.04], position: [0.2, -0.18], yaw_deg: 10}
  - {type: sphere, radius: 0.03, position: [-0.05, -0.2]}
  - {type: cylinder, radius: 0.045, height: 0.13, position: [-0.3, 0.1]}
)";

const PointCloud& scene_cloud() {
  static const PointCloud cloud = render_scene_string(kScene, "threads_scene").cloud;
  return cloud;
}

// The default deployment with `threads` set.
DeploymentConfig default_config(PluginRegistry& registry, int threads) {
  DeploymentConfig config = load_config_string("{}\n", "deploy.yaml", registry);
  config.threads = threads;
  return config;
}

Detection detect(int threads) {
  PluginRegistry registry;
  return Detector(default_config(registry, threads), registry)
      .detect(scene_cloud(), "threads_scene");
}

// Everything of the Detection but the measured times (their keys and order are kept).
nlohmann::json comparable(const Detection& d) {
  nlohmann::json j = detection_to_json(d, /*with_indices=*/true);
  j.erase("config");  // its digest covers `threads`, the one setting that differs
  std::vector<std::string> stages;
  for (const StageTiming& t : d.timing_ms) stages.push_back(t.stage);
  j.erase("timing_ms");
  j.erase("total_ms");
  j["stages"] = stages;
  for (std::size_t k = 0; k < d.objects.size(); ++k) {  // what the JSON leaves out
    const DetectedObject& o = d.objects[k];
    if (o.primitive) j["objects"][k]["inliers"] = o.primitive->inliers;
  }
  return j;
}

TEST(DetectorThreads, SameDetectionForOneTwoAndThreeThreads) {
  const Detection one = detect(1);
  // The frame exercises what threads split: several objects, compared candidates, grasps.
  ASSERT_GE(one.objects.size(), 5u);
  int fitted = 0, compared = 0, grasps = 0;
  for (const DetectedObject& o : one.objects) {
    fitted += o.primitive.has_value();
    compared += o.explained.size() >= 2;
    grasps += static_cast<int>(o.grasps.size());
  }
  EXPECT_GE(fitted, 5);
  EXPECT_GE(compared, 3);
  EXPECT_GT(grasps, 0);
  const nlohmann::json expected = comparable(one);
  for (int threads : {2, 3, 2}) {  // 2 twice: the same schedule-free result on every call
    const Detection d = detect(threads);
    ASSERT_EQ(d.objects.size(), one.objects.size()) << threads << " threads";
    for (std::size_t k = 0; k < d.objects.size(); ++k) {
      const DetectedObject& a = one.objects[k];
      const DetectedObject& b = d.objects[k];
      SCOPED_TRACE("object " + std::to_string(k) + ", " + std::to_string(threads) + " threads");
      EXPECT_EQ(b.indices, a.indices);
      EXPECT_EQ(b.band, a.band);
      EXPECT_EQ(b.explained, a.explained);
      ASSERT_EQ(b.primitive.has_value(), a.primitive.has_value());
      if (a.primitive) {
        EXPECT_EQ(b.primitive->type, a.primitive->type);
        EXPECT_EQ(b.primitive->inliers, a.primitive->inliers);
        ASSERT_EQ(b.primitive->params.size(), a.primitive->params.size());
        for (std::size_t p = 0; p < a.primitive->params.size(); ++p) {
          EXPECT_EQ(b.primitive->params[p].name, a.primitive->params[p].name);
          EXPECT_EQ(b.primitive->params[p].values, a.primitive->params[p].values);
        }
      }
      ASSERT_EQ(b.grasps.size(), a.grasps.size());
      for (std::size_t g = 0; g < a.grasps.size(); ++g) {
        EXPECT_EQ(b.grasps[g].pose, a.grasps[g].pose);
        EXPECT_EQ(b.grasps[g].pre_grasp, a.grasps[g].pre_grasp);
      }
    }
    // And the rest (delta, centroid, reasons, support plane, frame, stage keys), all at once.
    EXPECT_EQ(comparable(d), expected) << threads << " threads";
  }
}

// A reused detector orders phase B by the fit times of its previous frame (the schedule, never
// the result): its second and third frames with 2 threads must equal a fresh 1-thread detection.
TEST(DetectorThreads, ReusedDetectorsScheduleDoesNotChangeTheDetection) {
  const nlohmann::json expected = comparable(detect(1));
  PluginRegistry registry;
  const Detector detector(default_config(registry, 2), registry);
  for (int frame = 0; frame < 3; ++frame) {
    EXPECT_EQ(comparable(detector.detect(scene_cloud(), "threads_scene")), expected)
        << "frame " << frame;
  }
}

// Two callers on one detector with threads: 2, at once: one frame has the detector's kept
// helper threads, the other starts its own (docs/architecture.md, Threads); every frame of both
// must equal a fresh 1-thread detection.
TEST(DetectorThreads, TwoCallersOnOneDetectorEachGetTheDetection) {
  const nlohmann::json expected = comparable(detect(1));
  PluginRegistry registry;
  const Detector detector(default_config(registry, 2), registry);
  std::vector<nlohmann::json> got[2];
  auto caller = [&](int c) {
    for (int frame = 0; frame < 3; ++frame) {
      got[c].push_back(comparable(detector.detect(scene_cloud(), "threads_scene")));
    }
  };
  std::thread other(caller, 1);
  caller(0);
  other.join();
  for (int c = 0; c < 2; ++c) {
    ASSERT_EQ(got[c].size(), 3u);
    for (int frame = 0; frame < 3; ++frame) {
      EXPECT_EQ(got[c][static_cast<std::size_t>(frame)], expected)
          << "caller " << c << ", frame " << frame;
    }
  }
}

// The threads of this process (Linux: the entries of /proc/self/task).
int process_threads() {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator("/proc/self/task")) ++n;
  return n;
}

// With threads: 2 the detector's helper thread is started by its first frame and kept, the same
// one for every later frame (so its buffers live on: docs/architecture.md, "Buffers across
// frames"), until the detector is destroyed; with threads: 1 none is started.
TEST(DetectorThreads, TheHelperThreadIsKeptFromFrameToFrameUntilTheDetectorGoes) {
  PluginRegistry registry;
  const int before = process_threads();
  {
    const Detector one(default_config(registry, 1), registry);
    one.detect(scene_cloud(), "threads_scene");
    EXPECT_EQ(process_threads(), before);
  }
  {
    const Detector detector(default_config(registry, 2), registry);
    EXPECT_EQ(process_threads(), before);  // none before the first frame
    for (int frame = 0; frame < 3; ++frame) {
      detector.detect(scene_cloud(), "threads_scene");
      EXPECT_EQ(process_threads(), before + 1) << "frame " << frame;
    }
  }
  EXPECT_EQ(process_threads(), before);  // joined with the detector
}

TEST(DetectorThreads, BadInputFailsTheSameWayWithTwoThreads) {
  PointCloud cloud = scene_cloud();
  cloud.points[1234].y() = std::numeric_limits<float>::infinity();
  PluginRegistry registry;
  const DeploymentConfig config = default_config(registry, 2);
  try {
    Detector(config, registry).detect(cloud, "bad");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("point 1234"), std::string::npos) << e.what();
  }
}

// A plugin whose fit throws (tests/conformance/broken, variant `throws`: on clusters of fewer
// than min_points points) while other items run: the detection fails with the plugin's own
// exception whatever the thread count, and the detector is usable for the next frame.
TEST(DetectorThreads, AFitThatThrowsFailsTheDetectionWithAnyThreadCount) {
  for (int threads : {1, 2, 3}) {
    PluginRegistry registry;
    registry.add_search_path(PG_BROKEN_DIR);
    // The seven clusters have 543-5946 points: the five below 3000 throw, the two above fit.
    DeploymentConfig config = load_config_string(
        "primitives: [broken_throws]\nbroken_throws: {min_points: 3000}\n"
        "strategies: {broken_throws: [broken_none]}\n",
        "deploy.yaml", registry);
    config.threads = threads;
    const Detector detector(config, registry);
    for (int frame = 0; frame < 2; ++frame) {
      try {
        detector.detect(scene_cloud(), "threads_scene");
        FAIL() << "expected the plugin's exception, threads " << threads;
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "too few points") << "threads " << threads;
      }
    }
  }
}

}  // namespace
}  // namespace primgrasp
