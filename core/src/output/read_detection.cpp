// Reading a detection JSON back (schemas/detection.schema.json), for hosts that work on a saved
// detection (e.g. `primgrasp intent`). Errors name the file and the key path.
#include "output/read_detection.h"

#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "io/input_file.h"
#include "primgrasp/error.h"
#include "primgrasp/output.h"
#include "primgrasp/provenance.h"

namespace primgrasp {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& expected,
                         const json* got) const {
    std::string g = got == nullptr ? "nothing" : describe(*got);
    if (g.size() > 60) g = g.substr(0, 57) + "...";
    throw InputError("detection '" + source_ + "': `" + key + "`: expected " + expected + ", got " +
                     g);
  }

  const json& at(const json& obj, const std::string& path, const char* key) const {
    if (!obj.is_object() || !obj.contains(key))
      fail(join(path, key), "a value (required key)", nullptr);
    return obj.at(key);
  }

  double number(const json& v, const std::string& key, bool null_is_nan = false) const {
    if (v.is_number()) return v.get<double>();
    if (null_is_nan && v.is_null()) return kNaN;
    fail(key, null_is_nan ? "a number or null" : "a number", &v);
  }
  long long integer(const json& v, const std::string& key) const {
    if (v.is_number_integer() || v.is_number_unsigned()) {
      const long long i = v.get<long long>();
      if (i >= 0) return i;
    }
    fail(key, "an integer >= 0", &v);
  }
  std::string string(const json& v, const std::string& key) const {
    if (!v.is_string()) fail(key, "a string", &v);
    return v.get<std::string>();
  }
  bool boolean(const json& v, const std::string& key) const {
    if (!v.is_boolean()) fail(key, "true or false", &v);
    return v.get<bool>();
  }
  Eigen::Vector3d vec3(const json& v, const std::string& key, bool null_is_nan = false) const {
    if (!v.is_array() || v.size() != 3) fail(key, "an array of 3 numbers", &v);
    return {number(v[0], key + "[0]", null_is_nan), number(v[1], key + "[1]", null_is_nan),
            number(v[2], key + "[2]", null_is_nan)};
  }
  Eigen::Matrix4d matrix4(const json& v, const std::string& key) const {
    if (!v.is_array() || v.size() != 4) fail(key, "a 4x4 matrix (4 rows of 4 numbers)", &v);
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      const json& row = v[static_cast<std::size_t>(r)];
      const std::string rk = key + "[" + std::to_string(r) + "]";
      if (!row.is_array() || row.size() != 4) fail(rk, "a row of 4 numbers", &row);
      for (int c = 0; c < 4; ++c) {
        m(r, c) = number(row[static_cast<std::size_t>(c)], rk + "[" + std::to_string(c) + "]");
      }
    }
    return m;
  }
  std::vector<int> indices(const json& v, const std::string& key) const {
    if (!v.is_array()) fail(key, "an array of integers", &v);
    std::vector<int> out;
    out.reserve(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(static_cast<int>(integer(v[i], key + "[" + std::to_string(i) + "]")));
    }
    return out;
  }

  // A value for a message: scalars as written, containers by their size (not dumped whole).
  static std::string describe(const json& v) {
    if (v.is_array()) return "an array of " + std::to_string(v.size()) + " items";
    if (v.is_object()) return "an object of " + std::to_string(v.size()) + " keys";
    return v.dump();
  }

  // What detect writes: R orthonormal with det +1 and the last row 0 0 0 1, within 1e-3 (as the
  // config's camera_to_base: entries typed with 4 decimals pass, scaling or shear does not).
  Eigen::Matrix4d rigid(const json& v, const std::string& key) const {
    const Eigen::Matrix4d m = matrix4(v, key);
    const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
    const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    const double last = (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
    if (!(off <= 1e-3) || !(last <= 1e-3) || !(r.determinant() > 0.0)) {
      std::ostringstream got;
      got << "|R^T R - I| = " << off << ", det " << r.determinant() << ", last row off by " << last;
      throw InputError("detection '" + source_ + "': `" + key +
                       "`: expected a rigid transform (orthonormal rotation, det +1, last row " +
                       "0 0 0 1), got " + got.str());
    }
    return m;
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  Grasp grasp(const json& g, const std::string& p) const {
    if (!g.is_object()) fail(p, "a grasp object", &g);
    Grasp out;
    const std::string kind = string(at(g, p, "kind"), join(p, "kind"));
    if (kind == "top") {
      out.kind = GraspKind::kTop;
    } else if (kind == "side") {
      out.kind = GraspKind::kSide;
    } else if (kind == "pinch") {
      out.kind = GraspKind::kPinch;
    } else {
      fail(join(p, "kind"), "one of top, side, pinch", &g.at("kind"));
    }
    out.label = string(at(g, p, "label"), join(p, "label"));
    out.g_p = vec3(at(g, p, "g_p"), join(p, "g_p"));
    out.g1 = vec3(at(g, p, "g1"), join(p, "g1"));
    out.g2 = vec3(at(g, p, "g2"), join(p, "g2"));
    out.pose = rigid(at(g, p, "pose"), join(p, "pose"));
    out.g_p_offset =
        g.contains("g_p_offset") ? vec3(g["g_p_offset"], join(p, "g_p_offset")) : out.g_p;
    out.pre_grasp =
        g.contains("pre_grasp") ? rigid(g["pre_grasp"], join(p, "pre_grasp")) : out.pose;
    if (g.contains("object_width")) {
      out.object_width = number(g["object_width"], join(p, "object_width"), true);
    }
    if (g.contains("fits_gripper")) {
      out.fits_gripper = boolean(g["fits_gripper"], join(p, "fits_gripper"));
    }
    if (g.contains("score")) out.score = number(g["score"], join(p, "score"), true);
    if (g.contains("collision")) out.collision = collision(g["collision"], join(p, "collision"));
    if (g.contains("strategy")) out.strategy = string(g["strategy"], join(p, "strategy"));
    return out;
  }

  // A grasp's `collision` (schema 1.2); absent in 1.0 and 1.1 files: not checked.
  GraspCollision collision(const json& c, const std::string& p) const {
    if (!c.is_object()) fail(p, "a collision object", &c);
    GraspCollision out;
    out.checked = true;
    out.free = boolean(at(c, p, "free"), join(p, "free"));
    out.support_plane = boolean(at(c, p, "support_plane"), join(p, "support_plane"));
    out.own_object = boolean(at(c, p, "own_object"), join(p, "own_object"));
    out.objects = indices(at(c, p, "objects"), join(p, "objects"));
    out.unsegmented = boolean(at(c, p, "unsegmented"), join(p, "unsegmented"));
    out.travel = number(at(c, p, "travel"), join(p, "travel"), true);
    return out;
  }

  // An object's `grasp_order` (schema 1.2): a permutation of its grasps' indices; an older file
  // has none and gets the grasps in the order the file lists them.
  std::vector<int> grasp_order(const json& o, const std::string& p, std::size_t grasps) const {
    std::vector<int> order;
    if (!o.contains("grasp_order")) {
      for (std::size_t g = 0; g < grasps; ++g) order.push_back(static_cast<int>(g));
      return order;
    }
    order = indices(o["grasp_order"], join(p, "grasp_order"));
    std::vector<bool> seen(grasps, false);
    for (int g : order) {
      if (static_cast<std::size_t>(g) >= grasps || seen[static_cast<std::size_t>(g)]) {
        fail(join(p, "grasp_order"), "each grasp index once", &o["grasp_order"]);
      }
      seen[static_cast<std::size_t>(g)] = true;
    }
    if (order.size() != grasps)
      fail(join(p, "grasp_order"), "each grasp index once", &o["grasp_order"]);
    return order;
  }

  // An object's `missing_grasps` (schema 1.3): the groups not made, with a known reason code;
  // absent in older files and for an object without a primitive.
  std::vector<MissingGrasp> missing_grasps(const json& m, const std::string& p) const {
    if (!m.is_array()) fail(p, "an array of missing grasp groups", &m);
    std::vector<MissingGrasp> out;
    for (std::size_t i = 0; i < m.size(); ++i) {
      const std::string k = p + "[" + std::to_string(i) + "]";
      if (!m[i].is_object()) fail(k, "an object {label, reason, message}", &m[i]);
      MissingGrasp g;
      g.label = string(at(m[i], k, "label"), join(k, "label"));
      const json& reason = at(m[i], k, "reason");
      if (!missing_grasp_reason_from_string(string(reason, join(k, "reason")), g.reason)) {
        fail(join(k, "reason"),
             "a reason code (wider_than_gripper, face_not_found, degenerate_geometry, "
             "invalid_model, robot_refused, other)",
             &reason);
      }
      g.message = string(at(m[i], k, "message"), join(k, "message"));
      if (m[i].contains("strategy")) g.strategy = string(m[i]["strategy"], join(k, "strategy"));
      out.push_back(std::move(g));
    }
    return out;
  }

  // An object's `explained`: the fraction of its points each tried primitive explains.
  std::vector<std::pair<std::string, double>> explained(const json& e, const std::string& p) const {
    if (!e.is_object()) fail(p, "an object of fractions", &e);
    std::vector<std::pair<std::string, double>> out;
    for (auto it = e.begin(); it != e.end(); ++it) {
      out.emplace_back(it.key(), number(*it, join(p, it.key())));
    }
    return out;
  }

  // One of `parameters` (schema 1.3): {"type", "unit", "value"} with the type's layout.
  NamedParam typed_param(const std::string& name, const json& t, const std::string& k) const {
    if (!t.is_object()) fail(k, "an object {type, unit, value}", &t);
    NamedParam np{name, {}, ParamType::kValues};
    const json& type = at(t, k, "type");
    if (!param_type_from_string(string(type, join(k, "type")), np.type)) {
      fail(join(k, "type"),
           "a parameter type (values, length, lengths, point, direction, rotation, boolean, "
           "count, indices)",
           &type);
    }
    const json& v = at(t, k, "value");
    const std::string vk = join(k, "value");
    if (np.type == ParamType::kLength) {
      np.values.push_back(number(v, vk, true));
    } else if (np.type == ParamType::kBoolean) {
      np.values.push_back(boolean(v, vk) ? 1.0 : 0.0);
    } else if (np.type == ParamType::kCount) {
      np.values.push_back(static_cast<double>(integer(v, vk)));
    } else if (np.type == ParamType::kIndices) {
      for (int i : indices(v, vk)) np.values.push_back(i);
    } else {
      if (!v.is_array()) fail(vk, "an array of numbers", &v);
      for (std::size_t i = 0; i < v.size(); ++i) {
        np.values.push_back(number(v[i], vk + "[" + std::to_string(i) + "]", true));
      }
    }
    return np;
  }

  // The typed `parameters` when the file has them (1.3), else the untyped `params`.
  PrimitiveModel primitive(const json& m, const std::string& p) const {
    if (!m.is_object()) fail(p, "a primitive object or null", &m);
    PrimitiveModel out;
    out.type = string(at(m, p, "type"), join(p, "type"));
    if (m.contains("parameters")) {
      const json& typed = m["parameters"];
      if (!typed.is_object()) fail(join(p, "parameters"), "an object of parameters", &typed);
      for (auto it = typed.begin(); it != typed.end(); ++it) {
        out.params.push_back(typed_param(it.key(), *it, join(p, "parameters." + it.key())));
      }
      out.rmse = number(at(m, p, "rmse"), join(p, "rmse"), true);
      return out;
    }
    const json& params = at(m, p, "params");
    if (!params.is_object()) fail(join(p, "params"), "an object of number arrays", &params);
    for (auto it = params.begin(); it != params.end(); ++it) {
      const std::string k = join(p, "params." + it.key());
      if (!it->is_array()) fail(k, "an array of numbers", &*it);
      NamedParam np{it.key(), {}};
      for (std::size_t i = 0; i < it->size(); ++i) {
        np.values.push_back(number((*it)[i], k + "[" + std::to_string(i) + "]", true));
      }
      out.params.push_back(std::move(np));
    }
    out.rmse = number(at(m, p, "rmse"), join(p, "rmse"), true);
    return out;
  }

  Detection detection(const json& d) const {
    if (!d.is_object()) fail("(top level)", "a detection object", &d);
    check_version(at(d, "", "schema_version"));
    Detection out;
    if (d.contains("generator")) out.provenance = provenance(d);
    const json& input = at(d, "", "input");
    out.input.path = string(at(input, "input", "path"), "input.path");
    out.input.points =
        static_cast<std::size_t>(integer(at(input, "input", "points"), "input.points"));
    out.input.organized = boolean(at(input, "input", "organized"), "input.organized");
    out.input.width =
        static_cast<std::uint32_t>(integer(at(input, "input", "width"), "input.width"));
    out.input.height =
        static_cast<std::uint32_t>(integer(at(input, "input", "height"), "input.height"));
    const json& frame = at(d, "", "frame");
    out.frame_source = string(at(frame, "frame", "source"), "frame.source");
    out.camera_to_base = rigid(at(frame, "frame", "camera_to_base"), "frame.camera_to_base");
    const json& plane = at(d, "", "support_plane");
    if (!plane.is_null()) {
      out.support_plane.found = true;
      out.support_plane.normal = vec3(at(plane, "support_plane", "normal"), "support_plane.normal");
      out.support_plane.offset =
          number(at(plane, "support_plane", "offset"), "support_plane.offset");
    }
    const json& objects = at(d, "", "objects");
    if (!objects.is_array()) fail("objects", "an array of objects", &objects);
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const std::string p = "objects[" + std::to_string(i) + "]";
      const json& o = objects[i];
      if (!o.is_object()) fail(p, "an object", &o);
      DetectedObject obj;
      obj.id = static_cast<int>(integer(at(o, p, "id"), join(p, "id")));
      obj.num_points =
          static_cast<std::size_t>(integer(at(o, p, "num_points"), join(p, "num_points")));
      obj.centroid = vec3(at(o, p, "centroid"), join(p, "centroid"), true);
      obj.delta = number(at(o, p, "delta"), join(p, "delta"), true);
      if (o.contains("band")) obj.band = string(o["band"], join(p, "band"));
      if (o.contains("explained")) obj.explained = explained(o["explained"], join(p, "explained"));
      if (o.contains("indices")) obj.indices = indices(o["indices"], join(p, "indices"));
      const json& prim = at(o, p, "primitive");
      if (!prim.is_null()) {
        obj.primitive = primitive(prim, join(p, "primitive"));
      } else {
        obj.no_primitive_reason =
            o.contains("no_primitive_reason")
                ? string(o["no_primitive_reason"], join(p, "no_primitive_reason"))
                : std::string("unknown");
      }
      const json& grasps = at(o, p, "grasps");
      if (!grasps.is_array()) fail(join(p, "grasps"), "an array of grasps", &grasps);
      for (std::size_t g = 0; g < grasps.size(); ++g) {
        obj.grasps.push_back(grasp(grasps[g], join(p, "grasps[" + std::to_string(g) + "]")));
      }
      obj.grasp_order = grasp_order(o, p, obj.grasps.size());
      if (o.contains("missing_grasps")) {
        obj.missing_grasps = missing_grasps(o["missing_grasps"], join(p, "missing_grasps"));
      }
      out.objects.push_back(std::move(obj));
    }
    if (d.contains("timing_ms") && d["timing_ms"].is_object()) {
      for (auto it = d["timing_ms"].begin(); it != d["timing_ms"].end(); ++it) {
        if (!it->is_number()) continue;
        if (it.key() == "total") {
          out.total_ms = it->get<double>();
        } else {
          out.timing_ms.push_back({it.key(), it->get<double>()});
        }
      }
    }
    return out;
  }

 private:
  void check_version(const json& version) const {
    std::string known;
    for (const char* v : kDetectionSchemaVersionsRead) {
      if (version.is_string() && version.get<std::string>() == v) return;
      known += std::string(known.empty() ? "" : " or ") + "\"" + v + "\"";
    }
    fail("schema_version", known, &version);
  }

  // generator, robot, plugins, config (schema 1.1); what is absent stays empty.
  std::shared_ptr<const Provenance> provenance(const json& d) const {
    auto p = std::make_shared<Provenance>();
    p->version = string(at(at(d, "", "generator"), "generator", "version"), "generator.version");
    if (d.contains("robot")) {
      const json& r = d["robot"];
      if (!r.is_object()) fail("robot", "an object", &r);
      p->robot.name = string(at(r, "robot", "name"), "robot.name");
      p->robot.adapter = string(at(r, "robot", "adapter"), "robot.adapter");
      p->robot.adapter_version = r.value("adapter_version", std::string());
      p->robot.gripper_file = r.value("gripper_file", std::string());
      p->robot.max_opening = number(at(r, "robot", "max_opening"), "robot.max_opening", true);
      if (r.contains("min_opening"))
        p->robot.min_opening = number(r["min_opening"], "robot.min_opening", true);
      if (r.contains("finger_offset")) {
        p->robot.finger_offset = number(r["finger_offset"], "robot.finger_offset", true);
      }
      if (r.contains("tool_frame") && r["tool_frame"].is_object()) {
        p->robot.approach_axis = r["tool_frame"].value("approach", std::string());
        p->robot.closing_axis = r["tool_frame"].value("closing", std::string());
      }
    }
    const json plugins = d.value("plugins", json::array());
    if (!plugins.is_array()) fail("plugins", "an array of plugins", &plugins);
    for (const json& u : plugins) {
      if (!u.is_object()) fail("plugins[]", "an object {kind, name, version, file}", &u);
      p->plugins.push_back({u.value("kind", std::string()), u.value("name", std::string()),
                            u.value("version", std::string()), u.value("file", std::string())});
    }
    if (d.contains("config") && d["config"].is_object()) {
      p->config_source = d["config"].value("source", std::string());
      p->config_digest = d["config"].value("digest", std::string());
      p->config = d["config"].value("effective", json());
    }
    return p;
  }

  std::string source_;
};

}  // namespace

Detection detection_from_json(const json& document, const std::string& source) {
  return Reader(source).detection(document);
}

std::size_t json_depth(std::string_view text, std::size_t limit) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

Detection detection_from_text(std::string_view text, const std::string& source) {
  // detect writes 6 levels; nlohmann's parser does not recurse, but dump() and a deep value's
  // destruction would, so a deeper document is refused before it is parsed.
  constexpr std::size_t kMaxDepth = 32;
  if (json_depth(text, kMaxDepth) > kMaxDepth) {
    throw InputError("cannot parse detection '" + source + "': nested more than " +
                     std::to_string(kMaxDepth) + " levels deep");
  }
  json document;
  try {
    document = json::parse(text.begin(), text.end());  // the exception gives the position
  } catch (const json::exception& e) {
    throw InputError("cannot parse detection '" + source + "': " + e.what());
  }
  return detection_from_json(document, source);
}

Detection read_detection(const std::string& path) {
  std::string text, reason;
  if (!io::read_regular_file(path, io::kMaxJsonBytes, &text, &reason)) {
    throw InputError("cannot read detection '" + path + "': " + reason);
  }
  return detection_from_text(text, path);
}

}  // namespace primgrasp
