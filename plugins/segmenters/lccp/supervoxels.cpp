// The lccp segmenter's supervoxels on a hashed voxel grid (supervoxels.h).
#include "supervoxels.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Eigenvalues>

#include "key_table.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp::lccp {
namespace {

constexpr int kKeyBits = 21;  // per axis of a packed grid key
constexpr std::uint32_t kKeyMax = (1u << kKeyBits) - 1;

std::uint64_t pack(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return (std::uint64_t{x} << (2 * kKeyBits)) | (std::uint64_t{y} << kKeyBits) | z;
}

std::uint32_t axis_of(std::uint64_t key, int axis) {
  return static_cast<std::uint32_t>(key >> ((2 - axis) * kKeyBits)) & kKeyMax;
}

// The bits of v spread to every third bit.
std::uint64_t spread(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// Morton code of a packed key, x the most significant axis (an octree's child order).
std::uint64_t morton(std::uint64_t key) {
  return spread(axis_of(key, 0)) << 2 | spread(axis_of(key, 1)) << 1 | spread(axis_of(key, 2));
}

struct SupervoxelScratch {
  KeyTable table;
  std::vector<std::uint64_t> key, point_key, code;
  std::vector<int> order, rank, seeds, owner;
  std::vector<float> distance;
  std::vector<Eigen::Vector3d> sum, s1;
  std::vector<Eigen::Matrix3d> s2;
  std::vector<int> count;
  std::vector<std::vector<int>> leaves;
  std::vector<std::uint32_t> stamp;
  std::vector<Eigen::Vector3f> transformed, colour;
};

// The origin of a grid of cells of side `res` over [lo, hi] as PCL's octree places it: the
// bounds centred in a cube of 2^depth cells, depth the least that holds them (at least 1).
Eigen::Vector3d centred_origin(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double res) {
  const double eps = std::numeric_limits<float>::epsilon();
  double cells = 2;
  for (int a = 0; a < 3; ++a) cells = std::max(cells, std::ceil((hi[a] - lo[a] - eps) / res));
  const double side = std::ldexp(res, static_cast<int>(std::ceil(std::log2(cells) - eps)));
  Eigen::Vector3d origin = lo;
  for (int a = 0; a < 3; ++a) {
    const double over = (side - (hi[a] - lo[a])) / 2;
    if (over > eps) origin[a] -= over;
  }
  return origin;
}

// The packed key of p on the grid of side res from origin; kNoKey beyond kKeyMax cells.
std::uint64_t key_of(const Eigen::Vector3f& p, const Eigen::Vector3d& origin, double res) {
  const Eigen::Vector3d c = (p.cast<double>() - origin) / res;
  if (!(c.array() >= 0).all() || (c.array() >= kKeyMax).any()) return kNoKey;
  return pack(static_cast<std::uint32_t>(c.x()), static_cast<std::uint32_t>(c.y()),
              static_cast<std::uint32_t>(c.z()));
}

// Grid keys of the points in the single-camera space (x / z, y / z, ln z); kNoKey for points
// without one.
void point_keys(const float* xyz, std::size_t n, float voxel, SupervoxelScratch& s) {
  std::vector<Eigen::Vector3f>& t = s.transformed;
  t.resize(n);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (std::size_t k = 0; k < n; ++k) {
    const float x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
    t[k] = z > 0 ? Eigen::Vector3f(x / z, y / z, std::log(z))
                 : Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
    if (!t[k].allFinite()) continue;
    lo = lo.cwiseMin(t[k]);
    hi = hi.cwiseMax(t[k]);
  }
  const Eigen::Vector3d origin = centred_origin(lo.cast<double>(), hi.cast<double>(), voxel);
  s.point_key.assign(n, kNoKey);
  for (std::size_t k = 0; k < n; ++k) {
    if (t[k].allFinite()) s.point_key[k] = key_of(t[k], origin, voxel);
  }
}

// The points' voxels in Morton order of their keys: s.key (per voxel), s.table (key -> voxel),
// v.of_point.
void index_voxels(const float* xyz, std::size_t n, float voxel, Voxels& v, SupervoxelScratch& s) {
  point_keys(xyz, n, voxel, s);
  s.table.reset(n);
  s.key.clear();
  v.of_point.assign(n, -1);  // first in order of first appearance
  for (std::size_t k = 0; k < n; ++k) {
    if (s.point_key[k] == kNoKey) continue;
    const int id = s.table.insert(s.point_key[k], static_cast<int>(s.key.size()));
    if (id == static_cast<int>(s.key.size())) s.key.push_back(s.point_key[k]);
    v.of_point[k] = id;
  }
  const std::size_t count = s.key.size();
  s.code.resize(count);
  for (std::size_t i = 0; i < count; ++i) s.code[i] = morton(s.key[i]);
  s.order.resize(count);
  std::iota(s.order.begin(), s.order.end(), 0);
  std::sort(s.order.begin(), s.order.end(), [&](int a, int b) { return s.code[a] < s.code[b]; });
  s.rank.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    s.rank[static_cast<std::size_t>(s.order[i])] = static_cast<int>(i);
    s.code[i] = s.key[static_cast<std::size_t>(s.order[i])];
  }
  s.key.swap(s.code);
  s.table.reset(count);
  for (std::size_t i = 0; i < count; ++i) s.table.insert(s.key[i], static_cast<int>(i));
  for (int& i : v.of_point) {
    if (i >= 0) i = s.rank[static_cast<std::size_t>(i)];
  }
}

// Each voxel's mean position and colour.
void average_points(const float* xyz, const std::uint32_t* rgb, std::size_t n, Voxels& v,
                    SupervoxelScratch& s) {
  const std::size_t count = s.key.size();
  s.sum.assign(count, Eigen::Vector3d::Zero());
  s.colour.assign(count, Eigen::Vector3f::Zero());
  s.count.assign(count, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (v.of_point[k] < 0) continue;
    const std::size_t i = static_cast<std::size_t>(v.of_point[k]);
    s.sum[i] += Eigen::Map<const Eigen::Vector3f>(xyz + 3 * k).cast<double>();
    const std::uint32_t c = rgb ? rgb[k] : 0x808080u;
    s.colour[i] +=
        Eigen::Vector3f(static_cast<float>((c >> 16) & 0xff), static_cast<float>((c >> 8) & 0xff),
                        static_cast<float>(c & 0xff));
    ++s.count[i];
  }
  v.centre.resize(count);
  v.rgb.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    v.centre[i] = (s.sum[i] / s.count[i]).cast<float>();
    v.rgb[i] = s.colour[i] / static_cast<float>(s.count[i]);
  }
}

// The up to 26 voxels around each voxel on the grid (CSR in v.first / v.neighbours).
void link_neighbours(Voxels& v, const SupervoxelScratch& s) {
  const std::size_t count = s.key.size();
  v.first.assign(count + 1, 0);
  v.neighbours.clear();
  for (std::size_t i = 0; i < count; ++i) {
    const std::int64_t x = axis_of(s.key[i], 0), y = axis_of(s.key[i], 1), z = axis_of(s.key[i], 2);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if ((dx == 0 && dy == 0 && dz == 0) || x + dx < 0 || y + dy < 0 || z + dz < 0) continue;
          const int j = s.table.find(pack(static_cast<std::uint32_t>(x + dx),
                                          static_cast<std::uint32_t>(y + dy),
                                          static_cast<std::uint32_t>(z + dz)));
          if (j >= 0) v.neighbours.push_back(j);
        }
      }
    }
    v.first[i + 1] = static_cast<int>(v.neighbours.size());
  }
}

// Each voxel's normal from the centres of itself, its neighbours and their neighbours (each
// counted once per path): per voxel the sums over its neighbours first, so that the second ring
// costs one pass over the first. Coordinates relative to the first voxel (doubles).
void voxel_normals(Voxels& v, SupervoxelScratch& s) {
  const std::size_t count = v.centre.size();
  v.normal.assign(count, Eigen::Vector3f::Zero());
  if (count == 0) return;
  const Eigen::Vector3d origin = v.centre[0].cast<double>();
  auto rel = [&](int i) { return (v.centre[static_cast<std::size_t>(i)].cast<double>() - origin); };
  s.s1.assign(count, Eigen::Vector3d::Zero());
  s.s2.assign(count, Eigen::Matrix3d::Zero());
  for (std::size_t j = 0; j < count; ++j) {
    for (int e = v.first[j]; e < v.first[j + 1]; ++e) {
      const Eigen::Vector3d c = rel(v.neighbours[static_cast<std::size_t>(e)]);
      s.s1[j] += c;
      s.s2[j] += c * c.transpose();
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3f towards = -v.centre[i].normalized();
    if (v.first[i] == v.first[i + 1]) {
      v.normal[i] = towards;
      continue;
    }
    Eigen::Vector3d sum = rel(static_cast<int>(i));
    Eigen::Matrix3d sq = sum * sum.transpose();
    double m = 1;
    for (int e = v.first[i]; e < v.first[i + 1]; ++e) {
      const std::size_t j = static_cast<std::size_t>(v.neighbours[static_cast<std::size_t>(e)]);
      const Eigen::Vector3d c = rel(static_cast<int>(j));
      sum += c + s.s1[j];
      sq += c * c.transpose() + s.s2[j];
      m += 1 + (v.first[j + 1] - v.first[j]);
    }
    const Eigen::Vector3d mean = sum / m;
    const Eigen::Matrix3d cov = sq / m - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(cov);
    Eigen::Vector3f n = eig.eigenvectors().col(0).cast<float>().normalized();
    if (n.dot(towards) < 0) n = -n;
    v.normal[i] = n;
  }
}

// The origin of the seed cells as PCL's search octree reaches it adding the points in order:
// a cube of two cells centred on the first point, doubled away from each point beyond it.
Eigen::Vector3d grown_origin(const std::vector<Eigen::Vector3f>& points, double res) {
  const double eps = std::numeric_limits<float>::epsilon();
  const Eigen::Vector3d first = points[0].cast<double>();
  Eigen::Vector3d lo = first.array() - res, hi = first.array() + res;
  int depth = 1;
  for (const Eigen::Vector3f& pf : points) {
    const Eigen::Vector3d q = pf.cast<double>();
    while (true) {
      const bool below = (q.array() < lo.array()).any();
      const Eigen::Array<bool, 3, 1> above = q.array() >= hi.array();
      if (!below && !above.any()) break;
      const double side = std::ldexp(res, depth);
      for (int a = 0; a < 3; ++a) {
        if (!above[a]) lo[a] -= side;
      }
      ++depth;
      hi = lo.array() + (std::ldexp(res, depth) - eps);
    }
  }
  return lo;
}

// Voxels binned in seed cells of side `side` from grown_origin, cells in Morton order (kept
// per thread across frames).
struct SeedCells {
  Eigen::Vector3d origin;
  std::vector<std::uint64_t> key;  // per voxel: its cell
  std::vector<int> order, first;   // cell q's voxels: order[first[q]] .. order[first[q + 1] - 1]
  KeyTable table;                  // cell key -> q
  std::vector<std::uint64_t> code;

  void build(const std::vector<Eigen::Vector3f>& centres, double side) {
    const std::size_t count = centres.size();
    origin = grown_origin(centres, side);
    key.resize(count);
    code.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      key[i] = key_of(centres[i], origin, side);
      code[i] = morton(key[i]);
    }
    order.resize(count);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return code[a] != code[b] ? code[a] < code[b] : a < b; });
    table.reset(count);
    first.clear();
    for (std::size_t r = 0; r < count; ++r) {
      const std::uint64_t c = key[static_cast<std::size_t>(order[r])];
      if (r > 0 && c == key[static_cast<std::size_t>(order[r - 1])]) continue;
      table.insert(c, static_cast<int>(first.size()));
      first.push_back(static_cast<int>(r));
    }
    first.push_back(static_cast<int>(count));
  }
  std::size_t size() const { return first.size() - 1; }
  std::uint64_t cell(std::size_t q) const {
    return key[static_cast<std::size_t>(order[static_cast<std::size_t>(first[q])])];
  }
  // Calls f(voxel) for every voxel in the 27 cells around cell key c.
  template <class Fn>
  void for_each_around(std::uint64_t c, Fn&& f) const {
    const std::int64_t x = axis_of(c, 0), y = axis_of(c, 1), z = axis_of(c, 2);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (x + dx < 0 || y + dy < 0 || z + dz < 0) continue;
          const int q = table.find(pack(static_cast<std::uint32_t>(x + dx),
                                        static_cast<std::uint32_t>(y + dy),
                                        static_cast<std::uint32_t>(z + dz)));
          for (int r = q < 0 ? 0 : first[static_cast<std::size_t>(q)];
               q >= 0 && r < first[static_cast<std::size_t>(q) + 1]; ++r) {
            f(static_cast<std::size_t>(order[static_cast<std::size_t>(r)]));
          }
        }
      }
    }
  }
};

// Seed voxels (supervoxels.h, step 2), in Morton order of their seed cells. The nearest voxel
// to a cell's centre and the voxels within seed / 2 of it lie in the 27 cells around the cell.
void select_seeds(const Voxels& v, const SupervoxelParams& p, SupervoxelScratch& s) {
  s.seeds.clear();
  if (v.centre.empty()) return;
  SeedCells& cells = thread_scratch<SeedCells>();
  cells.build(v.centre, p.seed);
  const float radius = 0.5f * p.seed;
  const float min_points = 0.05f * radius * radius * 3.1415926536f / (p.voxel * p.voxel);
  s.stamp.assign(v.centre.size(), 0);
  for (std::size_t q = 0; q < cells.size(); ++q) {
    const std::uint64_t c = cells.cell(q);
    const Eigen::Vector3d ijk(axis_of(c, 0), axis_of(c, 1), axis_of(c, 2));
    const Eigen::Vector3f centre =
        (cells.origin + double{p.seed} * (ijk.array() + 0.5).matrix()).cast<float>();
    std::size_t best = 0;
    float best_d2 = std::numeric_limits<float>::max();
    cells.for_each_around(c, [&](std::size_t i) {
      const float d2 = (v.centre[i] - centre).squaredNorm();
      if (d2 < best_d2 || (d2 == best_d2 && i < best)) {
        best = i;
        best_d2 = d2;
      }
    });
    if (s.stamp[best]) continue;  // already the seed of another cell
    int within = 0;
    cells.for_each_around(c, [&](std::size_t i) {
      within += (v.centre[i] - v.centre[best]).norm() <= radius ? 1 : 0;
    });
    if (static_cast<float>(within) > min_points) {
      s.stamp[best] = 1;
      s.seeds.push_back(static_cast<int>(best));
    }
  }
}

}  // namespace

namespace {

// A supervoxel's centre during growth.
struct Centre {
  Eigen::Vector3f xyz = Eigen::Vector3f::Zero(), normal = Eigen::Vector3f::Zero(),
                  rgb = Eigen::Vector3f::Zero();
};

float distance(const Centre& a, const Voxels& v, std::size_t i, const SupervoxelParams& p) {
  return p.normal * (1.0f - std::abs(a.normal.dot(v.normal[i]))) +
         p.color * (a.rgb - v.rgb[i]).norm() / 255.0f +
         p.spatial * (a.xyz - v.centre[i]).norm() / p.seed;
}

// Supervoxel h takes the neighbours of its voxels that are nearer its centre than to their
// current owner's (as that owner's centre was when it took them).
void expand(int h, const Centre& centre, const Voxels& v, const SupervoxelParams& p,
            SupervoxelScratch& s) {
  std::vector<int>& leaves = s.leaves[static_cast<std::size_t>(h)];
  const std::size_t before = leaves.size();
  for (std::size_t r = 0; r < before; ++r) {
    const std::size_t l = static_cast<std::size_t>(leaves[r]);
    if (s.owner[l] != h) continue;  // taken by another since
    for (int e = v.first[l]; e < v.first[l + 1]; ++e) {
      const std::size_t j = static_cast<std::size_t>(v.neighbours[static_cast<std::size_t>(e)]);
      if (s.owner[j] == h) continue;
      const float d = distance(centre, v, j, p);
      if (d < s.distance[j]) {
        s.distance[j] = d;
        s.owner[j] = h;
        leaves.push_back(static_cast<int>(j));
      }
    }
  }
}

// Drops the voxels h no longer owns (and repeats) from its list; recomputes its centre. False
// when h owns none.
bool update_centre(int h, const Voxels& v, SupervoxelScratch& s, std::uint32_t round,
                   Centre& centre) {
  std::vector<int>& leaves = s.leaves[static_cast<std::size_t>(h)];
  std::size_t kept = 0;
  Centre sum;
  for (const int l : leaves) {
    const std::size_t i = static_cast<std::size_t>(l);
    if (s.owner[i] != h || s.stamp[i] == round) continue;
    s.stamp[i] = round;
    leaves[kept++] = l;
    sum.xyz += v.centre[i];
    sum.normal += v.normal[i];
    sum.rgb += v.rgb[i];
  }
  leaves.resize(kept);
  if (kept == 0) return false;
  centre.xyz = sum.xyz / static_cast<float>(kept);
  centre.normal = sum.normal.normalized();
  centre.rgb = sum.rgb / static_cast<float>(kept);
  return true;
}

// Grows the seeds (supervoxels.h, step 3); per seed its centre, alive[h] when it owns voxels.
void grow(const Voxels& v, const SupervoxelParams& p, SupervoxelScratch& s,
          std::vector<Centre>& centre, std::vector<char>& alive) {
  const std::size_t seeds = s.seeds.size();
  s.owner.assign(v.centre.size(), -1);
  s.distance.assign(v.centre.size(), std::numeric_limits<float>::max());
  s.stamp.assign(v.centre.size(), 0);
  if (s.leaves.size() < seeds) s.leaves.resize(seeds);
  centre.assign(seeds, Centre{});
  alive.assign(seeds, 1);
  for (std::size_t h = 0; h < seeds; ++h) {
    s.leaves[h].assign(1, s.seeds[h]);
    s.owner[static_cast<std::size_t>(s.seeds[h])] = static_cast<int>(h);
  }
  const int depth = static_cast<int>(1.8f * p.seed / p.voxel);
  for (int round = 1; round < depth; ++round) {
    for (std::size_t h = 0; h < seeds; ++h) {
      if (alive[h]) expand(static_cast<int>(h), centre[h], v, p, s);
    }
    for (std::size_t h = 0; h < seeds; ++h) {
      if (alive[h]) {
        alive[h] =
            update_centre(static_cast<int>(h), v, s, static_cast<std::uint32_t>(round), centre[h]);
      }
    }
  }
}

// The supervoxels that own voxels, in seed order, and which of them touch.
void collect(const Voxels& v, const SupervoxelScratch& s, const std::vector<Centre>& centre,
             const std::vector<char>& alive, Supervoxels& out) {
  std::vector<int> position(centre.size(), -1);
  out.centre.clear();
  out.normal.clear();
  out.rgb.clear();
  for (std::size_t h = 0; h < centre.size(); ++h) {
    if (!alive[h]) continue;
    position[h] = static_cast<int>(out.centre.size());
    out.centre.push_back(centre[h].xyz);
    out.normal.push_back(centre[h].normal);
    out.rgb.push_back(centre[h].rgb);
  }
  out.of_voxel.assign(v.centre.size(), -1);
  out.adjacent.clear();
  for (std::size_t i = 0; i < v.centre.size(); ++i) {
    if (s.owner[i] < 0) continue;
    const int a = position[static_cast<std::size_t>(s.owner[i])];
    out.of_voxel[i] = a;
    for (int e = v.first[i]; e < v.first[i + 1]; ++e) {
      const int o = s.owner[static_cast<std::size_t>(v.neighbours[static_cast<std::size_t>(e)])];
      if (o < 0) continue;
      const int b = position[static_cast<std::size_t>(o)];
      if (a < b) out.adjacent.emplace_back(a, b);
    }
  }
  std::sort(out.adjacent.begin(), out.adjacent.end());
  out.adjacent.erase(std::unique(out.adjacent.begin(), out.adjacent.end()), out.adjacent.end());
}

}  // namespace

void compute_supervoxels(const float* xyz, const std::uint32_t* rgb, std::size_t n,
                         const SupervoxelParams& params, Voxels& voxels, Supervoxels& out) {
  SupervoxelScratch& s = thread_scratch<SupervoxelScratch>();
  index_voxels(xyz, n, params.voxel, voxels, s);
  average_points(xyz, rgb, n, voxels, s);
  link_neighbours(voxels, s);
  voxel_normals(voxels, s);
  select_seeds(voxels, params, s);
  std::vector<Centre> centre;
  std::vector<char> alive;
  grow(voxels, params, s, centre, alive);
  collect(voxels, s, centre, alive, out);
}

}  // namespace primgrasp::lccp
