// Wavefront OBJ reading and mesh mass properties for the virtual sensor (no CGAL here).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include <Eigen/Geometry>

#include "io/input_file.h"
#include "primgrasp/error.h"
#include "synth/mesh.h"

namespace primgrasp::synth {
namespace {

// The vertex index of one face corner "i", "i/t", "i//n" or "i/t/n" (1-based, or negative =
// from the end); -1 when it is not an integer.
long corner_index(const char* token, std::size_t vertex_count) {
  char* end = nullptr;
  errno = 0;
  const long i = std::strtol(token, &end, 10);
  if (end == token || errno != 0 || (*end != '\0' && *end != '/')) return -1;
  if (i > 0) return i - 1;
  if (i < 0) return static_cast<long>(vertex_count) + i;
  return -1;
}

}  // namespace

namespace {

// `v x y z`: three finite numbers.
void read_vertex(const std::string& line, const std::string& where, TriangleMesh& mesh) {
  const char* s = line.c_str() + 2;
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    char* stop = nullptr;
    v[i] = std::strtod(s, &stop);
    if (stop == s || !std::isfinite(v[i])) {
      throw InputError(where + "expected three numbers after `v`, got `" + line + "`");
    }
    s = stop;
  }
  mesh.vertices.push_back(v);
}

// `f a b c ...`: a polygon of vertex indices, split into a fan around its first corner.
void read_face(const std::string& line, const std::string& where, std::vector<long>& corners,
               TriangleMesh& mesh) {
  corners.clear();
  std::size_t pos = 1;
  while (true) {
    pos = line.find_first_not_of(" \t\r", pos);
    if (pos == std::string::npos) break;
    const std::size_t stop = line.find_first_of(" \t\r", pos);
    const std::string token = line.substr(pos, stop - pos);
    const long i = corner_index(token.c_str(), mesh.vertices.size());
    if (i < 0 || i >= static_cast<long>(mesh.vertices.size())) {
      throw InputError(where + "face corner `" + token + "` is not a vertex index in 1.." +
                       std::to_string(mesh.vertices.size()));
    }
    corners.push_back(i);
    if (stop == std::string::npos) break;
    pos = stop;
  }
  if (corners.size() < 3) throw InputError(where + "a face needs at least 3 corners");
  for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
    mesh.faces.emplace_back(static_cast<int>(corners[0]), static_cast<int>(corners[k]),
                            static_cast<int>(corners[k + 1]));
  }
}

}  // namespace

TriangleMesh read_obj(const std::string& path) {
  // A regular file of bounded size only: a FIFO would block, /dev/zero never ends.
  std::string text, reason;
  if (!io::read_regular_file(path, io::kMaxMeshBytes, &text, &reason)) {
    throw InputError("cannot open " + path + ": " + reason);
  }
  TriangleMesh mesh;
  std::string line;
  std::size_t line_no = 0, pos = 0;
  std::vector<long> corners;
  while (pos < text.size()) {
    std::size_t stop = text.find('\n', pos);
    if (stop == std::string::npos) stop = text.size();
    line.assign(text, pos, stop - pos);
    pos = stop + 1;
    ++line_no;
    if (line.size() < 2 || (line[1] != ' ' && line[1] != '\t')) continue;
    if (line[0] != 'v' && line[0] != 'f') continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (line[0] == 'v') {
      read_vertex(line, where, mesh);
    } else {
      read_face(line, where, corners, mesh);
    }
  }
  if (mesh.faces.empty()) throw InputError(path + ": no faces (`f` lines) in the file");
  return mesh;
}

Eigen::Vector3d mesh_center_of_mass(const TriangleMesh& mesh) {
  // Solid: the tetrahedra (0, a, b, c) with signed volume a.(b x c)/6 and centroid (a+b+c)/4,
  // taken about a point near the mesh so that round-off stays small.
  const Eigen::Vector3d origin = mesh.vertices[mesh.faces.front()[0]];
  double volume = 0.0, area = 0.0;
  Eigen::Vector3d solid = Eigen::Vector3d::Zero(), surface = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]] - origin, b = mesh.vertices[f[1]] - origin,
                          c = mesh.vertices[f[2]] - origin;
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    solid += v * (a + b + c) / 4.0;
    const double s = 0.5 * (b - a).cross(c - a).norm();
    area += s;
    surface += s * (a + b + c) / 3.0;
  }
  constexpr double kMinVolume = 1e-7;  // 0.1 cm^3
  if (std::abs(volume) > kMinVolume) return origin + solid / volume;
  if (area > 0.0) return origin + surface / area;
  return origin;
}

}  // namespace primgrasp::synth
