// Joining the convex segments of one Euclidean component (merge.h).
#include "merge.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>

#include <Eigen/Core>

#include "crease.h"
#include "key_table.h"
#include "neighbourhood.h"
#include "primgrasp/point_grid.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp::lccp {
namespace {

struct MergeScratch {
  std::vector<float> xyz;
  PointGrid grid;
  std::vector<int> next, parent;
  KeyTable voxels;
  std::vector<double> area;
  std::vector<std::uint8_t> mixed;
  std::vector<long> hits;
  std::vector<int> touched;
};

// Points without a segment take their nearest labelled neighbour's, pass after pass; the rest
// the largest segment's. False when no point has a segment.
bool fill_unlabelled(const PointGrid& grid, const std::vector<float>& xyz, double radius,
                     std::vector<int>& segment, std::vector<int>& next) {
  bool changed = true;
  while (changed) {
    changed = false;
    next = segment;
    for (std::size_t k = 0; k < segment.size(); ++k) {
      if (segment[k] >= 0) continue;
      int best = -1;
      float best_d2 = static_cast<float>(radius * radius) * 1.0001f;
      grid.for_each_within(Eigen::Map<const Eigen::Vector3f>(xyz.data() + 3 * k), radius,
                           [&](std::uint32_t j, float d2) {
                             if (segment[j] >= 0 && d2 < best_d2) {
                               best = segment[j];
                               best_d2 = d2;
                             }
                             return true;
                           });
      if (best >= 0) {
        next[k] = best;
        changed = true;
      }
    }
    segment.swap(next);
  }
  int largest = -1, count = 0;
  std::vector<int> sizes;
  for (int s : segment) {
    if (s < 0) continue;
    if (static_cast<std::size_t>(s) >= sizes.size()) sizes.resize(static_cast<std::size_t>(s) + 1);
    if (++sizes[static_cast<std::size_t>(s)] > count || (sizes[s] == count && s < largest)) {
      count = sizes[static_cast<std::size_t>(s)];
      largest = s;
    }
  }
  if (largest < 0) return false;
  for (int& s : segment) {
    if (s < 0) s = largest;
  }
  return true;
}

// Segment ids made 0 .. S-1 in order of first appearance; returns S.
int compact(std::vector<int>& segment, std::vector<int>& map) {
  map.clear();
  int next_id = 0;
  for (int& s : segment) {
    if (static_cast<std::size_t>(s) >= map.size()) map.resize(static_cast<std::size_t>(s) + 1, -1);
    int& m = map[static_cast<std::size_t>(s)];
    if (m < 0) m = next_id++;
    s = m;
  }
  return next_id;
}

// Contact pairs between segments (points within `radius`), counted from every kStride-th
// point (only the ranking of a segment's neighbours is used; a 1 cm neighbourhood holds ~200
// Kinect points at 0.8 m, so every point would cost 4x as much for the same ranking): per
// segment, its neighbours and the pair counts, ordered by neighbour.
using Contacts = std::vector<std::map<int, long>>;

void count_contacts(const PointGrid& grid, const std::vector<float>& xyz, double radius,
                    const std::vector<int>& segment, int count, MergeScratch& m,
                    Contacts& contact) {
  constexpr std::size_t kStride = 4;
  contact.assign(static_cast<std::size_t>(count), {});
  flag_mixed_cells(grid, segment, radius, m.mixed);
  std::vector<long>& hits = m.hits;  // per segment: pairs of the current point, then added
  std::vector<int>& touched = m.touched;
  hits.assign(static_cast<std::size_t>(count), 0);
  for (std::size_t k = 0; k < segment.size(); k += kStride) {
    if (!m.mixed[grid.cell_of(k)]) continue;  // every point within radius is of its segment
    const int a = segment[k];
    touched.clear();
    grid.for_each_within(Eigen::Map<const Eigen::Vector3f>(xyz.data() + 3 * k), radius,
                         [&](std::uint32_t j, float) {
                           const int b = segment[j];
                           if (a != b && hits[static_cast<std::size_t>(b)]++ == 0) {
                             touched.push_back(b);
                           }
                           return true;
                         });
    for (const int b : touched) {
      long& h = hits[static_cast<std::size_t>(b)];
      contact[static_cast<std::size_t>(a)][b] += h;
      contact[static_cast<std::size_t>(b)][a] += h;
      h = 0;
    }
  }
}

// The neighbour of segment a it has most contact pairs with (ties: the lower id), among those of
// at least `min_area` when `large_only`; -1 when there is none.
int most_touched(const Contacts& contact, const std::vector<double>& size, std::size_t a,
                 double min_area, bool large_only) {
  int to = -1;
  long most = 0;
  for (const auto& [b, pairs] : contact[a]) {
    if (pairs > most && (!large_only || size[static_cast<std::size_t>(b)] >= min_area)) {
      most = pairs;
      to = b;
    }
  }
  return to;
}

// The next segment under `min_area` to join another, and whether it joins a large one: the
// smallest of those touching a segment of at least min_area, else the smallest; -1 when none.
int next_small(const Contacts& contact, const std::vector<double>& size,
               const std::vector<bool>& settled, double min_area, bool& to_large) {
  int small = -1;
  for (int pass = 0; pass < 2 && small < 0; ++pass) {
    to_large = pass == 0;
    for (std::size_t a = 0; a < size.size(); ++a) {
      if (settled[a] || size[a] >= min_area || (small >= 0 && size[a] >= size[small])) continue;
      if (to_large && most_touched(contact, size, a, min_area, true) < 0) continue;
      small = static_cast<int>(a);
    }
  }
  return small;
}

// Each segment under `min_area` (m^2) joins the one it touches most; those touching a segment
// of at least min_area go first (smallest first) and join the large one they touch most, so
// that a surface LCCP cut into single supervoxels (the inside of a mug or a bowl, concave
// everywhere) grows into the segment it hangs from instead of into a second segment of its own;
// then the rest, smallest first, join their most touched neighbour (ties: the lower id).
// `parent` maps each segment to the one it joined (itself when it stays).
void join_small(int count, double min_area, std::vector<double>& size, Contacts& contact,
                std::vector<int>& parent) {
  const std::size_t s = static_cast<std::size_t>(count);
  parent.resize(s);
  for (std::size_t a = 0; a < s; ++a) parent[a] = static_cast<int>(a);
  std::vector<bool> settled(s, false);  // joined another, or without contact
  while (true) {
    bool to_large = false;
    const int small = next_small(contact, size, settled, min_area, to_large);
    if (small < 0) return;
    const std::size_t a = static_cast<std::size_t>(small);
    settled[a] = true;
    const int to = most_touched(contact, size, a, min_area, to_large);
    if (to < 0) continue;  // no neighbour: stays on its own
    parent[a] = to;
    size[static_cast<std::size_t>(to)] += size[a];
    std::map<int, long>& into = contact[static_cast<std::size_t>(to)];
    for (const auto& [x, pairs] : contact[a]) {
      std::map<int, long>& other = contact[static_cast<std::size_t>(x)];
      other.erase(small);
      if (x == to) continue;
      into[x] += pairs;
      other[to] += pairs;
    }
    into.erase(small);
    contact[a].clear();
  }
}

// The surface area of each segment (m^2), from the voxels of side kAreaVoxel its points occupy:
// a count of points depends on the sensor's resolution and range (a stereo camera at 0.6 m gives
// a mug four times the points a Kinect at 1 m does), the occupied voxels do not while the points
// are denser than the voxels. A surface tilted against the voxel axes occupies up to ~1.7x its
// area; the threshold it is compared with was chosen on such counts. `segment` empty: the
// whole component as one segment (count 1).
constexpr double kAreaVoxel = 0.005;

void segment_areas(const std::vector<float>& xyz, const std::vector<int>& segment, int count,
                   KeyTable& voxels, std::vector<double>& area) {
  const std::size_t n = xyz.size() / 3;
  voxels.reset(n);
  area.assign(static_cast<std::size_t>(count), 0.0);
  int distinct = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t s = segment.empty() ? 0 : static_cast<std::uint64_t>(segment[k]);
    std::uint64_t key = s;
    for (int axis = 0; axis < 3; ++axis) {
      const double v = std::floor(xyz[3 * k + static_cast<std::size_t>(axis)] / kAreaVoxel);
      key = (key << 15) | (static_cast<std::uint64_t>(static_cast<std::int64_t>(v)) & 0x7fffu);
    }
    if (voxels.insert(key, distinct) != distinct) continue;  // a voxel already counted
    ++distinct;
    area[s] += kAreaVoxel * kAreaVoxel;
  }
}

int root(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)];
  return a;
}

}  // namespace

void merge_segments(const PointCloud& cloud, const std::vector<int>& component,
                    std::vector<int>& segment, double min_area, const CreaseParams& crease,
                    std::vector<std::vector<int>>& out) {
  const double contact_radius = crease.contact_radius;
  MergeScratch& m = thread_scratch<MergeScratch>();
  const std::size_t n = component.size();
  m.xyz.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Vector3f>(m.xyz.data() + 3 * k) =
        cloud.points[static_cast<std::size_t>(component[k])];
  }
  segment_areas(m.xyz, {}, 1, m.voxels, m.area);
  if (m.area[0] < 2 * min_area) {  // too small to hold two segments of min_area: one object
    out.push_back(component);
    return;
  }
  m.grid.build(m.xyz.data(), n, 3, contact_radius);
  if (!fill_unlabelled(m.grid, m.xyz, contact_radius, segment, m.next)) {
    out.push_back(component);
    return;
  }
  const int count = compact(segment, m.next);
  segment_areas(m.xyz, segment, count, m.voxels, m.area);
  Contacts contact;
  count_contacts(m.grid, m.xyz, contact_radius, segment, count, m, contact);
  join_small(count, min_area, m.area, contact, m.parent);
  for (int& s : segment) s = root(m.parent, s);
  if (crease.angle_deg > 0) join_smooth_boundaries(m.grid, m.xyz, count, crease, segment);
  const std::size_t first = out.size();
  m.next.assign(static_cast<std::size_t>(count), -1);  // segment -> its cluster in `out`
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = static_cast<std::size_t>(segment[k]);
    if (m.next[r] < 0) {
      m.next[r] = static_cast<int>(out.size() - first);
      out.emplace_back();
    }
    out[first + static_cast<std::size_t>(m.next[r])].push_back(component[k]);
  }
}

}  // namespace primgrasp::lccp
