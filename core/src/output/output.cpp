#include "primgrasp/output.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Geometry>

#include "primgrasp/provenance.h"

namespace primgrasp {
namespace {

using nlohmann::json;

// Non-finite numbers become null: JSON has no NaN, and a reader must see "unknown".
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json vec(const Eigen::Vector3d& v) {
  return json::array({number(v.x()), number(v.y()), number(v.z())});
}

json matrix_rows(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(number(m(r, c)));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The rotation of `m` as a unit quaternion [x, y, z, w] (ROS order) with w >= 0; nulls when the
// matrix is not finite.
json quaternion_xyzw(const Eigen::Matrix4d& m) {
  if (!m.allFinite()) return json::array({nullptr, nullptr, nullptr, nullptr});
  Eigen::Quaterniond q(Eigen::Matrix3d(m.block<3, 3>(0, 0)));
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return json::array({number(q.x()), number(q.y()), number(q.z()), number(q.w())});
}

// `name` as 4x4 rows, and beside it `name_position` and `name_orientation` (xyzw).
void put_transform(json& j, const std::string& name, const Eigen::Matrix4d& m) {
  j[name] = matrix_rows(m);
  j[name + "_position"] = vec(m.block<3, 1>(0, 3));
  j[name + "_orientation"] = quaternion_xyzw(m);
}

json collision_json(const GraspCollision& c) {
  return json{
      {"free", c.free},       {"support_plane", c.support_plane}, {"own_object", c.own_object},
      {"objects", c.objects}, {"unsegmented", c.unsegmented},     {"travel", number(c.travel)}};
}

json grasp_json(const Grasp& g) {
  json j{{"kind", to_string(g.kind)},       {"label", g.label}, {"g_p", vec(g.g_p)},
         {"g_p_offset", vec(g.g_p_offset)}, {"g1", vec(g.g1)},  {"g2", vec(g.g2)}};
  put_transform(j, "pose", g.pose);
  put_transform(j, "pre_grasp", g.pre_grasp);
  j["object_width"] = number(g.object_width);
  j["fits_gripper"] = g.fits_gripper;
  j["score"] = number(g.score);
  if (g.collision.checked) j["collision"] = collision_json(g.collision);
  if (!g.strategy.empty()) j["strategy"] = g.strategy;  // schema 1.4
  return j;
}

json robot_json(const RobotDescription& r) {
  json j{{"name", r.name},
         {"adapter", r.adapter},
         {"adapter_version", r.adapter_version},
         {"max_opening", number(r.max_opening)},
         {"min_opening", number(r.min_opening)},
         {"finger_offset", number(r.finger_offset)},
         {"tool_frame", {{"approach", r.approach_axis}, {"closing", r.closing_axis}}}};
  if (!r.gripper_file.empty()) j["gripper_file"] = r.gripper_file;
  return j;
}

// generator, robot, plugins, config: what produced the detection.
void put_provenance(json& doc, const Provenance& p, bool embed_config) {
  doc["generator"] = {{"name", "primgrasp"}, {"version", p.version}};
  doc["robot"] = robot_json(p.robot);
  json plugins = json::array();
  for (const PluginUse& u : p.plugins) {
    plugins.push_back(
        {{"kind", u.kind}, {"name", u.name}, {"version", u.version}, {"file", u.file}});
  }
  doc["plugins"] = std::move(plugins);
  doc["config"] = {{"source", p.config_source}, {"digest", p.config_digest}};
  if (embed_config) doc["config"]["effective"] = p.config;
}

// The number of values a type has, 0 for any count.
std::size_t layout_size(ParamType type) {
  switch (type) {
    case ParamType::kLength:
    case ParamType::kBoolean:
    case ParamType::kCount:
      return 1;
    case ParamType::kPoint:
    case ParamType::kDirection:
      return 3;
    case ParamType::kRotation:
      return 9;
    default:
      return 0;
  }
}

// The type a parameter is written as: its own, or "values" when its values do not have the
// type's layout (a count that is not an integer, a boolean other than 0 or 1, ...).
ParamType written_type(const NamedParam& p) {
  const std::size_t size = layout_size(p.type);
  if (size != 0 && p.values.size() != size) return ParamType::kValues;
  const auto integral = [](double v) { return std::isfinite(v) && v >= 0.0 && v == std::floor(v); };
  if ((p.type == ParamType::kCount || p.type == ParamType::kIndices) &&
      !std::all_of(p.values.begin(), p.values.end(), integral)) {
    return ParamType::kValues;
  }
  if (p.type == ParamType::kBoolean && p.values[0] != 0.0 && p.values[0] != 1.0) {
    return ParamType::kValues;
  }
  return p.type;
}

// {"type", "unit" (when it has one), "value"}: a scalar for length, boolean and count, integers
// for count and indices, numbers (null when not finite) otherwise.
json typed_param(const NamedParam& p) {
  const ParamType type = written_type(p);
  json value = json::array();
  switch (type) {
    case ParamType::kLength:
      value = number(p.values[0]);
      break;
    case ParamType::kBoolean:
      value = p.values[0] == 1.0;
      break;
    case ParamType::kCount:
      value = static_cast<std::uint64_t>(p.values[0]);
      break;
    case ParamType::kIndices:
      for (double v : p.values) value.push_back(static_cast<std::uint64_t>(v));
      break;
    default:
      for (double v : p.values) value.push_back(number(v));
  }
  json j{{"type", to_string(type)}, {"value", std::move(value)}};
  if (*unit_of(type) != '\0') j["unit"] = unit_of(type);
  return j;
}

// `params`: every parameter but the index lists, as number arrays (as schema 1.2 had them);
// `parameters`: every parameter typed, the index lists only with --indices (schema 1.3).
json primitive_json(const PrimitiveModel& m, bool with_indices) {
  json params = json::object(), typed = json::object();
  for (const NamedParam& p : m.params) {
    if (p.type == ParamType::kIndices) {
      if (with_indices) typed[p.name] = typed_param(p);
      continue;
    }
    json values = json::array();
    for (double v : p.values) values.push_back(number(v));
    params[p.name] = std::move(values);
    typed[p.name] = typed_param(p);
  }
  return json{{"type", m.type},
              {"params", std::move(params)},
              {"parameters", std::move(typed)},
              {"rmse", number(m.rmse)},
              {"num_inliers", m.inliers.size()}};
}

json object_json(const DetectedObject& o, bool with_indices) {
  json obj{{"id", o.id},
           {"num_points", o.num_points},
           {"centroid", vec(o.centroid)},
           {"delta", number(o.delta)}};
  if (!o.band.empty()) obj["band"] = o.band;
  if (!o.explained.empty()) {
    json explained = json::object();
    for (const auto& [name, fraction] : o.explained) explained[name] = number(fraction);
    obj["explained"] = std::move(explained);
  }
  if (with_indices) obj["indices"] = o.indices;
  if (o.primitive) {
    obj["primitive"] = primitive_json(*o.primitive, with_indices);
  } else {
    obj["primitive"] = nullptr;
    obj["no_primitive_reason"] = o.no_primitive_reason;
  }
  json grasps = json::array();
  for (const Grasp& g : o.grasps) grasps.push_back(grasp_json(g));
  obj["grasps"] = std::move(grasps);
  if (o.primitive) {  // without one, no_primitive_reason says why there is no grasp
    json missing = json::array();
    for (const MissingGrasp& m : o.missing_grasps) {
      json entry{{"label", m.label}, {"reason", to_string(m.reason)}, {"message", m.message}};
      if (!m.strategy.empty()) entry["strategy"] = m.strategy;  // schema 1.4
      missing.push_back(std::move(entry));
    }
    obj["missing_grasps"] = std::move(missing);
  }
  // The detector orders every object's grasps; a Detection built otherwise may have no order.
  if (o.grasp_order.size() == o.grasps.size()) obj["grasp_order"] = o.grasp_order;
  return obj;
}

}  // namespace

json detection_to_json(const Detection& d, bool with_indices) {
  DetectionJsonOptions options;
  options.indices = with_indices;
  return detection_to_json(d, options);
}

std::string detection_json_text(const Detection& d, const DetectionJsonOptions& options) {
  // A path is bytes; what is not UTF-8 in it becomes U+FFFD instead of an exception.
  return detection_to_json(d, options).dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

json detection_to_json(const Detection& d, const DetectionJsonOptions& options) {
  const bool with_indices = options.indices;
  json objects = json::array();
  for (const DetectedObject& o : d.objects) objects.push_back(object_json(o, with_indices));

  json timing = json::object();
  for (const StageTiming& t : d.timing_ms) timing[t.stage] = t.ms;
  timing["total"] = d.total_ms;

  const SupportPlane& sp = d.support_plane;
  json plane = nullptr;
  if (sp.found) {
    plane = json{
        {"normal", vec(sp.normal)}, {"offset", number(sp.offset)}, {"inliers", sp.inliers.size()}};
  }

  json frame{{"source", d.frame_source}};
  put_transform(frame, "camera_to_base", d.camera_to_base);
  json doc{{"schema_version", kDetectionSchemaVersion},
           {"input",
            {{"path", d.input.path},
             {"points", d.input.points},
             {"organized", d.input.organized},
             {"width", d.input.width},
             {"height", d.input.height}}},
           {"frame", std::move(frame)},
           {"support_plane", std::move(plane)},
           {"objects", std::move(objects)},
           {"timing_ms", std::move(timing)}};
  if (d.provenance) put_provenance(doc, *d.provenance, options.embed_config);
  return doc;
}

}  // namespace primgrasp
