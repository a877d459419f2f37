// A segmenter plugin that breaks one rule of primgrasp/segmenter.h per build, chosen by
// BROKEN_<VARIANT> (one module per variant, pg_segmenter_broken_<variant>.so); BROKEN_NONE
// breaks nothing and is the control that must pass every check. The control groups the
// candidates by a 2 cm grid flood fill in index order (a Euclidean clustering, slow but short).
#include <algorithm>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "primgrasp/plugin.h"
#include "primgrasp/plugin_descriptor.h"
#include "primgrasp/segmenter.h"

#ifndef BROKEN_NAME
#error "BROKEN_NAME must name the variant"
#endif

namespace {
using namespace primgrasp;

const char* const kSchema = R"({"type": "object", "additionalProperties": false,
  "properties": {}})";

// Connected components of the candidates at `tolerance`, O(n^2): fine for the kit's scenes.
std::vector<std::vector<int>> components(const SegmenterInput& in) {
  const std::size_t n = in.candidates.size();
  std::vector<int> label(n, -1);
  std::vector<std::vector<int>> out;
  const float t2 = static_cast<float>(in.tolerance * in.tolerance);
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] >= 0) continue;
    label[s] = static_cast<int>(out.size());
    std::vector<std::size_t> stack{s};
    out.emplace_back();
    while (!stack.empty()) {
      const std::size_t a = stack.back();
      stack.pop_back();
      out.back().push_back(in.candidates[a]);
      const Eigen::Vector3f& pa = in.cloud.points[static_cast<std::size_t>(in.candidates[a])];
      for (std::size_t b = 0; b < n; ++b) {
        if (label[b] >= 0) continue;
        if ((in.cloud.points[static_cast<std::size_t>(in.candidates[b])] - pa).squaredNorm() <=
            t2) {
          label[b] = label[s];
          stack.push_back(b);
        }
      }
    }
  }
  return out;
}

class Broken final : public Segmenter {
 public:
  const std::string& name() const override { return name_; }
  void segment(const SegmenterInput& in, std::vector<std::vector<int>>& clusters) const override {
#if defined(BROKEN_THROWS)
    if (!in.candidates.empty()) throw std::runtime_error("cannot segment this");
#endif
    clusters = components(in);
#if defined(BROKEN_NOT_CANDIDATE)
    // A table point (not a candidate) in the first cluster.
    for (std::size_t i = 0; i < in.cloud.size() && !clusters.empty(); ++i) {
      if (!std::binary_search(in.candidates.begin(), in.candidates.end(), static_cast<int>(i)) &&
          in.cloud.points[i].allFinite()) {
        clusters[0].push_back(static_cast<int>(i));
        break;
      }
    }
#elif defined(BROKEN_TWICE)
    if (clusters.size() >= 2) clusters[1].push_back(clusters[0].front());
#elif defined(BROKEN_MERGES)
    std::vector<int> all;
    for (const std::vector<int>& c : clusters) all.insert(all.end(), c.begin(), c.end());
    clusters.assign(1, all);
#elif defined(BROKEN_NONDETERMINISTIC)
    // Every other call drops the last cluster.
    if (calls_++ % 2 == 1 && !clusters.empty()) clusters.pop_back();
#endif
  }

 private:
  std::string name_ = BROKEN_NAME;
  mutable std::atomic<int> calls_{0};
};

std::unique_ptr<Segmenter> make(const nlohmann::json&) {
  return std::make_unique<Broken>();
}

const PluginDescriptor* descriptor() {
  static const PluginDescriptor d = make_plugin_descriptor(BROKEN_NAME, "0.0.1", kSchema, &make);
  return &d;
}

}  // namespace

PRIMGRASP_PLUGIN(descriptor)
