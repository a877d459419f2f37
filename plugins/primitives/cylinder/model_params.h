// model_params.h -- reading and writing PrimitiveModel parameters inside the plugin.
//
// Inline on purpose: PrimitiveModel's own find/scalar/vec3/set are defined in the core but not
// exported from libprimgrasp_core.so (types.h carries no PRIMGRASP_EXPORT), so a plugin module
// cannot call them.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/types.h"

namespace primgrasp::cylinder_detail {

inline const std::vector<double>* find_param(const PrimitiveModel& m, std::string_view name) {
  for (const NamedParam& p : m.params) {
    if (p.name == name) return &p.values;
  }
  return nullptr;
}

inline double scalar_param(const PrimitiveModel& m, std::string_view name) {
  const std::vector<double>* v = find_param(m, name);
  return (v != nullptr && v->size() == 1) ? (*v)[0] : kNaN;
}

inline Eigen::Vector3d vec3_param(const PrimitiveModel& m, std::string_view name) {
  const std::vector<double>* v = find_param(m, name);
  if (v == nullptr || v->size() != 3) return Eigen::Vector3d::Constant(kNaN);
  return {(*v)[0], (*v)[1], (*v)[2]};
}

// Appends (the fit sets each name once, in the documented order).
inline void add_param(PrimitiveModel& m, const std::string& name, std::vector<double> values) {
  m.params.push_back({name, std::move(values)});
}
inline void add_param(PrimitiveModel& m, const std::string& name, const Eigen::Vector3d& v) {
  add_param(m, name, std::vector<double>{v.x(), v.y(), v.z()});
}

}  // namespace primgrasp::cylinder_detail
