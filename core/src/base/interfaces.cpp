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

}  // namespace primgrasp
