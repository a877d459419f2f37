#include "scene_layer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "primgrasp/provenance.h"

namespace primgrasp::viewer {
namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// NaN and infinities have no JSON form: null, which the page shows as "n/a".
json number(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json matrix(const Eigen::Matrix4d& m) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) rows.push_back(m(r, c));
  return rows;
}

json hand_boxes(const HandVolume& hand) {
  json boxes = json::array();
  const auto add = [&boxes](const char* part, const HandBox& b) {
    boxes.push_back({{"part", part}, {"center", vec(b.center)}, {"half", vec(b.half_size)}});
  };
  add("palm", hand.palm);
  add("finger", hand.fingers[0]);
  add("finger", hand.fingers[1]);
  return boxes;
}

json primitive_json(const PrimitiveModel& model) {
  json params = json::object();
  for (const NamedParam& p : model.params) {
    json values = json::array();
    for (double v : p.values) values.push_back(number(v));
    params[p.name] = values;
  }
  return {{"type", model.type}, {"params", params}, {"rmse", number(model.rmse)}};
}

json grasp_json(const Grasp& g, int rank, const ViewOptions& options) {
  json free = g.collision.checked ? json(g.collision.free) : json(nullptr);
  return {{"kind", to_string(g.kind)},
          {"label", g.label},
          {"strategy", g.strategy},
          {"fits", g.fits_gripper},
          {"free", free},
          {"rank", rank},
          {"score", number(g.score)},
          {"width", number(g.object_width)},
          {"pose", matrix(g.pose)},
          {"g_p", vec(g.g_p)},
          {"g_p_offset", vec(g.g_p_offset)},
          {"g1", vec(g.g1)},
          {"g2", vec(g.g2)},
          {"hand", hand_boxes(options.hand ? *options.hand : schematic_hand(g))}};
}

json object_json(const DetectedObject& o, const ViewOptions& options) {
  std::vector<int> rank(o.grasps.size(), -1);
  for (std::size_t k = 0; k < o.grasp_order.size(); ++k) {
    const int g = o.grasp_order[k];
    if (g >= 0 && static_cast<std::size_t>(g) < rank.size()) rank[g] = static_cast<int>(k);
  }
  json grasps = json::array();
  for (std::size_t k = 0; k < o.grasps.size(); ++k) {
    grasps.push_back(grasp_json(o.grasps[k], rank[k], options));
  }
  return {{"id", o.id},
          {"num_points", o.num_points},
          {"centroid", vec(o.centroid)},
          {"delta", number(o.delta)},
          {"band", o.band},
          {"primitive", o.primitive ? primitive_json(*o.primitive) : json(nullptr)},
          {"reason", o.no_primitive_reason},
          {"grasps", grasps}};
}

json robot_json(const Detection& d, const ViewOptions& options) {
  json robot = {{"hand", options.hand ? options.hand_source : std::string("schematic")}};
  if (!d.provenance) return robot;
  robot["name"] = d.provenance->robot.name;
  robot["omega"] = number(d.provenance->robot.max_opening);
  return robot;
}

}  // namespace

HandVolume schematic_hand(const Grasp& grasp) {
  const Eigen::Matrix3d to_tool = grasp.pose.topLeftCorner<3, 3>().transpose();
  const Eigen::Vector3d reach = to_tool * (grasp.g_p_offset - grasp.g_p);
  const Eigen::Vector3d span = to_tool * (grasp.g2 - grasp.g1);
  const double d = reach.norm(), omega = span.norm() > 1e-6 ? span.norm() : 0.08;
  const Eigen::Vector3d a = d > 1e-6 ? Eigen::Vector3d(reach / d) : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d c = span.norm() > 1e-6 ? Eigen::Vector3d(span / span.norm()) : a.unitOrthogonal();
  c = (c - c.dot(a) * a).normalized();
  const Eigen::Vector3d b = a.cross(c);
  const double thickness = 0.008, width = 0.02, length = std::max(2.0 * d, 0.04);
  const double palm_depth = 0.02, base = d - 0.75 * length;
  // Half sizes along the tool axes; exact when a and c are tool axes, as every adapter's are.
  const auto half = [&](double along_a, double along_c, double along_b) -> Eigen::Vector3d {
    return 0.5 * (along_a * a.cwiseAbs() + along_c * c.cwiseAbs() + along_b * b.cwiseAbs());
  };
  HandVolume hand;
  hand.approach = a;
  hand.closing = c;
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1.0 : 1.0;
    hand.fingers[k].center = (base + 0.5 * length) * a + side * (0.5 * omega + 0.5 * thickness) * c;
    hand.fingers[k].half_size = half(length, thickness, width);
  }
  hand.palm.center = (base - 0.5 * palm_depth) * a;
  hand.palm.half_size = half(palm_depth, omega + 2.0 * thickness, width);
  return hand;
}

json scene_layer(const Detection& d, const ViewOptions& options) {
  json objects = json::array();
  for (const DetectedObject& o : d.objects) objects.push_back(object_json(o, options));
  const Eigen::Vector3d sensor = d.camera_to_base.topRightCorner<3, 1>();
  return {{"title", options.title.empty() ? d.input.path : options.title},
          {"input",
           {{"path", d.input.path}, {"points", d.input.points}, {"organized", d.input.organized}}},
          {"frame_source", d.frame_source},
          {"support_plane", d.support_plane.found},
          {"sensor", vec(sensor)},
          {"robot", robot_json(d, options)},
          {"objects", objects}};
}

}  // namespace primgrasp::viewer
