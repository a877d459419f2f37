// The virtual sensor: one ray per pixel against the analytic scene (docs/synth.md).
#include "primgrasp/synth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <random>

#include <Eigen/Geometry>

#include "config/yaml_schema.h"
#include "primgrasp/error.h"
#include "synth/mesh.h"
#include "synth/raycast.h"
#include "synth/scene.h"

namespace primgrasp {
namespace {

using synth::ObjectClass;
using synth::Renderable;
using synth::Scene;

constexpr int kHandleCapsules = 16;
constexpr double kNoHitD = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kTableLabel = 1;
constexpr std::uint32_t kTableColor = 0x8c7a64;
constexpr std::array<std::uint32_t, 6> kPalette{0xd62728, 0x1f77b4, 0x2ca02c,
                                                0xff7f0e, 0x9467bd, 0x17becf};

double deg2rad(double deg) {
  return deg * M_PI / 180.0;
}

nlohmann::json to_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
nlohmann::json to_json(const Eigen::Matrix3d& m) {
  return {to_json(Eigen::Vector3d(m.row(0))), to_json(Eigen::Vector3d(m.row(1))),
          to_json(Eigen::Vector3d(m.row(2)))};
}

// Axial noise of a Kinect (Nguyen et al. 2012; DATA.md): sigma_z in m for depth z in m.
double kinect_sigma(double z) {
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
}

// Camera optical frame -> base frame: optical centre at look_at + distance * Y_hat, elevation
// above the table; z toward the look-at point, x right (= z x Z_up), y down (image rows).
Eigen::Isometry3d camera_to_base(const synth::SensorSpec& s) {
  const Eigen::Vector3d eye(s.look_at.x(), s.look_at.y() + s.distance, s.elevation);
  const Eigen::Vector3d target(s.look_at.x(), s.look_at.y(), 0.0);
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << x, y, z;
  T.translation() = eye;
  return T;
}

nlohmann::json to_json(const Eigen::Vector2d& v) {
  return {v.x(), v.y()};
}

// Meshes read in one render, by resolved path (a scene may place one file several times).
using MeshCache = std::map<std::string, std::shared_ptr<const synth::TriangleMesh>>;

// Least-squares circle (algebraic: |p|^2 = 2 c.p + k, r^2 = k + |c|^2) through the points,
// refitted 5 times on the points within max(1 mm, 2.5 * median residual) of the last circle.
synth::Circle trimmed_circle_fit(const std::vector<Eigen::Vector2d>& points) {
  std::vector<Eigen::Vector2d> use = points;
  synth::Circle c;
  for (int round = 0; round < 6 && use.size() >= 3; ++round) {
    Eigen::MatrixXd M(use.size(), 3);
    Eigen::VectorXd b(use.size());
    for (std::size_t i = 0; i < use.size(); ++i) {
      M.row(i) << 2 * use[i].x(), 2 * use[i].y(), 1.0;
      b(i) = use[i].squaredNorm();
    }
    const Eigen::Vector3d x = M.colPivHouseholderQr().solve(b);
    c.center = x.head<2>();
    c.radius = std::sqrt(std::max(0.0, x(2) + c.center.squaredNorm()));
    c.inliers = use.size();
    std::vector<double> residual;
    for (const Eigen::Vector2d& p : points)
      residual.push_back(std::abs((p - c.center).norm() - c.radius));
    std::vector<double> sorted = residual;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double keep = std::max(1e-3, 2.5 * sorted[sorted.size() / 2]);
    use.clear();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (residual[i] <= keep) use.push_back(points[i]);
  }
  return c;
}

// The ideal primitive of a placed mesh from its oriented bounding box (docs/synth.md, "Ground
// truth of a mesh"): the paper's class decides which fields.
nlohmann::json mesh_primitive(const std::string& cls, const synth::OrientedBox& box,
                              const synth::MeshPose& pose) {
  const Eigen::Matrix3d& A = box.axes;
  if (cls == "sphere") {
    return {{"center", to_json(box.center)}, {"radius", box.extents.mean() / 2}};
  }
  if (cls == "cylinder") {
    // Axis: the box axis nearest the file's +Z as placed (the scans stand on their base, z up).
    const Eigen::Vector3d ref = pose.rotation.col(2);
    Eigen::Index i;
    (A.transpose() * ref).cwiseAbs().maxCoeff(&i);
    Eigen::Vector3d axis = A.col(i);
    if (axis.dot(ref) < 0) axis = -axis;
    // Radius: half the mean of the two other box extents; height: the extent along the axis;
    // centre: the box centre. For an object with a handle the box includes the handle, so
    // `body_fit` adds a circle through the hull vertices projected along the axis (the outer
    // surface), refitted on the vertices near it.
    const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    std::vector<Eigen::Vector2d> flat;
    for (const Eigen::Vector3d& h : pose.hull_vertices) flat.emplace_back(e1.dot(h), e2.dot(h));
    const synth::Circle circle = trimmed_circle_fit(flat);
    const double along = axis.dot(box.center);
    const Eigen::Vector3d fit_center =
        circle.center.x() * e1 + circle.center.y() * e2 + along * axis;
    return {{"center", to_json(box.center)},
            {"axis", to_json(axis)},
            {"radius", (box.extents.sum() - box.extents[i]) / 4},
            {"height", box.extents[i]},
            {"body_fit",
             {{"center", to_json(fit_center)},
              {"radius", circle.radius},
              {"vertices", circle.inliers}}}};
  }
  if (cls == "box") {
    // Columns as an analytic box: the most vertical box axis last (pointing up).
    Eigen::Index up;
    A.row(2).cwiseAbs().maxCoeff(&up);
    const int first = up == 0 ? 1 : 0;
    Eigen::Matrix3d R;
    R.col(2) = A(2, up) < 0 ? Eigen::Vector3d(-A.col(up)) : Eigen::Vector3d(A.col(up));
    R.col(0) = A.col(first);
    R.col(1) = R.col(2).cross(R.col(0));
    const int second = 3 - static_cast<int>(up) - first;
    const Eigen::Vector3d size(box.extents[first], box.extents[second], box.extents[up]);
    return {{"center", to_json(box.center)}, {"size", to_json(size)}, {"rotation", to_json(R)}};
  }
  return nullptr;
}

// A mesh object: read (once per file and render), scaled, put in its resting pose, its AABB
// tree built; the truth gets the pose, the oriented box and the ideal primitive.
Renderable build_mesh(const synth::ObjectSpec& o, std::size_t k, MeshCache& cache,
                      nlohmann::json& truth) {
  std::shared_ptr<const synth::TriangleMesh>& file_mesh = cache[o.file_path];
  const std::string what = "`objects[" + std::to_string(k) + "].file`: mesh '" + o.file_path +
                           "' (at " + o.file_location + "): ";
  try {
    if (!file_mesh) file_mesh = std::make_shared<synth::TriangleMesh>(synth::read_obj(o.file_path));
  } catch (const InputError& e) {
    throw InputError(what + e.what());
  }
  synth::TriangleMesh mesh = *file_mesh;
  for (Eigen::Vector3d& v : mesh.vertices) v *= o.scale;
  synth::MeshPose pose;
  try {
    pose = synth::rest_pose(mesh, o.lateral, o.yaw_deg, o.position);
  } catch (const InputError& e) {
    throw InputError(what + e.what());
  }
  std::vector<Eigen::Vector3d> placed;
  placed.reserve(mesh.vertices.size());
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kNoHitD), hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    placed.push_back(pose.rotation * v + pose.translation);
    lo = lo.cwiseMin(placed.back());
    hi = hi.cwiseMax(placed.back());
  }
  // The hull's vertices have the same bounding boxes as the mesh, and are fewer.
  const synth::OrientedBox box = synth::oriented_bounding_box(pose.hull_vertices);

  Renderable r;
  r.kind = Renderable::Kind::kMesh;
  r.mesh = std::make_shared<const synth::MeshTracer>(placed, mesh.faces);
  r.center = pose.center_of_mass;
  r.rotation = pose.rotation;
  r.bound_center = (lo + hi) / 2;
  r.bound_radius = (hi - lo).norm() / 2 * (1.0 + 1e-9);
  nlohmann::json polygon = nlohmann::json::array();
  for (const Eigen::Vector2d& p : pose.support_polygon) polygon.push_back(to_json(p));
  truth = {{"id", k},
           {"label", (k + 1) * 10},
           {"type", "mesh"},
           {"class", o.mesh_class},
           {"file", o.file},
           {"file_path", o.file_path},
           {"scale", o.scale},
           {"rest", o.lateral ? "lateral" : "upright"},
           {"yaw_deg", o.yaw_deg},
           {"rotation", to_json(pose.rotation)},
           {"translation", to_json(pose.translation)},
           {"center", to_json(pose.center_of_mass)},
           {"longest_axis", to_json(pose.longest_axis)},
           {"tilt_deg", pose.tilt_deg},
           {"support_polygon", polygon},
           {"obb",
            {{"center", to_json(box.center)},
             {"axes", to_json(box.axes)},
             {"extents", to_json(box.extents)}}},
           {"vertices", mesh.vertices.size()},
           {"triangles", mesh.faces.size()}};
  truth["primitive"] = mesh_primitive(o.mesh_class, box, pose);
  return r;
}

Renderable build_sphere(const synth::ObjectSpec& o, nlohmann::json& truth) {
  Renderable r;
  r.kind = Renderable::Kind::kSphere;
  r.radius = o.radius;
  r.center = {o.position.x(), o.position.y(), o.radius};
  r.bound_radius = o.radius;
  truth["type"] = "sphere";
  truth["class"] = "sphere";
  truth["radius"] = o.radius;
  truth["primitive"] = {{"center", to_json(r.center)}, {"radius", o.radius}};
  return r;
}

// A handle on cylinder `r`: a half torus in the plane of the axis and the handle direction,
// spanning 60% of the height, its outside `reach` beyond the surface; as a chain of capsules.
void add_handle(const synth::ObjectSpec& o, Renderable& r, nlohmann::json& truth) {
  const double phi = deg2rad(o.handle.direction_deg);
  const Eigen::Vector3d dir = r.rotation * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0.0);
  const Eigen::Vector3d axis = r.rotation.col(2);
  const double big = 0.3 * o.height;
  const Eigen::Vector3d torus_center =
      r.center + (o.radius + o.handle.reach - big - o.handle.tube) * dir;
  std::vector<Eigen::Vector3d> chain;
  for (int i = 0; i <= kHandleCapsules; ++i) {
    const double alpha = -M_PI / 2 + M_PI * i / kHandleCapsules;
    chain.push_back(torus_center + big * (std::cos(alpha) * dir + std::sin(alpha) * axis));
  }
  for (int i = 0; i < kHandleCapsules; ++i) r.capsules.push_back({chain[i], chain[i + 1]});
  // Connectors from both ends into the body, so a long handle does not float.
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector3d end = chain[side < 0 ? 0 : kHandleCapsules];
    r.capsules.push_back({end, r.center + side * big * axis + 0.5 * o.radius * dir});
  }
  r.capsule_radius = o.handle.tube;
  nlohmann::json caps = nlohmann::json::array();
  for (const auto& c : r.capsules) {
    caps.push_back({to_json(c.a), to_json(c.b)});
    r.bound_radius = std::max(r.bound_radius, (c.a - r.center).norm() + o.handle.tube);
    r.bound_radius = std::max(r.bound_radius, (c.b - r.center).norm() + o.handle.tube);
  }
  truth["handle"] = {{"direction", to_json(dir)},
                     {"direction_deg", o.handle.direction_deg},
                     {"reach", o.handle.reach},
                     {"tube", o.handle.tube},
                     {"torus_center", to_json(torus_center)},
                     {"torus_radius", big},
                     {"capsules", caps}};
}

Renderable build_cylinder(const synth::ObjectSpec& o, const Eigen::Matrix3d& yaw,
                          nlohmann::json& truth) {
  Renderable r;
  r.kind = Renderable::Kind::kCylinder;
  r.radius = o.radius;
  r.height = o.height;
  if (o.lateral) {
    Eigen::Matrix3d lie;  // object z (axis) -> base X, object x -> base Z
    lie << Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX();
    r.rotation = yaw * lie;
    r.center = {o.position.x(), o.position.y(), o.radius};
  } else {
    r.rotation = yaw;
    r.center = {o.position.x(), o.position.y(), o.height / 2};
  }
  r.bound_radius = std::hypot(o.radius, o.height / 2);
  r.open_top = o.open_top;
  r.wall = o.open_top ? o.wall : 0.0;
  r.inner_radius = o.inner_radius;
  truth["type"] = "cylinder";
  truth["class"] = "cylinder";
  truth["radius"] = o.radius;
  truth["height"] = o.height;
  truth["axis"] = to_json(Eigen::Vector3d(r.rotation.col(2)));
  truth["open_top"] = o.open_top;
  if (o.open_top) truth["wall"] = o.wall;
  truth["inner_radius"] = o.inner_radius;
  truth["primitive"] = {{"center", to_json(r.center)},
                        {"axis", truth["axis"]},
                        {"radius", o.radius},
                        {"height", o.height}};
  truth["pose"] = o.lateral ? "lateral" : "upright";
  truth["yaw_deg"] = o.yaw_deg;
  if (o.handle.enabled) add_handle(o, r, truth);
  return r;
}

Renderable build_box(const synth::ObjectSpec& o, const Eigen::Matrix3d& yaw,
                     nlohmann::json& truth) {
  Renderable r;
  r.kind = Renderable::Kind::kBox;
  r.size = o.size;
  r.rotation = yaw;
  r.center = {o.position.x(), o.position.y(), o.size.z() / 2};
  r.bound_radius = o.size.norm() / 2;
  truth["type"] = "box";
  truth["class"] = "box";
  truth["size"] = to_json(o.size);
  truth["yaw_deg"] = o.yaw_deg;
  truth["primitive"] = {
      {"center", to_json(r.center)}, {"size", to_json(o.size)}, {"rotation", to_json(r.rotation)}};
  return r;
}

// A spherical-cap shell resting on its pole: sphere radius R with R - sqrt(R^2 - r^2) = h.
Renderable build_bowl(const synth::ObjectSpec& o, nlohmann::json& truth) {
  Renderable r;
  r.kind = Renderable::Kind::kBowl;
  r.radius = o.radius;
  r.height = o.height;
  r.wall = o.wall;
  r.sphere_radius = (o.radius * o.radius + o.height * o.height) / (2 * o.height);
  r.sphere_center = {o.position.x(), o.position.y(), r.sphere_radius};
  r.center = {o.position.x(), o.position.y(), o.height / 2};
  r.bound_radius = std::hypot(o.radius, o.height / 2);
  truth["type"] = "bowl";
  truth["class"] = "cylinder";
  truth["radius"] = o.radius;
  truth["height"] = o.height;
  truth["wall"] = o.wall;
  truth["axis"] = to_json(Eigen::Vector3d(Eigen::Vector3d::UnitZ()));
  truth["sphere_center"] = to_json(r.sphere_center);
  truth["sphere_radius"] = r.sphere_radius;
  truth["primitive"] = {{"center", to_json(r.center)},
                        {"axis", truth["axis"]},
                        {"radius", o.radius},
                        {"height", o.height}};
  return r;
}

Renderable build_ellipsoid(const synth::ObjectSpec& o, const Eigen::Matrix3d& yaw,
                           nlohmann::json& truth) {
  Renderable r;
  r.kind = Renderable::Kind::kEllipsoid;
  r.size = o.radii;
  r.rotation = yaw;
  r.center = {o.position.x(), o.position.y(), o.radii.z()};
  r.bound_radius = o.radii.maxCoeff();
  truth["type"] = "ellipsoid";
  truth["class"] = "sphere";
  truth["radii"] = to_json(o.radii);
  truth["yaw_deg"] = o.yaw_deg;
  truth["primitive"] = {{"center", to_json(r.center)}, {"radius", o.radii.mean()}};
  return r;
}

// The renderable shape and the ground-truth record of object k.
Renderable build_object(const synth::ObjectSpec& o, std::size_t k, MeshCache& cache,
                        nlohmann::json& truth) {
  if (o.cls == ObjectClass::kMesh) return build_mesh(o, k, cache, truth);
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(deg2rad(o.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  truth = {{"id", k}, {"label", (k + 1) * 10}};
  Renderable r;
  switch (o.cls) {
    case ObjectClass::kSphere:
      r = build_sphere(o, truth);
      break;
    case ObjectClass::kCylinder:
      r = build_cylinder(o, yaw, truth);
      break;
    case ObjectClass::kBox:
      r = build_box(o, yaw, truth);
      break;
    case ObjectClass::kBowl:
      r = build_bowl(o, truth);
      break;
    case ObjectClass::kEllipsoid:
      r = build_ellipsoid(o, yaw, truth);
      break;
    case ObjectClass::kMesh:
      break;  // build_mesh
  }
  r.bound_center = r.center;
  r.bound_radius *= 1.0 + 1e-9;  // round-off must not cull a grazing hit
  truth["center"] = to_json(r.center);
  truth["rotation"] = to_json(r.rotation);
  return r;
}

// The sensor's image: per pixel the nearest hit of its ray (table or object), its depth with
// the sensor's noise, its label and colour; counts[k] the pixels of object k.
void trace(const Scene& scene, const std::vector<Renderable>& shapes, const Eigen::Isometry3d& T,
           PointCloud& cloud, std::vector<std::size_t>& counts) {
  const synth::SensorSpec& s = scene.sensor;
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d eye = T.translation();
  const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.width = s.width;
  cloud.height = s.height;
  cloud.points.assign(n, Eigen::Vector3f(nan, nan, nan));
  cloud.labels.assign(n, 0);
  cloud.rgb.assign(n, 0);
  counts.assign(shapes.size(), 0);
  std::mt19937_64 rng(scene.seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  for (int v = 0; v < s.height; ++v) {
    for (int u = 0; u < s.width; ++u) {
      const Eigen::Vector3d dc((u - s.cx) / s.fx, (v - s.cy) / s.fy, 1.0);
      const synth::Ray ray{eye, R * dc};
      double best = synth::hit_rectangle_z0(ray, scene.table.center, scene.table.size);
      int hit = best < synth::kNoHit ? -1 : -2;  // -1 table, -2 nothing, k object
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        const double t = shapes[k].hit(ray);
        if (t < best) {
          best = t;
          hit = static_cast<int>(k);
        }
      }
      if (hit == -2) continue;
      double z = best;  // the ray's t is the camera-frame depth
      if (s.kinect_noise) z += kinect_sigma(best) * unit_normal(rng);
      const std::size_t i = static_cast<std::size_t>(v) * s.width + u;
      cloud.points[i] = (z * dc).cast<float>();
      if (hit == -1) {
        cloud.labels[i] = kTableLabel;
        cloud.rgb[i] = kTableColor;
      } else {
        cloud.labels[i] = static_cast<std::uint32_t>(hit + 1) * 10;
        cloud.rgb[i] = kPalette[hit % kPalette.size()];
        ++counts[hit];
      }
    }
  }
}

// The ground-truth document: the scene, the camera pose, the sensor, the table, the objects.
nlohmann::json ground_truth(const Scene& scene, const Eigen::Isometry3d& T,
                            const nlohmann::json& objects) {
  const synth::SensorSpec& s = scene.sensor;
  const Eigen::Matrix4d M = T.matrix();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({M(r, 0), M(r, 1), M(r, 2), M(r, 3)});
  return {{"source", scene.source},
          {"seed", scene.seed},
          {"camera_to_base", rows},
          {"sensor",
           {{"width", s.width},
            {"height", s.height},
            {"fx", s.fx},
            {"fy", s.fy},
            {"cx", s.cx},
            {"cy", s.cy},
            {"elevation", s.elevation},
            {"distance", s.distance},
            {"look_at", {s.look_at.x(), s.look_at.y()}},
            {"noise", s.kinect_noise ? "kinect" : "none"},
            {"position", to_json(Eigen::Vector3d(T.translation()))}}},
          {"table",
           {{"label", kTableLabel},
            {"size", {scene.table.size.x(), scene.table.size.y()}},
            {"center", {scene.table.center.x(), scene.table.center.y(), 0.0}},
            {"normal", {0.0, 0.0, 1.0}}}},
          {"objects", objects}};
}

}  // namespace

SynthResult synth::render(const Scene& scene) {
  MeshCache meshes;
  const Eigen::Isometry3d T = camera_to_base(scene.sensor);
  nlohmann::json objects = nlohmann::json::array();
  std::vector<Renderable> shapes;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    nlohmann::json truth;
    shapes.push_back(build_object(scene.objects[k], k, meshes, truth));
    objects.push_back(truth);
  }
  SynthResult out;
  std::vector<std::size_t> counts;
  trace(scene, shapes, T, out.cloud, counts);
  for (std::size_t k = 0; k < shapes.size(); ++k) objects[k]["visible_points"] = counts[k];
  out.ground_truth = ground_truth(scene, T, objects);
  return out;
}

namespace {

const nlohmann::json& scene_schema() {
  static const nlohmann::json schema =
      config::parse_schema_text(config::load_schema_file("scene.schema.json"), "scene.schema.json");
  return schema;
}

// The keys each object type takes. The schema says the same with if/then, but its violations
// read poorly; checked first so that the message names the key and the type.
void check_object_keys(const YAML::Node& root, const std::string& source) {
  struct TypeKeys {
    const char* type;
    std::vector<std::string> required, optional;
  };
  static const std::vector<TypeKeys> kTypes{
      {"sphere", {"type", "radius", "position"}, {}},
      {"cylinder",
       {"type", "radius", "height", "position"},
       {"pose", "yaw_deg", "handle", "open_top", "wall", "inner_radius"}},
      {"box", {"type", "size", "position"}, {"yaw_deg"}},
      {"bowl", {"type", "radius", "height", "position"}, {"wall"}},
      {"ellipsoid", {"type", "radii", "position"}, {"yaw_deg"}},
      {"mesh", {"type", "file", "position"}, {"scale", "rest", "yaw_deg", "class"}}};
  if (!root.IsMap() || !root["objects"] || !root["objects"].IsSequence()) return;
  const YAML::Node objects = root["objects"];
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const YAML::Node item = objects[k];
    if (!item.IsMap() || !item["type"] || !item["type"].IsScalar()) continue;
    const std::string type = item["type"].Scalar();
    const auto t = std::find_if(kTypes.begin(), kTypes.end(),
                                [&](const TypeKeys& tk) { return type == tk.type; });
    if (t == kTypes.end()) continue;  // the schema's enum reports it
    std::vector<std::string> allowed = t->required;
    allowed.insert(allowed.end(), t->optional.begin(), t->optional.end());
    const std::string key_path = "`objects[" + std::to_string(k) + "].";
    for (auto it = item.begin(); it != item.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(key_path + key + "`: not a key of a " + type + " (expected one of: " +
                        list + "), at " + config::location(it->first, source));
    }
    for (const auto& key : t->required) {
      if (!item[key]) {
        throw ConfigError(key_path + key + "`: missing required key of a " + type + ", at " +
                          config::location(item, source));
      }
    }
  }
}

}  // namespace

synth::Scene synth::scene_from_yaml(const YAML::Node& root, const std::string& source,
                                    const std::string& base_dir) {
  check_object_keys(root, source);
  const nlohmann::json doc = config::validate_yaml(root, scene_schema(), source);
  return scene_from_json(doc, root, source, base_dir);
}

SynthResult render_scene_file(const std::string& scene_yaml_path) {
  return synth::render(
      synth::scene_from_yaml(config::parse_yaml_file(scene_yaml_path), scene_yaml_path,
                             std::filesystem::path(scene_yaml_path).parent_path().string()));
}

SynthResult render_scene_string(const std::string& scene_yaml, const std::string& source_name,
                                const std::string& base_dir) {
  return synth::render(synth::scene_from_yaml(config::parse_yaml_string(scene_yaml, source_name),
                                              source_name, base_dir));
}

}  // namespace primgrasp
