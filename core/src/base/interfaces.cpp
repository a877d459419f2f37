// Out-of-line virtual destructors: the interfaces' vtables and type info live in the core, so
// that every plugin shares them. Also the interfaces' default and non-virtual members.
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/intent_scorer.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"
#include "primgrasp/segmenter.h"

namespace primgrasp {

Primitive::~Primitive() = default;
GraspStrategy::~GraspStrategy() = default;
RobotAdapter::~RobotAdapter() = default;
IntentScorer::~IntentScorer() = default;
Segmenter::~Segmenter() = default;

FitResult Primitive::fit(const Cluster& cluster, const FitContext& context) const {
  FitResult result;
  fit_into(cluster, context, result);
  return result;
}

std::vector<double> Primitive::surface_distances(const PrimitiveModel& model,
                                                 const std::vector<Eigen::Vector3d>& points) const {
  std::vector<double> distances;
  surface_distances_into(model, points, distances);
  return distances;
}

// Not taking part in the fit comparison unless a plugin says how far points are from its model.
void Primitive::surface_distances_into(const PrimitiveModel&, const std::vector<Eigen::Vector3d>&,
                                       std::vector<double>& out) const {
  out.clear();
}

Status Primitive::complete(PrimitiveModel&, const Cluster&, const FitContext&) const {
  return Status::Ok();
}

}  // namespace primgrasp
