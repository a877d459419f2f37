#include "clustering/clustering.h"

#include <algorithm>

#include <cmath>
#include <tuple>

#include "primgrasp/point_grid.h"

namespace primgrasp::internal {

std::vector<int> workspace_points(const PointCloud& cloud, const Eigen::Matrix4d& camera_to_base,
                                  const SupportPlane& plane, const WorkspaceOptions& workspace) {
  std::vector<int> out;
  const Eigen::Matrix3d r = camera_to_base.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = camera_to_base.topRightCorner<3, 1>();
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& pf = cloud.points[i];
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    // The height first: it rejects the table (most of the frame) at the cost of one dot product.
    if (plane.found) {
      const double h = plane.normal.dot(p) + plane.offset;
      if (h < workspace.min.z() || h > workspace.max.z()) continue;
    }
    const Eigen::Vector2d b = r.topRows<2>() * p + t.head<2>();
    if (b.x() < workspace.min.x() || b.x() > workspace.max.x() || b.y() < workspace.min.y() ||
        b.y() > workspace.max.y()) {
      continue;
    }
    out.push_back(static_cast<int>(i));
  }
  return out;
}

namespace {

// Union-find over grid cells, path halving.
int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) {
    parent[a] = parent[parent[a]];
    a = parent[a];
  }
  return a;
}

// Squared distance from q to the axis-aligned box [lo, lo + side].
float box_distance2(const Eigen::Vector3f& q, const Eigen::Vector3f& lo, float side) {
  float d2 = 0.0f;
  for (int k = 0; k < 3; ++k) {
    const float below = lo[k] - q[k], above = q[k] - (lo[k] + side);
    const float d = std::max(0.0f, std::max(below, above));
    d2 += d * d;
  }
  return d2;
}

constexpr float kSlack = 1e-5f;  // m

struct ClusterScratch {
  std::vector<float> xyz;
  PointGrid grid;
  std::vector<int> parent;
  std::vector<int> root_cluster;
};

}  // namespace

std::vector<std::vector<int>> euclidean_clusters(const PointCloud& cloud,
                                                 const std::vector<int>& candidates,
                                                 const ClusteringOptions& options) {
  std::vector<std::vector<int>> clusters;
  if (candidates.empty()) return clusters;
  // Same components as pcl::EuclideanClusterExtraction (two points are linked when their
  // distance is at most `tolerance`, a cluster is a connected component), computed on a grid
  // instead of one kd-tree radius search per point: cells of side tolerance / sqrt(3) hold
  // points that are all linked, so a component is a union of cells; two cells up to two apart
  // are joined as soon as one pair of their points is linked.
  thread_local ClusterScratch scratch;
  ClusterScratch& s = scratch;  // one TLS lookup, not one per access
  const std::size_t n = candidates.size();
  s.xyz.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3f& p = cloud.points[static_cast<std::size_t>(candidates[k])];
    s.xyz[3 * k] = p.x();
    s.xyz[3 * k + 1] = p.y();
    s.xyz[3 * k + 2] = p.z();
  }
  const float tol2 = static_cast<float>(options.tolerance * options.tolerance);
  // Slightly under tolerance / sqrt(3) so that a cell's diagonal never exceeds the tolerance.
  s.grid.build(s.xyz.data(), n, 3, options.tolerance / std::sqrt(3.0) * (1.0 - 1e-6));
  const PointGrid& grid = s.grid;
  const int cells = static_cast<int>(grid.num_cells());
  const float side = static_cast<float>(grid.cell());
  s.parent.resize(static_cast<std::size_t>(cells));
  for (int c = 0; c < cells; ++c) s.parent[c] = c;

  // Neighbour offsets (half of them: each unordered pair of cells once) whose cells can hold a
  // linked pair, nearest first so that most later pairs are already joined.
  const int reach = static_cast<int>(std::ceil(options.tolerance / grid.cell()));
  struct Offset {
    Eigen::Vector3i d;
    double gap2;  // smallest squared distance between two cells this far apart
  };
  std::vector<Offset> offsets;
  for (int dx = -reach; dx <= reach; ++dx) {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dz = -reach; dz <= reach; ++dz) {
        const Eigen::Vector3i d(dx, dy, dz);
        if (std::make_tuple(dx, dy, dz) <= std::make_tuple(0, 0, 0)) continue;
        double gap2 = 0.0;
        for (int k = 0; k < 3; ++k) {
          const double g = std::max(0, std::abs(d[k]) - 1) * grid.cell();
          gap2 += g * g;
        }
        if (gap2 <= options.tolerance * options.tolerance) offsets.push_back({d, gap2});
      }
    }
  }
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Offset& a, const Offset& b) { return a.gap2 < b.gap2; });

  for (const Offset& o : offsets) {
    for (int a = 0; a < cells; ++a) {
      const Eigen::Vector3i ca = grid.cell_coords(static_cast<std::uint32_t>(a));
      const long b = grid.find_cell(ca + o.d);
      if (b < 0) continue;
      int ra = find_root(s.parent, a), rb = find_root(s.parent, static_cast<int>(b));
      if (ra == rb) continue;
      // Box of cell b in metres, to skip the points of a that are too far from all of it.
      const Eigen::Vector3i cb = ca + o.d;
      // Grown by 10 um so that float rounding of the cell bounds can never skip a linked pair.
      const Eigen::Vector3f cb_lo = grid.cell_origin(cb) - Eigen::Vector3f::Constant(kSlack);
      bool linked = false;
      for (const int* i = grid.cell_begin(a); i != grid.cell_end(a) && !linked; ++i) {
        const Eigen::Vector3f p = grid.point(static_cast<std::size_t>(*i));
        if (box_distance2(p, cb_lo, side + 2.0f * kSlack) > tol2) continue;
        for (const int* j = grid.cell_begin(static_cast<std::uint32_t>(b));
             j != grid.cell_end(static_cast<std::uint32_t>(b)); ++j) {
          const Eigen::Vector3f q = grid.point(static_cast<std::size_t>(*j));
          const float ex = p.x() - q.x(), ey = p.y() - q.y(), ez = p.z() - q.z();
          if (ex * ex + ey * ey + ez * ez <= tol2) {
            linked = true;
            break;
          }
        }
      }
      if (linked) s.parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  }

  // Components in the order of their first candidate (PCL's seed order), sizes filtered.
  s.root_cluster.assign(static_cast<std::size_t>(cells), -1);
  std::vector<std::vector<int>> components;
  for (std::size_t k = 0; k < n; ++k) {
    const int root = find_root(s.parent, static_cast<int>(grid.cell_of(k)));
    int& id = s.root_cluster[static_cast<std::size_t>(root)];
    if (id < 0) {
      id = static_cast<int>(components.size());
      components.emplace_back();
    }
    components[static_cast<std::size_t>(id)].push_back(candidates[k]);  // candidates are sorted
  }
  for (std::vector<int>& c : components) {
    const int size = static_cast<int>(c.size());
    if (size >= options.min_points && size <= options.max_points) clusters.push_back(std::move(c));
  }
  std::stable_sort(clusters.begin(), clusters.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return clusters;
}

}  // namespace primgrasp::internal
