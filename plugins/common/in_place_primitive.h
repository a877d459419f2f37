// A primitive plugin written in place (Primitive::fit_into, surface_distances_into): fit() and
// surface_distances() are those into new results, so the two pairs always agree. Include only
// from a plugin's .cpp.
#pragma once

#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/primitive.h"
#include "primgrasp/types.h"

namespace primgrasp::plugin_support {

// A fit written over an earlier result, as Primitive::fit_into's contract asks: the type set,
// the inliers and rmse reset, `steps(out)` run (it sets the status, and on success the
// parameters, inliers and rmse), and a failed fit's parameters cleared, as a fresh fit leaves
// them.
template <typename Steps>
void fit_over(FitResult& out, std::string_view type, Steps&& steps) {
  out.model.type.assign(type.data(), type.size());
  out.model.inliers.clear();
  out.model.rmse = kNaN;
  steps(out);
  if (!out.status.ok()) out.model.params.clear();
}

class InPlacePrimitive : public Primitive {
 public:
  FitResult fit(const Cluster& cluster, const FitContext& context) const final {
    FitResult result;
    fit_into(cluster, context, result);
    return result;
  }
  std::vector<double> surface_distances(const PrimitiveModel& model,
                                        const std::vector<Eigen::Vector3d>& points) const final {
    std::vector<double> d;
    surface_distances_into(model, points, d);
    return d;
  }
  // The contract of Primitive::fit_into and surface_distances_into (primgrasp/primitive.h):
  // every field of `out` written, its buffers reused where the plugin can.
  void fit_into(const Cluster& cluster, const FitContext& context,
                FitResult& out) const override = 0;
  void surface_distances_into(const PrimitiveModel& model,
                              const std::vector<Eigen::Vector3d>& points,
                              std::vector<double>& out) const override = 0;
};

}  // namespace primgrasp::plugin_support
