// A primitive plugin written in place (Primitive::fit_into, surface_distances_into): fit() and
// surface_distances() are those into new results, so the two pairs always agree. Include only
// from a plugin's .cpp.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "primgrasp/primitive.h"
#include "primgrasp/types.h"

namespace primgrasp::plugin_support {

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
