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

void PrimitiveModel::set(const std::string& name, std::vector<double> values,
                         ParamType param_type) {
  for (NamedParam& p : params) {
    if (p.name == name) {
      p.values = std::move(values);
      p.type = param_type;
      return;
    }
  }
  params.push_back({name, std::move(values), param_type});
}

void PrimitiveModel::set(const std::string& name, const Eigen::Vector3d& v, ParamType param_type) {
  set(name, std::vector<double>{v.x(), v.y(), v.z()}, param_type);
}

namespace {
constexpr ParamType kParamTypes[] = {
    ParamType::kValues,  ParamType::kLength,    ParamType::kLengths,
    ParamType::kPoint,   ParamType::kDirection, ParamType::kRotation,
    ParamType::kBoolean, ParamType::kCount,     ParamType::kIndices};
}  // namespace

const char* to_string(ParamType type) {
  switch (type) {
    case ParamType::kValues:
      return "values";
    case ParamType::kLength:
      return "length";
    case ParamType::kLengths:
      return "lengths";
    case ParamType::kPoint:
      return "point";
    case ParamType::kDirection:
      return "direction";
    case ParamType::kRotation:
      return "rotation";
    case ParamType::kBoolean:
      return "boolean";
    case ParamType::kCount:
      return "count";
    case ParamType::kIndices:
      return "indices";
  }
  return "values";
}

bool param_type_from_string(std::string_view name, ParamType& type) {
  for (const ParamType t : kParamTypes) {
    if (name == to_string(t)) {
      type = t;
      return true;
    }
  }
  return false;
}

const char* unit_of(ParamType type) {
  switch (type) {
    case ParamType::kLength:
    case ParamType::kLengths:
    case ParamType::kPoint:
      return "m";
    case ParamType::kDirection:
    case ParamType::kRotation:
      return "1";
    case ParamType::kValues:
    case ParamType::kBoolean:
    case ParamType::kCount:
    case ParamType::kIndices:
      return "";
  }
  return "";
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

namespace {
constexpr MissingGraspReason kMissingGraspReasons[] = {
    MissingGraspReason::kWiderThanGripper,   MissingGraspReason::kFaceNotFound,
    MissingGraspReason::kDegenerateGeometry, MissingGraspReason::kInvalidModel,
    MissingGraspReason::kRobotRefused,       MissingGraspReason::kOther};
}  // namespace

const char* to_string(MissingGraspReason reason) {
  switch (reason) {
    case MissingGraspReason::kWiderThanGripper:
      return "wider_than_gripper";
    case MissingGraspReason::kFaceNotFound:
      return "face_not_found";
    case MissingGraspReason::kDegenerateGeometry:
      return "degenerate_geometry";
    case MissingGraspReason::kInvalidModel:
      return "invalid_model";
    case MissingGraspReason::kRobotRefused:
      return "robot_refused";
    case MissingGraspReason::kOther:
      return "other";
  }
  return "other";
}

bool missing_grasp_reason_from_string(std::string_view code, MissingGraspReason& reason) {
  for (const MissingGraspReason r : kMissingGraspReasons) {
    if (code == to_string(r)) {
      reason = r;
      return true;
    }
  }
  return false;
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
    case PluginKind::kGraspStrategy:
      return "grasp_strategy";
  }
  return "unknown";
}

}  // namespace primgrasp
