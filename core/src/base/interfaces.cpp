// Out-of-line virtual destructors: the interfaces' vtables and type info live in the core, so
// that every plugin shares them.
#include "primgrasp/grasp_strategy.h"
#include "primgrasp/intent_scorer.h"
#include "primgrasp/primitive.h"
#include "primgrasp/robot_adapter.h"

namespace primgrasp {

Primitive::~Primitive() = default;
GraspStrategy::~GraspStrategy() = default;
RobotAdapter::~RobotAdapter() = default;
IntentScorer::~IntentScorer() = default;

// Not taking part in the fit comparison unless a plugin says how far points are from its model.
Status Primitive::complete(PrimitiveModel&, const Cluster&, const FitContext&) const {
  return Status::Ok();
}

std::vector<double> Primitive::surface_distances(const PrimitiveModel&,
                                                 const std::vector<Eigen::Vector3d>&) const {
  return {};
}

// A plugin that does not write in place: its results, assigned.
void Primitive::fit_into(const Cluster& cluster, const FitContext& context, FitResult& out) const {
  out = fit(cluster, context);
}

void Primitive::surface_distances_into(const PrimitiveModel& model,
                                       const std::vector<Eigen::Vector3d>& points,
                                       std::vector<double>& out) const {
  out = surface_distances(model, points);
}

}  // namespace primgrasp
