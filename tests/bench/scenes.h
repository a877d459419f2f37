// The scenes the benchmarks run on (docs/performance.md, "Scenes"): the shipped real clouds,
// synthetic frames rendered by the virtual sensor, and unorganized clouds made from one of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "primgrasp/cloud.h"

namespace bench {

enum class SceneKind { kReal, kSynthetic, kUnorganized };

struct SceneSpec {
  std::string name;  // benchmark suffix, e.g. "mug", "learn33", "synth_5obj", "unorg_300k"
  SceneKind kind;
  std::string path;  // kReal: the file; else empty
  bool reference;    // the stock-PCL reference pipeline runs on it too
};

// Every scene, in report order. Real scenes whose file is missing are listed too; load_scene
// then returns nullptr and the benchmarks skip with a message.
const std::vector<SceneSpec>& all_scenes();
const SceneSpec* find_scene(const std::string& name);

// The cloud, built on first use and cached for the process (the benchmarks time "file already
// in memory -> Detection"). nullptr when a real scene's file is absent.
std::shared_ptr<const primgrasp::PointCloud> load_scene(const SceneSpec& spec);

// The YAML of a synthetic scene (for the docs): 640x480 with 1, 5 or 10 objects, or 1280x720.
std::string synthetic_scene_yaml(const std::string& name);

// False only for a real scene whose file is absent (cheap: does not load it).
bool scene_available(const SceneSpec& spec);

// The scene a child mode names, when it is known and available; else nullptr, with the line
// "primgrasp_bench: no scene 'NAME' (or its file is absent)" on stderr.
const SceneSpec* child_scene(const std::string& name);

std::string shared_data_dir();
std::size_t finite_points(const primgrasp::PointCloud& cloud);

}  // namespace bench
