// The ground truth of a rendered scene rebuilt as rigid objects made of MuJoCo geoms
// (docs/execution.md, "Objects").
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <yaml-cpp/yaml.h>

#include "eval.h"
#include "primgrasp/error.h"
#include "sim.h"

namespace primgrasp::sim {
namespace {

constexpr int kRingBoxes = 24;             // boxes around an open cup's wall or a tube
constexpr int kBowlSectors = 20;           // boxes around a bowl, per band
constexpr int kBowlBands = 6;              // latitude bands of a bowl's shell
constexpr double kCellRadial = 0.005;      // m, radial step of a concave mesh's cells
constexpr int kCellSectors = 16;           // angular sectors of a concave mesh's cells
constexpr double kCellOverlap = 0.0015;    // m, neighbouring cells share vertices this close
constexpr double kConcaveFill = 0.35;      // mesh volume / bounding-box volume below: concave
constexpr double kDefaultDensity = 500.0;  // kg/m^3 of a scene object not in the mass table

Eigen::Vector3d vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}
Eigen::Matrix3d rows3(const nlohmann::json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j.at(r).at(c).get<double>();
  return m;
}

// A rotation whose columns are the given axes (orthonormalised, right-handed).
Eigen::Quaterniond frame(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Eigen::Matrix3d R;
  R.col(0) = x.normalized();
  R.col(1) = (y - y.dot(R.col(0)) * R.col(0)).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return Eigen::Quaterniond(R);
}

Part primitive(Part::Type type, const Eigen::Vector3d& size, const Eigen::Vector3d& position,
               const Eigen::Quaterniond& orientation) {
  Part p;
  p.type = type;
  p.size = size;
  p.position = position;
  p.orientation = orientation;
  return p;
}

// A capsule from a to b.
Part capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d d = b - a;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d);
  return primitive(Part::Type::kCapsule, {radius, 0.5 * d.norm(), 0}, 0.5 * (a + b), q);
}

// A ring of boxes between radii r_in and r_out about the axis (column 2 of R), from axial offset
// z0 to z1 relative to `center`.
void ring(std::vector<Part>& parts, const Eigen::Vector3d& center, const Eigen::Matrix3d& R,
          double r_in, double r_out, double z0, double z1) {
  const double half_tangent = r_out * std::tan(M_PI / kRingBoxes);
  for (int k = 0; k < kRingBoxes; ++k) {
    const double phi = 2 * M_PI * k / kRingBoxes;
    const Eigen::Vector3d radial = R * Eigen::Vector3d(std::cos(phi), std::sin(phi), 0);
    const Eigen::Vector3d pos = center + 0.5 * (r_in + r_out) * radial + 0.5 * (z0 + z1) * R.col(2);
    parts.push_back(primitive(Part::Type::kBox,
                              {0.5 * (r_out - r_in), half_tangent, 0.5 * (z1 - z0)}, pos,
                              frame(radial, R.col(2).cross(radial))));
  }
}

void cylinder_parts(const nlohmann::json& t, SimObject& o) {
  const Eigen::Vector3d c = vec3(t.at("center"));
  const Eigen::Matrix3d R = rows3(t.at("rotation"));
  const double r = t.at("radius").get<double>(), h = t.at("height").get<double>();
  const double inner = t.value("inner_radius", 0.0);
  const Eigen::Quaterniond q(R);
  if (t.value("open_top", false)) {
    const double wall = t.at("wall").get<double>();
    o.parts.push_back(primitive(Part::Type::kCylinder, {r, 0.5 * wall, 0},
                                c - (0.5 * h - 0.5 * wall) * R.col(2), q));
    ring(o.parts, c, R, r - wall, r, -0.5 * h + wall, 0.5 * h);
    o.approximation = "open cup: a base disk and a wall of 24 boxes";
  } else if (inner > 0.0) {
    ring(o.parts, c, R, inner, r, -0.5 * h, 0.5 * h);
    o.approximation = "tube: a wall of 24 boxes";
  } else {
    o.parts.push_back(primitive(Part::Type::kCylinder, {r, 0.5 * h, 0}, c, q));
    o.approximation = "cylinder geom";
  }
  if (t.contains("handle")) {
    const double tube = t["handle"].at("tube").get<double>();
    for (const nlohmann::json& seg : t["handle"].at("capsules")) {
      o.parts.push_back(capsule(vec3(seg.at(0)), vec3(seg.at(1)), tube));
    }
    o.approximation += ", handle: the renderer's capsules";
  }
}

// A spherical-cap shell on its pole: a flat disk at the pole and bands of boxes tangent to it.
void bowl_parts(const nlohmann::json& t, SimObject& o) {
  const Eigen::Vector3d C = vec3(t.at("sphere_center"));
  const double R = t.at("sphere_radius").get<double>();
  const double wall = t.at("wall").get<double>(), h = t.at("height").get<double>();
  const double theta1 = std::acos(std::max(-1.0, 1.0 - wall / R));  // the disk's edge
  const double theta_max = std::acos(std::clamp((R - h) / R, -1.0, 1.0));
  o.parts.push_back(primitive(Part::Type::kCylinder, {R * std::sin(theta1), 0.5 * wall, 0},
                              C + Eigen::Vector3d(0, 0, -R + 0.5 * wall),
                              Eigen::Quaterniond::Identity()));
  const double rho = R - 0.5 * wall, dtheta = (theta_max - theta1) / kBowlBands;
  for (int b = 0; b < kBowlBands; ++b) {
    const double th = theta1 + (b + 0.5) * dtheta, th_hi = theta1 + (b + 1) * dtheta;
    for (int k = 0; k < kBowlSectors; ++k) {
      const double phi = 2 * M_PI * k / kBowlSectors;
      const Eigen::Vector3d n(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi),
                              -std::cos(th));
      const Eigen::Vector3d e_phi(-std::sin(phi), std::cos(phi), 0);
      const Eigen::Vector3d size(0.5 * wall, 0.5 * 1.05 * rho * dtheta,
                                 rho * std::sin(th_hi) * std::tan(M_PI / kBowlSectors));
      o.parts.push_back(primitive(Part::Type::kBox, size, C + rho * n, frame(n, n.cross(e_phi))));
    }
  }
  o.approximation = "bowl: a pole disk and 6 x 20 boxes tangent to the shell";
}

// The `v` lines of a Wavefront OBJ.
std::vector<Eigen::Vector3d> obj_vertices(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read mesh '" + path + "'");
  std::vector<Eigen::Vector3d> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'v' || line[1] != ' ') continue;
    std::istringstream s(line.substr(2));
    Eigen::Vector3d p;
    if (!(s >> p.x() >> p.y() >> p.z())) throw InputError("mesh '" + path + "': bad `v` line");
    v.push_back(p);
  }
  if (v.size() < 4) throw InputError("mesh '" + path + "': fewer than 4 vertices");
  return v;
}

// Enclosed volume of the OBJ's faces (signed tetrahedra), m^3; 0 when it has none.
double obj_volume(const std::string& path, const std::vector<Eigen::Vector3d>& v) {
  std::ifstream in(path);
  std::string line;
  double volume = 0;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'f' || line[1] != ' ') continue;
    std::istringstream s(line.substr(2));
    std::vector<long> idx;
    std::string corner;
    while (s >> corner) {
      const long i = std::stol(corner.substr(0, corner.find('/')));
      idx.push_back(i < 0 ? static_cast<long>(v.size()) + i : i - 1);
    }
    for (std::size_t k = 1; k + 1 < idx.size(); ++k) {
      if (idx[0] < 0 || idx[k + 1] >= static_cast<long>(v.size())) continue;
      volume += v[idx[0]].dot(v[idx[k]].cross(v[idx[k + 1]])) / 6.0;
    }
  }
  return std::abs(volume);
}

// Adds a convex piece; a nearly flat one is thickened to 1.5 mm along its thinnest direction so
// that its hull has a volume.
void add_piece(std::vector<Part>& parts, std::vector<Eigen::Vector3d> pts) {
  if (pts.size() < 4) return;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov / static_cast<double>(pts.size()));
  if (std::sqrt(std::max(0.0, es.eigenvalues()[0])) < 0.0005) {
    const Eigen::Vector3d n = es.eigenvectors().col(0);
    const std::size_t n0 = pts.size();
    for (std::size_t i = 0; i < n0; ++i) pts.push_back(pts[i] + 0.0015 * n);
  }
  Part p;
  p.type = Part::Type::kMesh;
  p.vertices = std::move(pts);
  parts.push_back(std::move(p));
}

// A concave scan cut into cells of a polar grid about its axis (radial steps of 5 mm, 16
// sectors, a centre disk), each cell's vertices -- with those within 1.5 mm of it -- a convex
// piece: the hull of a small piece of a thin wall is the wall, where the hull of the whole mug
// or bowl would fill its inside.
void polar_pieces(const std::vector<Eigen::Vector3d>& v, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& axis, std::vector<Part>& parts) {
  const Eigen::Vector3d u = axis.unitOrthogonal(), w = axis.cross(u);
  const double sector = 2 * M_PI / kCellSectors;
  std::map<std::pair<int, int>, std::vector<Eigen::Vector3d>> cells;
  for (const Eigen::Vector3d& p : v) {
    const Eigen::Vector3d d = p - origin;
    const double x = d.dot(u), y = d.dot(w), r = std::hypot(x, y);
    const double phi = std::atan2(y, x) + M_PI;
    const int r0 = static_cast<int>(std::floor((r - kCellOverlap) / kCellRadial));
    const int r1 = static_cast<int>(std::floor((r + kCellOverlap) / kCellRadial));
    const double dphi = r > 1e-9 ? std::min(sector, kCellOverlap / r) : sector;
    const int s0 = static_cast<int>(std::floor((phi - dphi) / sector));
    const int s1 = static_cast<int>(std::floor((phi + dphi) / sector));
    for (int ir = std::max(0, r0); ir <= r1; ++ir) {
      for (int is = s0; is <= s1; ++is) {
        const int s = ir == 0 ? 0 : ((is % kCellSectors) + kCellSectors) % kCellSectors;
        cells[{ir, s}].push_back(p);
        if (ir == 0) break;  // the centre disk is one cell
      }
    }
  }
  for (auto& [key, pts] : cells) add_piece(parts, std::move(pts));
}

// The scan's pieces; returns its enclosed volume, m^3.
double mesh_parts(const nlohmann::json& t, SimObject& o) {
  const std::string path = t.at("file_path").get<std::string>();
  const double scale = t.value("scale", 1.0);
  std::vector<Eigen::Vector3d> v = obj_vertices(path);
  const double file_volume = obj_volume(path, v) * scale * scale * scale;
  const Eigen::Matrix3d R = rows3(t.at("rotation"));
  const Eigen::Vector3d T = vec3(t.at("translation"));
  for (Eigen::Vector3d& p : v) p = R * (scale * p) + T;
  const Eigen::Vector3d ext = vec3(t.at("obb").at("extents"));
  const double fill = file_volume / std::max(1e-12, ext.prod());
  o.center_of_mass = vec3(t.at("center"));
  if (fill >= kConcaveFill) {
    add_piece(o.parts, std::move(v));
    o.approximation = "the scan's convex hull";
    return file_volume;
  }
  // The cut axis: the body's (cylinder class: primitive axis through its body fit), else the
  // file's +Z through the bounding box centre.
  Eigen::Vector3d axis = R.col(2), origin = vec3(t.at("obb").at("center"));
  const nlohmann::json& prim = t.value("primitive", nlohmann::json());
  if (prim.is_object() && prim.contains("axis")) axis = vec3(prim["axis"]);
  if (prim.is_object() && prim.contains("body_fit")) origin = vec3(prim["body_fit"].at("center"));
  polar_pieces(v, origin, axis.normalized(), o.parts);
  std::ostringstream s;
  s << "concave scan (volume " << std::lround(100 * fill) << "% of its box): " << o.parts.size()
    << " convex pieces of a polar grid";
  o.approximation = s.str();
  return file_volume;
}

double part_volume(const Part& p) {
  switch (p.type) {
    case Part::Type::kBox:
      return 8 * p.size.prod();
    case Part::Type::kSphere:
      return 4.0 / 3 * M_PI * std::pow(p.size.x(), 3);
    case Part::Type::kCylinder:
      return M_PI * p.size.x() * p.size.x() * 2 * p.size.y();
    case Part::Type::kCapsule:
      return M_PI * p.size.x() * p.size.x() * (2 * p.size.y() + 4.0 / 3 * p.size.x());
    case Part::Type::kEllipsoid:
      return 4.0 / 3 * M_PI * p.size.prod();
    case Part::Type::kMesh:
      return 0.0;  // meshes take their mass from the table or the scan
  }
  return 0.0;
}

// The object's mass: its table entry's mass, else the entry's (or the default) density times the
// solid volume of its parts (a mesh: of the scan).
void assign_mass(SimObject& o, const MassTable::Entry* e, double mesh_volume) {
  if (e != nullptr && e->mass > 0) {
    o.mass = e->mass;
    o.mass_source = e->source;
    return;
  }
  const double density = e != nullptr && e->density > 0 ? e->density : kDefaultDensity;
  double volume = mesh_volume;
  for (const Part& p : o.parts) volume += part_volume(p);
  o.mass = std::max(0.005, density * volume);
  std::ostringstream s;
  s << "density " << density << " kg/m^3 x volume"
    << (e != nullptr ? " (" + e->source + ")" : std::string(" (default density)"));
  o.mass_source = s.str();
}

}  // namespace

MassTable load_mass_table(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError("mass table '" + path + "': " + e.what());
  }
  MassTable table;
  const YAML::Node objects = root["objects"];
  if (!objects.IsMap())
    throw ConfigError("mass table '" + path + "': `objects`: expected a mapping");
  for (auto it = objects.begin(); it != objects.end(); ++it) {
    const std::string name = it->first.as<std::string>();
    const YAML::Node v = it->second;
    MassTable::Entry e;
    try {
      e.mass = v["mass"] ? v["mass"].as<double>() : 0.0;
      e.density = v["density"] ? v["density"].as<double>() : 0.0;
      e.source = v["source"] ? v["source"].as<std::string>() : std::string();
    } catch (const YAML::Exception&) {
      throw ConfigError("mass table '" + path + "': `objects." + name +
                        "`: expected {mass or density: number, source: text}, at line " +
                        std::to_string(v.Mark().line + 1));
    }
    if (!(e.mass > 0) && !(e.density > 0)) {
      throw ConfigError("mass table '" + path + "': `objects." + name +
                        "`: expected a mass or density > 0, at line " +
                        std::to_string(v.Mark().line + 1));
    }
    table.entries.emplace_back(name, e);
  }
  return table;
}

std::string default_mass_table_path() {
  return eval::installed_data_dir() + "/sim/masses.yaml";
}

const MassTable::Entry* MassTable::find(const std::string& name) const {
  for (const auto& [n, e] : entries) {
    if (n == name) return &e;
  }
  return nullptr;
}

SimScene scene_from_truth(const nlohmann::json& truth, const std::vector<std::string>& names,
                          const MassTable& masses) {
  SimScene scene;
  const nlohmann::json& table = truth.at("table");
  scene.table_size = {table.at("size").at(0).get<double>(), table.at("size").at(1).get<double>()};
  scene.table_center = {table.at("center").at(0).get<double>(),
                        table.at("center").at(1).get<double>()};
  const nlohmann::json& objects = truth.at("objects");
  for (std::size_t k = 0; k < objects.size(); ++k) {
    const nlohmann::json& t = objects[k];
    SimObject o;
    o.id = t.at("id").get<int>();
    const std::string type = t.at("type").get<std::string>();
    o.name = k < names.size() && !names[k].empty() ? names[k] : type;
    o.center_of_mass = vec3(t.at("center"));
    double mesh_volume = 0;
    if (type == "sphere") {
      o.parts.push_back(primitive(Part::Type::kSphere, {t.at("radius").get<double>(), 0, 0},
                                  o.center_of_mass, Eigen::Quaterniond::Identity()));
      o.approximation = "sphere geom";
    } else if (type == "cylinder") {
      cylinder_parts(t, o);
    } else if (type == "box") {
      o.parts.push_back(primitive(Part::Type::kBox, 0.5 * vec3(t.at("size")), o.center_of_mass,
                                  Eigen::Quaterniond(rows3(t.at("rotation")))));
      o.approximation = "box geom";
    } else if (type == "bowl") {
      bowl_parts(t, o);
    } else if (type == "ellipsoid") {
      o.parts.push_back(primitive(Part::Type::kEllipsoid, vec3(t.at("radii")), o.center_of_mass,
                                  Eigen::Quaterniond(rows3(t.at("rotation")))));
      o.approximation = "ellipsoid geom";
    } else if (type == "mesh") {
      mesh_volume = mesh_parts(t, o);
    } else {
      throw InputError("truth object " + std::to_string(k) + ": no simulation model for type '" +
                       type + "'");
    }
    const MassTable::Entry* entry = masses.find(o.name);
    if (entry == nullptr && type == "mesh") {  // a YCB scan by its folder
      entry = masses.find(std::filesystem::path(t.at("file_path").get<std::string>())
                              .parent_path()
                              .filename()
                              .string());
    }
    assign_mass(o, entry, mesh_volume);
    scene.objects.push_back(std::move(o));
  }
  return scene;
}

Eigen::Matrix4d world_from_detection(const nlohmann::json& truth,
                                     const Eigen::Matrix4d& detection_camera_to_base) {
  Eigen::Matrix4d T;
  const nlohmann::json& rows = truth.at("camera_to_base");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = rows.at(r).at(c).get<double>();
  return T * detection_camera_to_base.inverse();
}

}  // namespace primgrasp::sim
