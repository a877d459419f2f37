// The log handler (primgrasp/log.h): off by default, the detector's kInfo lines when on, the
// threshold respected, a throwing handler harmless.
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pcl/console/print.h>

#include "primgrasp/config.h"
#include "primgrasp/detector.h"
#include "primgrasp/log.h"
#include "primgrasp/registry.h"
#include "primgrasp/synth.h"

namespace primgrasp {
namespace {

// A ball and a box on a table, 320x240 (small: the lines, not the detection, are tested).
const char* const kScene = R"(seed: 4
sensor: {width: 320, height: 240, fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, noise: kinect}
table: {size: [1.0, 0.8], center: [0, 0]}
objects:
  - {type: sphere, radius: 0.04, position: [-0.12, 0.0]}
  - {type: box, size: [0.08, 0.06, 0.14], position: [0.12, 0.0], yaw_deg: 20}
)";

struct Captured {
  std::mutex mutex;
  std::vector<std::pair<LogLevel, std::string>> lines;
};

class Log : public ::testing::Test {
 protected:
  void TearDown() override { set_log_handler({}); }
  Detection detect(int threads = 2) {
    static const PointCloud cloud = render_scene_string(kScene, "log_scene").cloud;
    PluginRegistry registry;
    DeploymentConfig config = load_config_string("{}\n", "deploy.yaml", registry);
    config.threads = threads;
    return Detector(config, registry).detect(cloud, "log_scene.pcd");
  }
  LogHandler capture() {
    return [this](LogLevel level, const std::string& m) {
      const std::lock_guard<std::mutex> lock(captured_.mutex);
      captured_.lines.emplace_back(level, m);
    };
  }
  Captured captured_;
};

TEST_F(Log, OffByDefault) {
  EXPECT_FALSE(log_enabled(LogLevel::kError));
  EXPECT_FALSE(log_enabled(LogLevel::kInfo));
}

TEST_F(Log, DetectorWritesSceneObjectsAndTimingsAtInfo) {
  set_log_handler(capture(), LogLevel::kInfo);
  EXPECT_TRUE(log_enabled(LogLevel::kInfo));
  EXPECT_FALSE(log_enabled(LogLevel::kDebug));
  const Detection d = detect();
  ASSERT_EQ(d.objects.size(), 2u);
  const auto& lines = captured_.lines;
  ASSERT_EQ(lines.size(), 2 + d.objects.size());  // scene, one per object, timings
  for (const auto& [level, text] : lines) EXPECT_EQ(level, LogLevel::kInfo) << text;
  EXPECT_EQ(lines[0].second.rfind("detect log_scene.pcd: 76800 points (320x240)", 0), 0u)
      << lines[0].second;
  EXPECT_NE(lines[0].second.find(std::to_string(d.support_plane.inliers.size()) + " inliers"),
            std::string::npos)
      << lines[0].second;
  EXPECT_NE(lines[0].second.find(", 2 objects"), std::string::npos) << lines[0].second;
  for (std::size_t k = 0; k < d.objects.size(); ++k) {
    const std::string& line = lines[1 + k].second;
    EXPECT_EQ(line.rfind("object " + std::to_string(k) + ": ", 0), 0u) << line;
    EXPECT_NE(line.find("band " + d.objects[k].band), std::string::npos) << line;
    const std::string decision =
        d.objects[k].primitive ? "-> " + d.objects[k].primitive->type : "-> no primitive";
    EXPECT_NE(line.find(decision), std::string::npos) << line;
  }
  EXPECT_EQ(lines.back().second.rfind("timing: ", 0), 0u) << lines.back().second;
  EXPECT_NE(lines.back().second.find("support_plane"), std::string::npos);
  EXPECT_NE(lines.back().second.find(" ms"), std::string::npos);
}

TEST_F(Log, ThresholdAndRemovalAreRespected) {
  set_log_handler(capture(), LogLevel::kWarning);
  (void)detect(1);
  EXPECT_TRUE(captured_.lines.empty());  // the detector's lines are info
  log(LogLevel::kWarning, "w");
  log(LogLevel::kInfo, "i");
  ASSERT_EQ(captured_.lines.size(), 1u);
  EXPECT_EQ(captured_.lines[0].second, "w");
  set_log_handler({});
  log(LogLevel::kError, "after");
  EXPECT_EQ(captured_.lines.size(), 1u);
}

TEST_F(Log, AThrowingHandlerDoesNotBreakDetection) {
  set_log_handler([](LogLevel, const std::string&) { throw std::runtime_error("handler"); });
  EXPECT_EQ(detect().objects.size(), 2u);
}

// PCL's RANSAC prints "[pcl::SampleConsensusModelPlane::isSampleGood] ..." itself; a Detector
// turns PCL's console off, so no host (e.g. `intent simulate`, which reads no file) shows it.
TEST_F(Log, ADetectorSilencesPclsConsole) {
  pcl::console::setVerbosityLevel(pcl::console::L_ERROR);
  PluginRegistry registry;
  const Detector detector(load_config_string("{}\n", "deploy.yaml", registry), registry);
  EXPECT_EQ(pcl::console::getVerbosityLevel(), pcl::console::L_ALWAYS);
}

}  // namespace
}  // namespace primgrasp
