// The conformance kit's checks (primgrasp/testing/conformance.h), compiled once into
// primgrasp::conformance so that a plugin's test includes no valijson and few templates.
#include "primgrasp/testing/conformance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

#include "primgrasp/config.h"

namespace primgrasp::testing {

namespace detail {

Eigen::Vector3d vec3(const nlohmann::json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) {
    throw std::invalid_argument("conformance case: `" + key + "` expected [x, y, z], got " +
                                j.dump());
  }
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

void put(std::string& s, const Eigen::MatrixXd& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) s += hex(m.data()[i]) + ",";
  s += ";";
}

// A bit-exact fingerprint of a fit and its grasps, for the determinism and thread checks.
std::string fingerprint(const FitResult& r, const std::vector<Grasp>& grasps) {
  std::string s = std::to_string(static_cast<int>(r.status.code)) + r.status.message + "|";
  if (r.status.ok()) {
    s += r.model.type + "|";
    for (const NamedParam& p : r.model.params) {
      s += p.name + ":";
      for (double v : p.values) s += hex(v) + ",";
    }
    for (int i : r.model.inliers) s += std::to_string(i) + ",";
    s += hex(r.model.rmse) + "|";
  }
  for (const Grasp& g : grasps) {
    s += g.label + std::to_string(static_cast<int>(g.kind)) + ":";
    put(s, g.g_p);
    put(s, g.g_p_offset);
    put(s, g.g1);
    put(s, g.g2);
    put(s, g.pose);
    put(s, g.pre_grasp);
    s += hex(g.object_width) + (g.fits_gripper ? "y" : "n") + hex(g.score) + "|";
  }
  return s;
}

std::string fingerprint(const Grasp& g) {
  return fingerprint(FitResult{}, {g});
}

// What is wrong with a parameter's values for its type (primgrasp/types.h), or "".
std::string param_layout_error(const NamedParam& p, std::size_t cluster_points) {
  const std::vector<double>& v = p.values;
  const auto integral = [](double x) { return std::isfinite(x) && x >= 0.0 && x == std::floor(x); };
  switch (p.type) {
    case ParamType::kLength:
      return v.size() == 1 && v[0] >= 0.0 ? "" : "expected one length >= 0";
    case ParamType::kLengths:
      return std::all_of(v.begin(), v.end(), [](double x) { return x >= 0.0; })
                 ? ""
                 : "expected lengths >= 0";
    case ParamType::kPoint:
      return v.size() == 3 ? "" : "expected 3 values";
    case ParamType::kDirection: {
      if (v.size() != 3) return "expected 3 values";
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      return n == 0.0 || std::abs(n - 1.0) <= 1e-6 ? "" : "expected a unit vector or 0 0 0";
    }
    case ParamType::kRotation: {
      if (v.size() != 9) return "expected 9 values";
      const Eigen::Matrix3d m =
          Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
      const double off = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      return off <= 1e-6 ? "" : "expected an orthonormal 3x3 matrix, row by row";
    }
    case ParamType::kBoolean:
      return v.size() == 1 && (v[0] == 0.0 || v[0] == 1.0) ? "" : "expected one 0 or 1";
    case ParamType::kCount:
      return v.size() == 1 && integral(v[0]) ? "" : "expected one integer >= 0";
    case ParamType::kIndices:
      return std::all_of(v.begin(), v.end(),
                         [&](double x) { return integral(x) && x < cluster_points; })
                 ? ""
                 : "expected integer indices into the cluster's points";
    case ParamType::kValues:
      return "";
  }
  return "";
}

// The first field in which two fit results differ, bit for bit (a failed fit's model included),
// or "" when they are the same.
std::string fit_difference(const FitResult& a, const FitResult& b) {
  if (a.status.code != b.status.code || a.status.message != b.status.message) {
    return "status `" + a.status.message + "` vs `" + b.status.message + "`";
  }
  if (a.model.type != b.model.type) return "type `" + a.model.type + "` vs `" + b.model.type + "`";
  if (a.model.params.size() != b.model.params.size()) {
    return std::to_string(a.model.params.size()) + " params vs " +
           std::to_string(b.model.params.size());
  }
  for (std::size_t i = 0; i < a.model.params.size(); ++i) {
    const NamedParam& x = a.model.params[i];
    const NamedParam& y = b.model.params[i];
    bool same = x.name == y.name && x.type == y.type && x.values.size() == y.values.size();
    for (std::size_t k = 0; same && k < x.values.size(); ++k) {
      same = hex(x.values[k]) == hex(y.values[k]);
    }
    if (!same) return "param " + std::to_string(i) + " `" + x.name + "` vs `" + y.name + "`";
  }
  if (a.model.inliers != b.model.inliers) return "inliers";
  if (hex(a.model.rmse) != hex(b.model.rmse)) return "rmse";
  return "";
}

// A result no fit makes: status, type, parameters, inliers and rmse that fit_into must all
// write over.
FitResult stale_fit_result() {
  FitResult r;
  r.status = Status::Error(Status::Code::kNoModel, "a stale result from an earlier fit");
  r.model.type = "stale";
  for (int i = 0; i < 12; ++i) {
    r.model.params.push_back({"stale_parameter_" + std::to_string(i), {1.0, 2.0, 3.0, 4.0}});
  }
  r.model.inliers = {0, 1, 2, 3, 4, 5, 6, 7};
  r.model.rmse = 1.0;
  return r;
}

double bbox_distance(const Eigen::Vector3d& p, const Cluster& c) {
  if (c.points.empty()) return std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo = c.points.front(), hi = c.points.front();
  for (const Eigen::Vector3d& q : c.points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d outside = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return outside.norm();
}

std::string str(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.transpose() << ")";
  return s.str();
}

}  // namespace detail

Sample sample_from_json(const nlohmann::json& j) {
  Sample s;
  s.shape = j.value("shape", s.shape);
  if (j.contains("center")) s.center = detail::vec3(j["center"], "center");
  if (j.contains("axis")) s.axis = detail::vec3(j["axis"], "axis");
  if (j.contains("size")) s.size = detail::vec3(j["size"], "size");
  if (j.contains("semi_axes")) s.semi_axes = detail::vec3(j["semi_axes"], "semi_axes");
  s.radius = j.value("radius", s.radius);
  s.height = j.value("height", s.height);
  s.yaw_deg = j.value("yaw_deg", s.yaw_deg);
  s.sampling.spacing = j.value("spacing", s.sampling.spacing);
  s.sampling.noise = j.value("noise", s.sampling.noise);
  s.sampling.seed = j.value("seed", s.sampling.seed);
  if (j.contains("view")) s.sampling.view = detail::vec3(j["view"], "view");
  return s;
}

PluginCase case_from_json(const nlohmann::json& j) {
  PluginCase c;
  if (!j.is_object() || !j.contains("name") || !j["name"].is_string()) {
    throw std::invalid_argument("conformance case: expected an object with a `name`, got " +
                                j.dump());
  }
  c.name = j["name"].get<std::string>();
  const std::string kind = j.value("kind", std::string("primitive"));
  if (kind == "primitive") {
    c.kind = PluginKind::kPrimitive;
  } else if (kind == "robot") {
    c.kind = PluginKind::kRobotAdapter;
  } else if (kind == "grasp_strategy") {
    c.kind = PluginKind::kGraspStrategy;
  } else {
    throw std::invalid_argument("conformance case `" + c.name +
                                "`: kind expected primitive, grasp_strategy or robot, got " + kind);
  }
  c.primitive = j.value("primitive", c.primitive);
  if (j.contains("primitive_config")) c.primitive_config = j["primitive_config"];
  for (const nlohmann::json& n : j.value("strategies", nlohmann::json::array())) {
    c.strategies.push_back(n.get<std::string>());
  }
  if (j.contains("config")) c.config = j["config"];
  if (j.contains("robot_config")) c.robot_config = j["robot_config"];
  c.robot = j.value("robot", c.robot);
  c.seed = j.value("seed", c.seed);
  c.threads = j.value("threads", c.threads);
  c.expect_grasps = j.value("expect_grasps", c.expect_grasps);
  if (j.contains("tolerances")) {
    const nlohmann::json& t = j["tolerances"];
    c.tolerances.grasp_distance = t.value("grasp_distance", c.tolerances.grasp_distance);
    c.tolerances.rotation = t.value("rotation", c.tolerances.rotation);
    c.tolerances.length = t.value("length", c.tolerances.length);
    c.tolerances.surface_distance = t.value("surface_distance", c.tolerances.surface_distance);
  }
  for (const nlohmann::json& d : j.value("degenerate_may_fit", nlohmann::json::array())) {
    c.degenerate_may_fit.push_back(d.get<std::string>());
  }
  for (const nlohmann::json& s : j.value("samples", nlohmann::json::array())) {
    c.samples.push_back(sample_from_json(s));
  }
  if (c.kind != PluginKind::kRobotAdapter && c.samples.empty()) {
    throw std::invalid_argument("conformance case `" + c.name +
                                "`: a primitive or grasp strategy needs at least one sample");
  }
  if (c.kind == PluginKind::kGraspStrategy && c.primitive.empty()) {
    throw std::invalid_argument("conformance case `" + c.name +
                                "`: a grasp strategy needs the `primitive` that fits its samples");
  }
  return c;
}

std::vector<PluginCase> cases_from_json(const nlohmann::json& doc) {
  const nlohmann::json& list = doc.is_array() ? doc : doc.at("plugins");
  std::vector<PluginCase> cases;
  for (const nlohmann::json& j : list) cases.push_back(case_from_json(j));
  return cases;
}

nlohmann::json fill_schema_defaults(nlohmann::json value, const nlohmann::json& schema) {
  if (!schema.is_object() || !value.is_object() || !schema.contains("properties")) return value;
  for (auto p = schema["properties"].begin(); p != schema["properties"].end(); ++p) {
    const nlohmann::json& ps = p.value();
    if (!ps.is_object()) continue;
    if (!value.contains(p.key())) {
      if (ps.contains("default")) {
        value[p.key()] = ps["default"];
      } else if (ps.value("type", nlohmann::json()) == "object") {
        value[p.key()] = nlohmann::json::object();
      } else {
        continue;
      }
    }
    value[p.key()] = fill_schema_defaults(value[p.key()], ps);
  }
  return value;
}

CheckResult validate_against(const nlohmann::json& schema, const nlohmann::json& value) {
  CheckResult r;
  valijson::Schema parsed;
  try {
    valijson::SchemaParser parser(valijson::SchemaParser::kDraft7);
    valijson::adapters::NlohmannJsonAdapter adapter(schema);
    parser.populateSchema(adapter, parsed);
  } catch (const std::exception& e) {
    r.fail(std::string("schema is not a valid JSON Schema: ") + e.what());
    return r;
  }
  valijson::Validator validator(valijson::Validator::kStrongTypes);
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(value);
  if (!validator.validate(parsed, target, &results)) {
    valijson::ValidationResults::Error e;
    while (results.popError(e)) {
      std::string where;
      for (const std::string& c : e.context) where += c;
      r.fail(where + ": " + e.description);
    }
    if (r.passed()) r.fail("value fails the schema");
  }
  return r;
}

nlohmann::json plugin_config(const std::string& schema_text, const nlohmann::json& overrides) {
  const nlohmann::json schema = nlohmann::json::parse(schema_text);
  nlohmann::json c = overrides.is_object() ? overrides : nlohmann::json::object();
  c = fill_schema_defaults(c, schema);
  const CheckResult v = validate_against(schema, c);
  if (!v.passed()) {
    throw std::invalid_argument("config " + c.dump() + " fails the plugin's schema:\n" +
                                v.message());
  }
  return c;
}

CheckResult check_schema(const std::string& schema_text, PluginKind kind) {
  CheckResult r;
  nlohmann::json schema;
  try {
    schema = nlohmann::json::parse(schema_text);
  } catch (const std::exception& e) {
    r.fail(std::string("config_schema is not JSON: ") + e.what());
    return r;
  }
  if (!schema.is_object()) {
    r.fail("config_schema is not a JSON object");
    return r;
  }
  const nlohmann::json defaults = fill_schema_defaults(nlohmann::json::object(), schema);
  r.merge(validate_against(schema, defaults), "defaults " + defaults.dump() + " fail the schema: ");
  if (kind == PluginKind::kPrimitive) {
    const nlohmann::json band = defaults.value("band", nlohmann::json());
    if (!band.is_array() || band.size() != 2 || !band[0].is_number() || !band[1].is_number()) {
      r.fail("a primitive schema needs a `band` property with a default [lo, hi], got " +
             band.dump());
    } else {
      const double lo = band[0].get<double>(), hi = band[1].get<double>();
      if (!(lo >= 0.0 && lo < hi && hi <= 1.0)) {
        r.fail("default band " + band.dump() + " is not 0 <= lo < hi <= 1");
      }
    }
  }
  r.merge(check_schema_documented(schema_text), "");
  return r;
}

CheckResult check_schema_documented(const std::string& schema_text) {
  CheckResult r;
  const nlohmann::json schema = nlohmann::json::parse(schema_text, nullptr, false);
  if (schema.is_object() && schema.contains("properties") && schema["properties"].is_object()) {
    for (auto p = schema["properties"].begin(); p != schema["properties"].end(); ++p) {
      if (!p.value().is_object() || !p.value().contains("description")) {
        r.fail("property `" + p.key() + "` has no description");
      }
    }
  }
  return r;
}

// ---- descriptor --------------------------------------------------------------------------------

namespace detail {
// A descriptor that is not null and has this ABI version: nothing else is read otherwise, and
// the ABI failure stands alone.
bool descriptor_readable(const PluginDescriptor* d, CheckResult& r) {
  if (d == nullptr) {
    r.fail("descriptor is null");
    return false;
  }
  if (d->abi_version != kPluginAbiVersion) {
    r.fail("abi_version " + std::to_string(d->abi_version) + ", expected " +
           std::to_string(kPluginAbiVersion));
    return false;
  }
  return true;
}

// A name [a-z0-9_]+ and a version x.y.z.
void check_descriptor_name_version(const PluginDescriptor& d, CheckResult& r) {
  const std::string name = d.name ? d.name : "";
  if (!std::regex_match(name, std::regex("[a-z0-9_]+"))) {
    r.fail("name '" + name + "' is not [a-z0-9_]+");
  }
  const std::string version = d.version ? d.version : "";
  if (!std::regex_match(version, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+([-+].*)?"))) {
    r.fail("version '" + version + "' is not a semantic version x.y.z");
  }
}
}  // namespace detail

CheckResult check_descriptor(const PluginDescriptor* d) {
  CheckResult r;
  if (!detail::descriptor_readable(d, r)) return r;
  detail::check_descriptor_name_version(*d, r);
  if (d->config_schema == nullptr) r.fail("config_schema is null");
  // Each kind's factory set, and no other.
  const bool primitive = d->make_primitive != nullptr, robot = d->make_robot_adapter != nullptr,
             scorer = d->make_intent_scorer != nullptr, segmenter = d->make_segmenter != nullptr,
             strategy = d->make_grasp_strategy != nullptr;
  const int factories = primitive + robot + scorer + segmenter + strategy;
  bool own = false;
  switch (d->kind) {
    case PluginKind::kPrimitive:
      own = primitive;
      break;
    case PluginKind::kRobotAdapter:
      own = robot;
      break;
    case PluginKind::kIntentScorer:
      own = scorer;
      break;
    case PluginKind::kSegmenter:
      own = segmenter;
      break;
    case PluginKind::kGraspStrategy:
      own = strategy;
      if (d->serves == nullptr ||
          !std::regex_match(std::string(d->serves), std::regex("[a-z0-9_]+( [a-z0-9_]+)*"))) {
        r.fail("serves is not primitive types [a-z0-9_]+ separated by single spaces");
      }
      break;
    default:
      r.fail("unknown kind " + std::to_string(static_cast<std::uint32_t>(d->kind)));
      return r;
  }
  const std::string kind = to_string(d->kind);
  if (!own) r.fail(kind + " with a null make_" + (kind == "robot" ? "robot_adapter" : kind));
  if (factories > (own ? 1 : 0)) r.fail(kind + " that also sets another kind's factory");
  return r;
}

CheckResult check_descriptor(const PluginInfo& info, PluginKind kind, const std::string& name) {
  CheckResult r;
  if (info.abi_version != kPluginAbiVersion) {
    r.fail("abi_version " + std::to_string(info.abi_version) + ", expected " +
           std::to_string(kPluginAbiVersion));
  }
  if (info.kind != kind) r.fail(std::string("kind is ") + to_string(info.kind));
  if (info.name != name) r.fail("name '" + info.name + "', expected '" + name + "'");
  if (!std::regex_match(info.version, std::regex("[0-9]+\\.[0-9]+\\.[0-9]+([-+].*)?"))) {
    r.fail("version '" + info.version + "' is not a semantic version x.y.z");
  }
  if (info.file.empty()) r.fail("no file reported");
  if (kind == PluginKind::kGraspStrategy && info.serves.empty()) r.fail("serves no type");
  return r;
}

CheckResult check_pose(const Eigen::Matrix4d& pose, double tol) {
  CheckResult r;
  if (!pose.allFinite()) {
    r.fail("pose is not finite");
    return r;
  }
  if (!pose.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12)) {
    r.fail("pose bottom row is not (0 0 0 1)");
  }
  const Eigen::Matrix3d R = pose.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > tol)
    r.fail("rotation is not orthonormal (max |R^T R - I| = " + std::to_string(orth) + ")");
  const double det = R.determinant();
  if (std::abs(det - 1.0) > tol)
    r.fail("rotation is not right-handed (det = " + std::to_string(det) + ")");
  return r;
}

CheckResult check_grasp(const Grasp& g, const RobotAdapter& robot, const Tolerances& tol) {
  CheckResult r;
  r.merge(check_pose(g.pose, tol.rotation), "pose: ");
  r.merge(check_pose(g.pre_grasp, tol.rotation), "pre_grasp: ");
  if (!g.g_p.allFinite() || !g.g_p_offset.allFinite() || !g.g1.allFinite() || !g.g2.allFinite()) {
    r.fail("g_p, g'_p, g1 or g2 is not finite");
    return r;
  }
  if (!r.passed()) return r;
  if ((g.pose.topRightCorner<3, 1>() - g.g_p).norm() > tol.length) {
    r.fail("pose origin " + detail::str(g.pose.topRightCorner<3, 1>()) + " is not g_p " +
           detail::str(g.g_p));
  }
  if (!g.pre_grasp.topLeftCorner<3, 3>().isApprox(g.pose.topLeftCorner<3, 3>(), 1e-9)) {
    r.fail("pre_grasp rotation differs from the pose's");
  }
  const double omega = robot.max_opening();
  const double gap = (g.g2 - g.g1).norm();
  if (std::abs(gap - omega) > tol.length) {
    r.fail("|g1 - g2| = " + std::to_string(gap) + " m, expected Omega = " + std::to_string(omega));
  }
  if ((0.5 * (g.g1 + g.g2) - g.g_p_offset).norm() > tol.length) {
    r.fail("g'_p " + detail::str(g.g_p_offset) + " is not the midpoint of g1 and g2");
  }
  if (g.fits_gripper && std::isfinite(g.object_width) && g.object_width > omega + tol.length) {
    r.fail("fits_gripper with object_width " + std::to_string(g.object_width) +
           " m > Omega = " + std::to_string(omega));
  }
  if (!(g.score >= 0.0 && g.score <= 1.0))
    r.fail("score " + std::to_string(g.score) + " not in [0, 1]");
  return r;
}

CheckResult check_model(const FitResult& fit, const Primitive& primitive, const Cluster& cluster) {
  CheckResult r;
  if (!fit.status.ok()) return r;
  if (fit.model.type != primitive.type()) {
    r.fail("model type '" + fit.model.type + "', expected '" + primitive.type() + "'");
  }
  if (fit.model.params.empty()) r.fail("model has no parameters");
  for (const NamedParam& p : fit.model.params) {
    for (double v : p.values) {
      if (!std::isfinite(v)) r.fail("parameter `" + p.name + "` is not finite");
    }
    const std::string layout = detail::param_layout_error(p, cluster.points.size());
    if (!layout.empty())
      r.fail("parameter `" + p.name + "` (" + to_string(p.type) + "): " + layout);
  }
  for (int i : fit.model.inliers) {
    if (i < 0 || static_cast<std::size_t>(i) >= cluster.points.size()) {
      r.fail("inlier index " + std::to_string(i) + " outside the cluster");
      break;
    }
  }
  if (!(std::isfinite(fit.model.rmse) && fit.model.rmse >= 0.0)) {
    r.fail("rmse " + std::to_string(fit.model.rmse) + " is not finite and >= 0");
  }
  return r;
}

Outcome run_primitive(const Primitive& p, const Grasping& grasping, const Cluster& c,
                      std::uint64_t seed) {
  Outcome o;
  try {
    o.fit = p.fit(c, FitContext{seed});
    for (const GraspStrategy* s : grasping.strategies) {
      if (!o.fit.status.ok()) break;
      GraspSet made = s->generate(o.fit.model, c, *grasping.robot);
      for (Grasp& g : made.grasps) o.grasps.push_back(std::move(g));
      for (MissingGrasp& m : made.missing) o.missing.push_back(std::move(m));
    }
  } catch (const std::exception& e) {
    o.error = std::string("threw: ") + e.what();
  } catch (...) {
    o.error = "threw a non-std exception";
  }
  return o;
}

CheckResult check_missing_grasps(const std::vector<Grasp>& grasps,
                                 const std::vector<MissingGrasp>& missing) {
  CheckResult r;
  std::vector<std::string> labels;
  for (const MissingGrasp& m : missing) {
    const std::string who = "missing group '" + m.label + "': ";
    const bool named = !m.label.empty() && std::all_of(m.label.begin(), m.label.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
    if (!named) r.fail(who + "label is not [a-z0-9_]+");
    if (std::find(labels.begin(), labels.end(), m.label) != labels.end()) {
      r.fail(who + "listed twice");
    }
    labels.push_back(m.label);
    for (const Grasp& g : grasps) {
      if (g.label == m.label) r.fail(who + "also made as a grasp");
    }
    if (m.message.empty() || m.message.find('\n') != std::string::npos) {
      r.fail(who + "message is not one non-empty line");
    }
  }
  if (grasps.empty() && missing.empty()) {
    r.fail("no grasp made and no missing group says why (GraspSet::missing)");
  }
  return r;
}

namespace detail {

// The groups not made, for the determinism and thread checks.
std::string missing_fingerprint(const std::vector<MissingGrasp>& missing) {
  std::string s;
  for (const MissingGrasp& m : missing) {
    s += m.label + "/" + to_string(m.reason) + "/" + m.message + "|";
  }
  return s;
}

// A compared fit (FitContext::for_comparison) completed by complete() equals the plain fit
// `plain`, parameter for parameter.
CheckResult check_completed_fit(const Primitive& p, const Cluster& c, std::uint64_t seed,
                                const FitResult& plain) {
  CheckResult r;
  try {
    FitContext compared{seed};
    compared.for_comparison = true;
    FitResult partial = p.fit(c, compared);
    if (!partial.status.ok()) {
      r.fail("fit with for_comparison failed where the plain fit did not: " +
             partial.status.message);
      return r;
    }
    const Status done = p.complete(partial.model, c, FitContext{seed});
    if (!done.ok()) {
      r.fail("complete() failed: " + done.message);
    } else if (partial.model.params.size() != plain.model.params.size()) {
      r.fail("complete(): " + std::to_string(partial.model.params.size()) +
             " params, the plain fit has " + std::to_string(plain.model.params.size()));
    } else {
      for (std::size_t i = 0; i < partial.model.params.size(); ++i) {
        const NamedParam& a = partial.model.params[i];
        const NamedParam& b = plain.model.params[i];
        if (a.name != b.name || a.values != b.values || a.type != b.type) {
          r.fail("complete(): param " + std::to_string(i) + " `" + a.name +
                 "` differs from the plain fit's `" + b.name + "`");
          break;
        }
      }
    }
  } catch (const std::exception& e) {
    r.fail(std::string("for_comparison / complete() threw: ") + e.what());
  }
  return r;
}

// fit_into over a stale result, and again over its own result, writes every field: the result
// equals `fresh`, the fit into a new FitResult. With `model`, surface_distances_into over a
// stale vector equals the distances into a new one.
CheckResult check_written_over(const Primitive& p, const Cluster& c, std::uint64_t seed,
                               const FitResult& fresh, const PrimitiveModel* model) {
  CheckResult r;
  try {
    FitResult into = stale_fit_result();
    for (int pass = 0; pass < 2; ++pass) {
      p.fit_into(c, FitContext{seed}, into);
      const std::string diff = fit_difference(into, fresh);
      if (!diff.empty()) {
        r.fail(std::string("fit_into over ") + (pass == 0 ? "a stale" : "its own") +
               " result differs from a fit into a new one: " + diff);
      }
    }
    if (model != nullptr) {
      std::vector<double> d = {-1.0, -2.0, -3.0};
      p.surface_distances_into(*model, c.points, d);
      if (d != p.surface_distances(*model, c.points)) {
        r.fail("surface_distances_into over a stale vector differs from one into a new vector");
      }
    }
  } catch (const std::exception& e) {
    r.fail(std::string("fit_into / surface_distances_into threw: ") + e.what());
  }
  return r;
}

// Fit comparison (optional: no distances means the primitive does not take part): one finite
// distance >= 0 per point, the median of the inliers' within tolerances.surface_distance.
CheckResult check_surface_distances(const Primitive& p, const Cluster& c,
                                    const PrimitiveModel& model, double tolerance) {
  CheckResult r;
  const std::vector<double> dist = p.surface_distances(model, c.points);
  if (dist.empty()) return r;
  if (dist.size() != c.points.size()) {
    r.fail("surface_distances: " + std::to_string(dist.size()) + " values for " +
           std::to_string(c.points.size()) + " points");
    return r;
  }
  if (!std::all_of(dist.begin(), dist.end(),
                   [](double v) { return std::isfinite(v) && v >= 0.0; })) {
    r.fail("surface_distances: a value is not finite and >= 0");
    return r;
  }
  std::vector<double> in;
  for (int i : model.inliers) {
    if (i >= 0 && static_cast<std::size_t>(i) < dist.size()) in.push_back(dist[i]);
  }
  if (in.empty()) return r;
  std::nth_element(in.begin(), in.begin() + in.size() / 2, in.end());
  const double median = in[in.size() / 2];
  if (median > tolerance) {
    r.fail("surface_distances: the inliers' median distance " + std::to_string(median) +
           " m exceeds " + std::to_string(tolerance));
  }
  return r;
}

// At least one grasp (unless expect_grasps is false), labels unique, each grasp valid
// (check_grasp) and with g_p within tolerances.grasp_distance of the cluster's bounding box.
CheckResult check_sample_grasps(const std::vector<Grasp>& grasps, const RobotAdapter& robot,
                                const Cluster& c, const PluginCase& pc) {
  CheckResult r;
  if (pc.expect_grasps && grasps.empty()) r.fail("no grasp");
  std::vector<std::string> labels;
  for (const Grasp& g : grasps) {
    const std::string who = "grasp '" + g.label + "': ";
    if (std::find(labels.begin(), labels.end(), g.label) != labels.end()) {
      r.fail(who + "label repeated");
    }
    labels.push_back(g.label);
    r.merge(check_grasp(g, robot, pc.tolerances), who);
    if (g.g_p.allFinite()) {
      const double d = bbox_distance(g.g_p, c);
      if (d > pc.tolerances.grasp_distance) {
        r.fail(who + "g_p " + str(g.g_p) + " is " + std::to_string(d) +
               " m from the cluster's bounding box (tolerance " +
               std::to_string(pc.tolerances.grasp_distance) + ")");
      }
    }
  }
  return r;
}

}  // namespace detail

CheckResult check_sample(const Primitive& p, const Grasping& grasping, const Cluster& c,
                         const PluginCase& pc) {
  CheckResult r;
  const Band band = p.band();
  if (!(band.lo >= 0.0 && band.lo < band.hi && band.hi <= 1.0)) {
    r.fail("band [" + std::to_string(band.lo) + ", " + std::to_string(band.hi) + "] invalid");
  }
  const Outcome o = run_primitive(p, grasping, c, pc.seed);
  if (!o.error.empty()) {
    r.fail(o.error);
    return r;
  }
  if (!o.fit.status.ok()) {
    r.fail(std::string("fit failed: ") + to_string(o.fit.status.code) + ": " +
           o.fit.status.message);
    return r;
  }
  r.merge(check_model(o.fit, p, c), "model: ");
  r.merge(detail::check_completed_fit(p, c, pc.seed, o.fit), "");
  r.merge(detail::check_written_over(p, c, pc.seed, o.fit, &o.fit.model), "");
  r.merge(detail::check_surface_distances(p, c, o.fit.model, pc.tolerances.surface_distance), "");
  if (grasping.strategies.empty()) return r;  // no strategy: nothing grasps the model
  r.merge(detail::check_sample_grasps(o.grasps, *grasping.robot, c, pc), "");
  r.merge(check_missing_grasps(o.grasps, o.missing), "");
  return r;
}

CheckResult check_deterministic(const Primitive& p, const Grasping& grasping, const Cluster& c,
                                std::uint64_t seed) {
  CheckResult r;
  const Outcome a = run_primitive(p, grasping, c, seed);
  const Cluster copy = c;
  const Outcome b = run_primitive(p, grasping, copy, seed);
  if (!a.error.empty()) r.fail(a.error);
  if (detail::fingerprint(a.fit, a.grasps) != detail::fingerprint(b.fit, b.grasps) ||
      detail::missing_fingerprint(a.missing) != detail::missing_fingerprint(b.missing) ||
      a.error != b.error) {
    r.fail("two runs with seed " + std::to_string(seed) + " differ");
  }
  return r;
}

std::vector<DegenerateCase> degenerate_cases() {
  return {{"empty", shapes::empty_cluster()},
          {"3 points", shapes::three_points()},
          {"collinear", shapes::collinear()},
          {"coplanar", shapes::coplanar()},
          {"NaN points", shapes::with_nan(shapes::sphere({0.0, 0.0, 0.05}, 0.04))}};
}

CheckResult check_degenerate(const Primitive& p, const Grasping& grasping, std::uint64_t seed,
                             const std::vector<std::string>& may_fit, const Tolerances& tol) {
  CheckResult r;
  for (const DegenerateCase& d : degenerate_cases()) {
    const Outcome o = run_primitive(p, grasping, d.cluster, seed);
    const bool allowed = std::find(may_fit.begin(), may_fit.end(), d.name) != may_fit.end();
    if (!o.error.empty()) {
      r.fail(d.name + ": " + o.error);
    } else if (o.fit.status.ok() && allowed) {
      r.merge(check_model(o.fit, p, d.cluster), d.name + ": model: ");
      for (const Grasp& g : o.grasps) {
        r.merge(check_grasp(g, *grasping.robot, tol), d.name + ": grasp: ");
      }
      if (!grasping.strategies.empty()) {
        r.merge(check_missing_grasps(o.grasps, o.missing), d.name + ": ");
      }
    } else if (o.fit.status.ok()) {
      r.fail(d.name + ": fit returned ok, expected a non-ok status");
    } else if (o.fit.status.message.empty()) {
      r.fail(d.name + ": non-ok status without a message");
    }
    if (o.error.empty()) {
      r.merge(detail::check_written_over(p, d.cluster, seed, o.fit, nullptr), d.name + ": ");
    }
  }
  return r;
}

std::vector<std::vector<std::string>> run_concurrently(
    int threads, std::size_t n, const std::function<std::string(std::size_t)>& fn) {
  std::vector<std::vector<std::string>> out(static_cast<std::size_t>(threads),
                                            std::vector<std::string>(n));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t i = 0; i < n; ++i) out[t][(i + t) % n] = fn((i + t) % n);
    });
  }
  for (std::thread& th : pool) th.join();
  return out;
}

CheckResult check_thread_safe(const Primitive& p, const Grasping& grasping,
                              const std::vector<Cluster>& clusters, std::uint64_t seed,
                              int threads) {
  CheckResult r;
  auto fp = [&](std::size_t i) {
    const Outcome o = run_primitive(p, grasping, clusters[i], seed);
    return o.error + detail::fingerprint(o.fit, o.grasps) + detail::missing_fingerprint(o.missing);
  };
  std::vector<std::string> serial;
  for (std::size_t i = 0; i < clusters.size(); ++i) serial.push_back(fp(i));
  const auto parallel = run_concurrently(std::max(2, threads), clusters.size(), fp);
  for (std::size_t t = 0; t < parallel.size(); ++t) {
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      if (parallel[t][i] != serial[i]) {
        r.fail("sample " + std::to_string(i) + " from thread " + std::to_string(t) +
               " differs from the serial result");
      }
    }
  }
  return r;
}

// ---- grasp strategies --------------------------------------------------------------------------

CheckResult check_strategy_labels(const Primitive& p, const GraspStrategy& s,
                                  const RobotAdapter& robot, const std::vector<Cluster>& clusters,
                                  std::uint64_t seed) {
  CheckResult r;
  const std::vector<std::string> labels = s.labels(p.type());
  if (labels.empty()) r.fail("labels(\"" + p.type() + "\") is empty");
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!std::regex_match(labels[i], std::regex("[a-z0-9_]+"))) {
      r.fail("label '" + labels[i] + "' is not [a-z0-9_]+");
    }
    if (std::find(labels.begin(), labels.begin() + i, labels[i]) != labels.begin() + i) {
      r.fail("label '" + labels[i] + "' listed twice");
    }
  }
  auto declared = [&](const std::string& l) {
    return std::find(labels.begin(), labels.end(), l) != labels.end();
  };
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    const Outcome o = run_primitive(p, Grasping{&robot, {&s}}, clusters[i], seed);
    const std::string who = "sample " + std::to_string(i) + ": ";
    for (const Grasp& g : o.grasps) {
      if (!declared(g.label)) r.fail(who + "grasp '" + g.label + "' is not among labels()");
    }
    for (const MissingGrasp& m : o.missing) {
      if (!declared(m.label)) r.fail(who + "missing '" + m.label + "' is not among labels()");
    }
  }
  return r;
}

namespace detail {

// Unusable variants of a fitted model of p's type: no parameters, each parameter NaN, each
// parameter dropped, each emptied.
std::vector<std::pair<std::string, PrimitiveModel>> invalid_models(const std::string& type,
                                                                   const PrimitiveModel& fitted) {
  std::vector<std::pair<std::string, PrimitiveModel>> out;
  PrimitiveModel bare;
  bare.type = type;
  out.emplace_back("no parameters", bare);
  for (std::size_t k = 0; k < fitted.params.size(); ++k) {
    const std::string& name = fitted.params[k].name;
    PrimitiveModel nan = fitted, dropped = fitted, emptied = fitted;
    for (double& v : nan.params[k].values) v = kNaN;
    dropped.params.erase(dropped.params.begin() + static_cast<std::ptrdiff_t>(k));
    emptied.params[k].values.clear();
    out.emplace_back("`" + name + "` NaN", std::move(nan));
    out.emplace_back("`" + name + "` dropped", std::move(dropped));
    out.emplace_back("`" + name + "` empty", std::move(emptied));
  }
  return out;
}

bool grasp_finite(const Grasp& g) {
  return g.g_p.allFinite() && g.g1.allFinite() && g.g2.allFinite() && g.pose.allFinite() &&
         g.pre_grasp.allFinite();
}

}  // namespace detail

CheckResult check_strategy_invalid_models(const Primitive& p, const GraspStrategy& s,
                                          const RobotAdapter& robot, const Cluster& sample,
                                          std::uint64_t seed) {
  CheckResult r;
  const FitResult fit = p.fit(sample, FitContext{seed});
  for (const auto& [what, model] : detail::invalid_models(p.type(), fit.model)) {
    GraspSet made;
    try {
      made = s.generate(model, sample, robot);
    } catch (const std::exception& e) {
      r.fail(what + ": threw: " + e.what());
      continue;
    } catch (...) {
      r.fail(what + ": threw a non-std exception");
      continue;
    }
    for (const Grasp& g : made.grasps) {
      if (!detail::grasp_finite(g)) r.fail(what + ": grasp '" + g.label + "' is not finite");
    }
    r.merge(check_missing_grasps(made.grasps, made.missing), what + ": ");
  }
  return r;
}

std::vector<GraspRequest> robot_requests() {
  std::vector<GraspRequest> v;
  auto add = [&](GraspKind k, const char* label, Eigen::Vector3d gp, Eigen::Vector3d a,
                 Eigen::Vector3d c, double w) {
    GraspRequest q;
    q.kind = k;
    q.label = label;
    q.g_p = gp;
    q.approach = a.normalized();
    q.closing = c;
    q.object_width = w;
    v.push_back(q);
  };
  add(GraspKind::kTop, "top", {0.0, 0.0, 0.1}, -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
      0.05);
  add(GraspKind::kSide, "side", {0.0, 0.04, 0.05}, -Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitX(), 0.06);
  add(GraspKind::kPinch, "pinch", {0.03, 0.0, 0.1}, -Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitY(), 0.01);
  add(GraspKind::kSide, "oblique", {0.1, -0.2, 0.3}, Eigen::Vector3d(1, 1, -1),
      Eigen::Vector3d(1, -1, 0).normalized(), 0.03);
  add(GraspKind::kTop, "not_orthogonal", {0.0, 0.0, 0.1}, -Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d(1, 0, 0.3), 0.04);
  add(GraspKind::kSide, "too_wide", {0.0, 0.1, 0.1}, -Eigen::Vector3d::UnitY(),
      Eigen::Vector3d::UnitX(), 1.0);
  add(GraspKind::kTop, "unknown_width", {0.0, 0.0, 0.1}, -Eigen::Vector3d::UnitZ(),
      Eigen::Vector3d::UnitX(), kNaN);
  return v;
}

CheckResult check_robot_hand(const RobotAdapter& robot, const Tolerances& tol) {
  CheckResult r;
  HandVolume h;
  try {
    h = robot.hand_volume();
  } catch (const std::exception& e) {
    r.fail(std::string("hand_volume threw: ") + e.what());
    return r;
  }
  const double omega = robot.max_opening();
  for (const HandBox* b : {&h.palm, &h.fingers[0], &h.fingers[1]}) {
    if (!b->center.allFinite() || !b->half_size.allFinite() || !(b->half_size.minCoeff() > 0)) {
      r.fail("hand_volume: a box is not finite or not of positive size");
      return r;
    }
  }
  if (std::abs(h.approach.norm() - 1) > 1e-9 || std::abs(h.closing.norm() - 1) > 1e-9 ||
      std::abs(h.approach.dot(h.closing)) > 1e-9) {
    r.fail("hand_volume: approach and closing are not unit and orthogonal");
  }
  const double inner0 = h.fingers[0].center.dot(h.closing) +
                        h.fingers[0].half_size.cwiseProduct(h.closing.cwiseAbs()).sum();
  const double inner1 = h.fingers[1].center.dot(h.closing) -
                        h.fingers[1].half_size.cwiseProduct(h.closing.cwiseAbs()).sum();
  if (std::abs(inner1 - inner0 - omega) > tol.length || std::abs(inner0 + inner1) > tol.length) {
    r.fail("hand_volume: the fingers' inner faces are not Omega apart around the approach axis");
  }
  if (!(h.finger_travel >= 0.0 && h.finger_travel <= 0.5 * omega + tol.length)) {
    r.fail("hand_volume: finger_travel outside [0, Omega / 2]");
  }
  if (!(h.closing_force > 0.0) || !std::isfinite(h.closing_force)) {
    r.fail("hand_volume: closing_force is not a positive number");
  }
  return r;
}

CheckResult check_robot_grasps(const RobotAdapter& robot, const Tolerances& tol) {
  CheckResult r = check_robot_hand(robot, tol);
  if (!(robot.max_opening() > 0.0) || !(robot.min_opening() >= 0.0) ||
      robot.min_opening() > robot.max_opening() || !std::isfinite(robot.finger_offset())) {
    r.fail("openings/offset invalid: min " + std::to_string(robot.min_opening()) + ", max " +
           std::to_string(robot.max_opening()) + ", offset " +
           std::to_string(robot.finger_offset()));
    return r;
  }
  for (const GraspRequest& q : robot_requests()) {
    const std::string who = "request '" + q.label + "': ";
    Grasp g;
    try {
      g = robot.make_grasp(q);
    } catch (const std::exception& e) {
      r.fail(who + "threw: " + e.what());
      continue;
    }
    const CheckResult basic = check_grasp(g, robot, tol);
    r.merge(basic, who);
    if (!basic.passed()) continue;
    if ((g.g_p - q.g_p).norm() > tol.length) r.fail(who + "g_p moved");
    if ((g.g_p_offset - (q.g_p + robot.finger_offset() * q.approach)).norm() > tol.length) {
      r.fail(who + "g'_p is not g_p + finger_offset * approach");
    }
    const Eigen::Vector3d c = (q.closing - q.closing.dot(q.approach) * q.approach).normalized();
    if ((g.g2 - g.g1).normalized().dot(c) < 1.0 - 1e-6)
      r.fail(who + "g2 - g1 is not along closing");
    const Eigen::Matrix3d R = g.pose.topLeftCorner<3, 3>();
    bool has_a = false, has_c = false;
    for (int i = 0; i < 3; ++i) {
      has_a = has_a || std::abs(R.col(i).dot(q.approach)) > 1.0 - 1e-6;
      has_c = has_c || std::abs(R.col(i).dot(c)) > 1.0 - 1e-6;
    }
    if (!has_a || !has_c) r.fail(who + "pose has no axis along the approach and the closing");
    const double w = q.object_width;
    const bool fits = std::isnan(w) || (w >= robot.min_opening() && w <= robot.max_opening());
    if (g.fits_gripper != fits)
      r.fail(who + "fits_gripper is " + (g.fits_gripper ? "true" : "false"));
    if (g.label != q.label || g.kind != q.kind) r.fail(who + "label or kind not kept");
  }
  return r;
}

CheckResult check_robot_deterministic(const RobotAdapter& robot) {
  CheckResult r;
  for (const GraspRequest& q : robot_requests()) {
    try {
      if (detail::fingerprint(robot.make_grasp(q)) != detail::fingerprint(robot.make_grasp(q))) {
        r.fail("request '" + q.label + "': two calls differ");
      }
    } catch (const std::exception& e) {
      r.fail("request '" + q.label + "': threw: " + e.what());
    }
  }
  return r;
}

CheckResult check_robot_degenerate(const RobotAdapter& robot, const Tolerances& tol) {
  CheckResult r;
  GraspRequest base;
  base.g_p = {0.0, 0.0, 0.1};
  base.object_width = 0.04;
  std::vector<std::pair<std::string, GraspRequest>> cases;
  GraspRequest q = base;
  q.g_p = Eigen::Vector3d::Constant(kNaN);
  cases.emplace_back("NaN g_p", q);
  q = base;
  q.approach = Eigen::Vector3d::Zero();
  cases.emplace_back("zero approach", q);
  q = base;
  q.approach = Eigen::Vector3d::Constant(kNaN);
  cases.emplace_back("NaN approach", q);
  q = base;
  q.closing = q.approach;
  cases.emplace_back("closing parallel to approach", q);
  q = base;
  q.closing = Eigen::Vector3d::Zero();
  cases.emplace_back("zero closing", q);
  for (const auto& [name, req] : cases) {
    try {
      const Grasp g = robot.make_grasp(req);
      r.merge(check_pose(g.pose, tol.rotation), name + ": pose: ");
      r.merge(check_pose(g.pre_grasp, tol.rotation), name + ": pre_grasp: ");
      if (!req.g_p.allFinite() && g.fits_gripper) r.fail(name + ": grasp marked fits_gripper");
    } catch (const std::exception& e) {
      r.fail(name + ": threw: " + e.what());
    }
  }
  return r;
}

CheckResult check_robot_thread_safe(const RobotAdapter& robot, int threads) {
  CheckResult r;
  const std::vector<GraspRequest> qs = robot_requests();
  auto fp = [&](std::size_t i) {
    try {
      return detail::fingerprint(robot.make_grasp(qs[i]));
    } catch (const std::exception& e) {
      return std::string("threw: ") + e.what();
    }
  };
  std::vector<std::string> serial;
  for (std::size_t i = 0; i < qs.size(); ++i) serial.push_back(fp(i));
  const auto parallel = run_concurrently(std::max(2, threads), qs.size(), fp);
  for (std::size_t t = 0; t < parallel.size(); ++t) {
    for (std::size_t i = 0; i < qs.size(); ++i) {
      if (parallel[t][i] != serial[i]) {
        r.fail("request '" + qs[i].label + "' from thread " + std::to_string(t) + " differs");
      }
    }
  }
  return r;
}

std::vector<std::string> check_names(PluginKind kind) {
  if (kind == PluginKind::kPrimitive) {
    return {"descriptor", "schema", "samples", "deterministic", "degenerate", "thread_safety"};
  }
  if (kind == PluginKind::kGraspStrategy) {
    return {"descriptor", "schema",        "samples", "deterministic",
            "degenerate", "thread_safety", "labels",  "invalid_models"};
  }
  return {"descriptor", "schema", "grasps", "deterministic", "degenerate", "thread_safety"};
}

namespace detail {

// The plugins a primitive's or a grasp strategy's checks run: the primitive, the robot and the
// strategies (a primitive's: those of its type; a strategy's: itself).
struct FitAndGrasp {
  std::shared_ptr<Primitive> primitive;
  std::shared_ptr<RobotAdapter> robot;
  std::vector<std::shared_ptr<GraspStrategy>> strategies;
  Grasping grasping;

  FitAndGrasp(const PluginRegistry& registry, const PluginCase& pc, const PluginInfo& info) {
    const bool strategy_case = pc.kind == PluginKind::kGraspStrategy;
    const std::string prim = strategy_case ? pc.primitive : pc.name;
    const PluginInfo pi = strategy_case ? registry.find(PluginKind::kPrimitive, prim) : info;
    primitive = registry.create_primitive(
        prim, plugin_config(pi.config_schema, strategy_case ? pc.primitive_config : pc.config));
    const PluginInfo ri = registry.find(PluginKind::kRobotAdapter, pc.robot);
    robot =
        registry.create_robot_adapter(pc.robot, plugin_config(ri.config_schema, pc.robot_config));
    std::vector<std::string> names = pc.strategies;
    const DeploymentConfig defaults;
    if (strategy_case) {
      strategies.push_back(
          registry.create_grasp_strategy(pc.name, plugin_config(info.config_schema, pc.config)));
    } else if (names.empty() && defaults.strategies.count(prim)) {
      names = defaults.strategies.at(prim);
    }
    if (!strategy_case) {
      for (const std::string& n : names) {
        const PluginInfo si = registry.find(PluginKind::kGraspStrategy, n);
        strategies.push_back(
            registry.create_grasp_strategy(n, plugin_config(si.config_schema, nlohmann::json())));
      }
    }
    grasping.robot = robot.get();
    for (const auto& s : strategies) grasping.strategies.push_back(s.get());
  }
  bool ready() const {
    return primitive && robot &&
           std::all_of(strategies.begin(), strategies.end(), [](const auto& s) { return !!s; });
  }
};

CheckResult run_fit_check(const FitAndGrasp& fg, const PluginCase& pc, const PluginInfo& info,
                          const std::string& check) {
  CheckResult r;
  std::vector<Cluster> clusters;
  for (const Sample& s : pc.samples) clusters.push_back(s.cluster());
  const Primitive& p = *fg.primitive;
  if (check == "samples") {
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      r.merge(check_sample(p, fg.grasping, clusters[i], pc),
              "sample " + std::to_string(i) + " (" + pc.samples[i].describe() + "): ");
    }
    return r;
  }
  if (check == "deterministic") {
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      r.merge(check_deterministic(p, fg.grasping, clusters[i], pc.seed),
              "sample " + std::to_string(i) + ": ");
    }
    return r;
  }
  if (check == "degenerate") {
    return check_degenerate(p, fg.grasping, pc.seed, pc.degenerate_may_fit, pc.tolerances);
  }
  if (check == "thread_safety") {
    if (!info.thread_safe) return r;  // the descriptor promises nothing
    return check_thread_safe(p, fg.grasping, clusters, pc.seed, pc.threads);
  }
  if (pc.kind == PluginKind::kGraspStrategy && check == "labels") {
    return check_strategy_labels(p, *fg.strategies[0], *fg.robot, clusters, pc.seed);
  }
  if (pc.kind == PluginKind::kGraspStrategy && check == "invalid_models") {
    for (std::size_t i = 0; i < clusters.size(); ++i) {
      r.merge(check_strategy_invalid_models(p, *fg.strategies[0], *fg.robot, clusters[i], pc.seed),
              "sample " + std::to_string(i) + ": ");
    }
    return r;
  }
  r.fail("unknown check '" + check + "'");
  return r;
}

}  // namespace detail

CheckResult run_check(const PluginRegistry& registry, const PluginCase& pc,
                      const std::string& check) {
  CheckResult r;
  try {
    const PluginInfo info = registry.find(pc.kind, pc.name);
    if (check == "descriptor") return check_descriptor(info, pc.kind, pc.name);
    if (check == "schema") return check_schema(info.config_schema, pc.kind);

    if (pc.kind == PluginKind::kRobotAdapter) {
      const auto robot =
          registry.create_robot_adapter(pc.name, plugin_config(info.config_schema, pc.config));
      if (!robot) {
        r.fail("the factory returned null");
        return r;
      }
      if (check == "grasps") return check_robot_grasps(*robot, pc.tolerances);
      if (check == "deterministic") return check_robot_deterministic(*robot);
      if (check == "degenerate") return check_robot_degenerate(*robot, pc.tolerances);
      if (check == "thread_safety") {
        if (!info.thread_safe) return r;  // the descriptor promises nothing
        return check_robot_thread_safe(*robot, pc.threads);
      }
    } else {
      const detail::FitAndGrasp fg(registry, pc, info);
      if (!fg.ready()) {
        r.fail("the factory returned null");
        return r;
      }
      return detail::run_fit_check(fg, pc, info, check);
    }
    r.fail("unknown check '" + check + "'");
  } catch (const std::exception& e) {
    r.fail(std::string("threw: ") + e.what());
  }
  return r;
}

// ---- GoogleTest registration -------------------------------------------------------------------

namespace detail {
class ConformanceTest : public ::testing::Test {
 public:
  ConformanceTest(std::shared_ptr<const PluginRegistry> registry, PluginCase pc, std::string check)
      : registry_(std::move(registry)), case_(std::move(pc)), check_(std::move(check)) {}
  void TestBody() override {
    const CheckResult r = run_check(*registry_, case_, check_);
    EXPECT_TRUE(r.passed()) << "plugin '" << case_.name << "', check '" << check_ << "':\n"
                            << r.message();
  }

 private:
  std::shared_ptr<const PluginRegistry> registry_;
  PluginCase case_;
  std::string check_;
};
}  // namespace detail

void register_conformance_tests(std::shared_ptr<const PluginRegistry> registry,
                                const std::vector<PluginCase>& cases, const std::string& prefix,
                                const char* file, int line) {
  for (const PluginCase& pc : cases) {
    const std::string suite = prefix + "_" + pc.name;
    for (const std::string& check : check_names(pc.kind)) {
      ::testing::RegisterTest(suite.c_str(), check.c_str(), nullptr, nullptr, file, line,
                              [registry, pc, check]() -> ::testing::Test* {
                                return new detail::ConformanceTest(registry, pc, check);
                              });
    }
  }
}

void register_static_conformance_tests(const PluginDescriptor* descriptor, PluginCase pc,
                                       const std::string& prefix) {
  const CheckResult d = check_descriptor(descriptor);
  auto registry = std::make_shared<PluginRegistry>();
  std::string error;
  if (d.passed()) {
    try {
      registry->add_static(descriptor);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  const std::string suite = prefix + "_" + pc.name;
  ::testing::RegisterTest(suite.c_str(), "static_descriptor", nullptr, nullptr, __FILE__, __LINE__,
                          [d, error]() -> ::testing::Test* {
                            struct T : ::testing::Test {
                              CheckResult d;
                              std::string error;
                              void TestBody() override {
                                EXPECT_TRUE(d.passed()) << d.message();
                                EXPECT_TRUE(error.empty()) << "add_static threw: " << error;
                              }
                            };
                            auto* t = new T;
                            t->d = d;
                            t->error = error;
                            return t;
                          });
  if (d.passed() && error.empty()) register_conformance_tests(registry, {pc}, prefix);
}

}  // namespace primgrasp::testing
