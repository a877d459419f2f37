// Ideal grasps from the ground truth and the error of a detected grasp (docs/eval.md).
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Geometry>

#include "eval.h"

namespace primgrasp::eval {
namespace {

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
Eigen::Matrix3d mat3(const nlohmann::json& rows) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = rows.at(r).at(c).get<double>();
  return m;
}
Eigen::Vector3d point_to(const Eigen::Matrix4d& T, const Eigen::Vector3d& p) {
  return T.topLeftCorner<3, 3>() * p + T.topRightCorner<3, 1>();
}
// The largest component positive (the box plugin's sign convention for v0, v1).
Eigen::Vector3d sign_fixed(Eigen::Vector3d v) {
  int k = 0;
  v.cwiseAbs().maxCoeff(&k);
  return v[k] < 0 ? Eigen::Vector3d(-v) : v;
}
double angle_of(const Eigen::Matrix3d& R) {
  return std::acos(std::clamp((R.trace() - 1.0) / 2.0, -1.0, 1.0));
}
constexpr double kDeg = 180.0 / M_PI;

}  // namespace

bool ideal_model(const nlohmann::json& t, const Eigen::Matrix4d& truth_to_base,
                 const Eigen::Vector3d& sensor_in_base, PrimitiveModel& model, Cluster& cluster,
                 std::string& why) {
  const Eigen::Matrix3d M = truth_to_base.topLeftCorner<3, 3>();
  const std::string cls = t.value("class", std::string());
  // The ideal primitive of the ground truth (`primitive`, docs/synth.md: for meshes from the
  // oriented bounding box per class); older truth files carry the keys at the top level.
  const nlohmann::json& s =
      t.contains("primitive") && t["primitive"].is_object() ? t["primitive"] : t;
  model = PrimitiveModel{};
  cluster = Cluster{};
  try {
    if (cls == "sphere" || cls == "ellipsoid" ||
        (s.contains("radius") && !s.contains("height") && !s.contains("axis") &&
         s.contains("center"))) {
      double r = 0;
      if (s.contains("radius")) {
        r = s["radius"].get<double>();
      } else if (s.contains("radii")) {  // an ellipsoid: the sphere of its mean radius
        const Eigen::Vector3d radii = vec3(s["radii"]);
        r = radii.mean();
      } else {
        why = "no radius in the ground truth";
        return false;
      }
      const Eigen::Vector3d c = point_to(truth_to_base, vec3(s.at("center")));
      model.type = "sphere";
      model.set("center", c);
      model.set("radius", std::vector<double>{r});
      cluster.points = {c};
      return true;
    }
    if (s.contains("axis") && s.contains("radius") && s.contains("height")) {
      Eigen::Vector3d axis = (M * vec3(s["axis"])).normalized();
      const std::string derived = std::abs(axis.z()) > 0.9 ? "upright" : "lateral";
      const bool upright = t.value("pose", t.value("rest", derived)) == "upright";
      // The cylinder plugin's sign convention (docs/primitives-cylinder.md, fit step 6).
      if (upright) {
        if (axis.z() < 0) axis = -axis;
      } else {
        const bool x_part = std::abs(axis.x()) > 1e-9;
        if ((x_part && axis.x() < 0) || (!x_part && axis.y() < 0)) axis = -axis;
      }
      const Eigen::Vector3d c = point_to(truth_to_base, vec3(s.at("center")));
      Eigen::Vector3d c_pr = Eigen::Vector3d::Zero();
      bool protrusion = false;
      if (t.contains("handle") && t["handle"].is_object() && t["handle"].contains("direction")) {
        c_pr = M * vec3(t["handle"]["direction"]);
        c_pr -= c_pr.dot(axis) * axis;
        protrusion = c_pr.norm() > 1e-9;
        if (protrusion) c_pr.normalize();
      }
      model.type = "cylinder";
      model.set("axis", axis);
      model.set("point", c);
      model.set("radius", std::vector<double>{s.at("radius").get<double>()});
      model.set("height", std::vector<double>{s.at("height").get<double>()});
      model.set("centroid", c);
      model.set("upright", std::vector<double>{upright ? 1.0 : 0.0});
      model.set("protrusion", std::vector<double>{protrusion ? 1.0 : 0.0});
      model.set("protrusion_direction", c_pr);
      model.set("protrusion_points", std::vector<double>{});
      // The centre and the top of the axis: the strategies take the table's height from a
      // cluster's lowest point and an upright rim's from its highest.
      cluster.points = {c, c + 0.5 * s.at("height").get<double>() * axis};
      return true;
    }
    const bool has_box = (s.contains("size") || s.contains("extents")) && s.contains("center") &&
                         (s.contains("rotation") || s.contains("axes"));
    if (has_box) {
      const Eigen::Vector3d size = vec3(s.contains("size") ? s["size"] : s["extents"]);
      // rotation: rows of a matrix whose columns are the axes; axes: one axis per row.
      const Eigen::Matrix3d R = s.contains("rotation")
                                    ? mat3(s["rotation"])
                                    : Eigen::Matrix3d(mat3(s["axes"]).transpose());
      const Eigen::Matrix3d A = M * R;  // columns: the box axes in the detection's base frame
      const Eigen::Vector3d c = point_to(truth_to_base, vec3(s.at("center")));
      std::array<int, 3> order{0, 1, 2};
      std::sort(order.begin(), order.end(), [&](int a, int b) { return size[a] < size[b]; });
      struct Face {
        Eigen::Vector3d centroid, normal;
        double weight;
      };
      std::vector<Face> faces;
      for (int k = 0; k < 3; ++k) {
        for (double sign : {1.0, -1.0}) {
          const Eigen::Vector3d n = sign * A.col(k);
          const Eigen::Vector3d fc = c + n * size[k] / 2;
          const Eigen::Vector3d to_sensor = sensor_in_base - fc;
          const double facing = n.dot(to_sensor.normalized());
          if (facing <= 1e-6 || n.z() < -0.5) continue;  // faces away, or rests on the table
          const double area = size[(k + 1) % 3] * size[(k + 2) % 3];
          faces.push_back({fc, n, area * facing});
        }
      }
      std::sort(faces.begin(), faces.end(),
                [](const Face& a, const Face& b) { return a.weight > b.weight; });
      model.type = "box";
      model.set("centroid", c);
      model.set("v0", sign_fixed(A.col(order[0])));
      model.set("v1", sign_fixed(A.col(order[1])));
      model.set("obb_center", c);
      std::vector<double> axes;
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j) axes.push_back(A(j, k));
      model.set("obb_axes", axes);
      model.set("obb_extents", size);
      model.set("num_planes", std::vector<double>{static_cast<double>(faces.size())});
      for (std::size_t i = 0; i < faces.size(); ++i) {
        const std::string prefix = "plane_" + std::to_string(i) + "_";
        model.set(prefix + "centroid", faces[i].centroid);
        model.set(prefix + "normal", faces[i].normal);
        // Points: the face's area seen from the sensor, in mm^2 (ranks faces like points do).
        model.set(prefix + "points", std::vector<double>{faces[i].weight * 1e6});
      }
      // The eight corners: the strategy's object width is the extent along the closing.
      for (int corner = 0; corner < 8; ++corner) {
        Eigen::Vector3d p = c;
        for (int k = 0; k < 3; ++k) p += ((corner >> k) & 1 ? 0.5 : -0.5) * size[k] * A.col(k);
        cluster.points.push_back(p);
      }
      return true;
    }
  } catch (const nlohmann::json::exception& e) {
    why = std::string("ground truth: ") + e.what();
    return false;
  }
  why = "no ideal shape in the ground truth of class '" + cls + "'";
  return false;
}

GraspError grasp_error(const Grasp& ideal, const Grasp& detected,
                       const Eigen::Vector3d& approach_tool) {
  const Eigen::Matrix3d Ri = ideal.pose.topLeftCorner<3, 3>();
  const Eigen::Matrix3d Rd = detected.pose.topLeftCorner<3, 3>();
  // A parallel gripper turned by 180 deg about its approach axis is the same grasp.
  const Eigen::Matrix3d flip =
      Eigen::AngleAxisd(M_PI, approach_tool.normalized()).toRotationMatrix();
  const Eigen::Matrix3d E0 = Ri.transpose() * Rd;
  const Eigen::Matrix3d E1 = Ri.transpose() * Rd * flip;
  GraspError e;
  e.label = ideal.label;
  e.flipped = angle_of(E1) < angle_of(E0);
  const Eigen::Matrix3d& E = e.flipped ? E1 : E0;
  // R = Rz(yaw) Ry(pitch) Rx(roll), angles about the ideal tool frame's axes.
  e.d_roll_deg = std::atan2(E(2, 1), E(2, 2)) * kDeg;
  e.d_pitch_deg = std::asin(std::clamp(-E(2, 0), -1.0, 1.0)) * kDeg;
  e.d_yaw_deg = std::atan2(E(1, 0), E(0, 0)) * kDeg;
  e.d_t_cm =
      (detected.pose.topRightCorner<3, 1>() - ideal.pose.topRightCorner<3, 1>()).norm() * 100;
  return e;
}

}  // namespace primgrasp::eval
