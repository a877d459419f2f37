// euclidean_segmenter.h -- the Euclidean segmenter itself, header-only so that the core's
// stage tests (which link the stages, not the shared core) run the same code as the plugin:
// the components of primgrasp/euclidean_components.h over the candidates, one cluster per
// component, in the order of each component's first candidate, indices ascending.
#pragma once

#include <string>
#include <vector>

#include "primgrasp/euclidean_components.h"
#include "primgrasp/segmenter.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp {

// Kept per thread across frames (docs/architecture.md, "Buffers across frames").
struct EuclideanScratch {
  std::vector<float> xyz;
  EuclideanComponents components;
};

class EuclideanSegmenter final : public Segmenter {
 public:
  const std::string& name() const override { return name_; }

  void segment(const SegmenterInput& in, std::vector<std::vector<int>>& clusters) const override {
    const std::size_t n = in.candidates.size();
    if (n == 0) {
      clusters.clear();
      return;
    }
    EuclideanScratch& s = thread_scratch<EuclideanScratch>();
    s.xyz.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      Eigen::Map<Eigen::Vector3f>(s.xyz.data() + 3 * k) =
          in.cloud.points[static_cast<std::size_t>(in.candidates[k])];
    }
    const int count = s.components.compute(s.xyz.data(), n, 3, in.tolerance);
    clusters.resize(static_cast<std::size_t>(count));
    for (std::vector<int>& c : clusters) c.clear();
    const std::vector<int>& labels = s.components.labels();
    for (std::size_t k = 0; k < n; ++k) {
      clusters[static_cast<std::size_t>(labels[k])].push_back(in.candidates[k]);  // ascending
    }
  }

 private:
  std::string name_ = "euclidean";
};

}  // namespace primgrasp
