#include "primgrasp/types.h"

#include "primgrasp/plugin.h"

namespace primgrasp {

const std::vector<double>* PrimitiveModel::find(std::string_view name) const {
  for (const NamedParam& p : params) {
    if (p.name == name) return &p.values;
  }
  return nullptr;
}

double PrimitiveModel::scalar(std::string_view name) const {
  const std::vector<double>* v = find(name);
  return (v != nullptr && v->size() == 1) ? (*v)[0] : kNaN;
}

Eigen::Vector3d PrimitiveModel::vec3(std::string_view name) const {
  const std::vector<double>* v = find(name);
  if (v == nullptr || v->size() != 3) return Eigen::Vector3d::Constant(kNaN);
  return {(*v)[0], (*v)[1], (*v)[2]};
}

void PrimitiveModel::set(const std::string& name, std::vector<double> values) {
  for (NamedParam& p : params) {
    if (p.name == name) {
      p.values = std::move(values);
      return;
    }
  }
  params.push_back({name, std::move(values)});
}

void PrimitiveModel::set(const std::string& name, const Eigen::Vector3d& v) {
  set(name, std::vector<double>{v.x(), v.y(), v.z()});
}

const char* to_string(GraspKind kind) {
  switch (kind) {
    case GraspKind::kTop:
      return "top";
    case GraspKind::kSide:
      return "side";
    case GraspKind::kPinch:
      return "pinch";
  }
  return "top";
}

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::kPrimitive:
      return "primitive";
    case PluginKind::kRobotAdapter:
      return "robot";
    case PluginKind::kIntentScorer:
      return "intent_scorer";
    case PluginKind::kSegmenter:
      return "segmenter";
  }
  return "unknown";
}

}  // namespace primgrasp
