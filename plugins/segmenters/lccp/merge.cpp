// Joining the convex segments of one Euclidean component (merge.h).
#include "merge.h"

#include <algorithm>
#include <cstddef>
#include <map>

#include <Eigen/Core>

#include "primgrasp/point_grid.h"
#include "primgrasp/thread_scratch.h"

namespace primgrasp::lccp {
namespace {

struct MergeScratch {
  std::vector<float> xyz;
  PointGrid grid;
  std::vector<int> next, size, parent;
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
                    const std::vector<int>& segment, int count, Contacts& contact) {
  constexpr std::size_t kStride = 4;
  contact.assign(static_cast<std::size_t>(count), {});
  for (std::size_t k = 0; k < segment.size(); k += kStride) {
    const int a = segment[k];
    grid.for_each_within(Eigen::Map<const Eigen::Vector3f>(xyz.data() + 3 * k), radius,
                         [&](std::uint32_t j, float) {
                           const int b = segment[j];
                           if (a != b) {
                             ++contact[static_cast<std::size_t>(a)][b];
                             ++contact[static_cast<std::size_t>(b)][a];
                           }
                           return true;
                         });
  }
}

// Smallest first, each segment under `min_points` joins the one it touches most (ties: the
// lower id); `parent` maps each segment to the one it joined (itself when it stays).
void join_small(int count, int min_points, std::vector<int>& size, Contacts& contact,
                std::vector<int>& parent) {
  const std::size_t s = static_cast<std::size_t>(count);
  parent.resize(s);
  for (std::size_t a = 0; a < s; ++a) parent[a] = static_cast<int>(a);
  std::vector<bool> settled(s, false);  // joined another, or without contact
  while (true) {
    int small = -1;
    for (std::size_t a = 0; a < s; ++a) {
      if (!settled[a] && size[a] < min_points && (small < 0 || size[a] < size[small])) {
        small = static_cast<int>(a);
      }
    }
    if (small < 0) return;
    const std::size_t a = static_cast<std::size_t>(small);
    settled[a] = true;
    int to = -1;
    long most = 0;
    for (const auto& [b, pairs] : contact[a]) {
      if (pairs > most) {
        most = pairs;
        to = b;
      }
    }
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

int root(std::vector<int>& parent, int a) {
  while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)];
  return a;
}

}  // namespace

void merge_segments(const PointCloud& cloud, const std::vector<int>& component,
                    std::vector<int>& segment, double contact_radius, int min_points,
                    std::vector<std::vector<int>>& out) {
  MergeScratch& m = thread_scratch<MergeScratch>();
  const std::size_t n = component.size();
  m.xyz.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Vector3f>(m.xyz.data() + 3 * k) =
        cloud.points[static_cast<std::size_t>(component[k])];
  }
  m.grid.build(m.xyz.data(), n, 3, contact_radius);
  if (!fill_unlabelled(m.grid, m.xyz, contact_radius, segment, m.next)) {
    out.push_back(component);
    return;
  }
  const int count = compact(segment, m.next);
  m.size.assign(static_cast<std::size_t>(count), 0);
  for (int s : segment) ++m.size[static_cast<std::size_t>(s)];
  Contacts contact;
  count_contacts(m.grid, m.xyz, contact_radius, segment, count, contact);
  join_small(count, min_points, m.size, contact, m.parent);
  const std::size_t first = out.size();
  m.next.assign(static_cast<std::size_t>(count), -1);  // root -> its cluster in `out`
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = static_cast<std::size_t>(root(m.parent, segment[k]));
    if (m.next[r] < 0) {
      m.next[r] = static_cast<int>(out.size() - first);
      out.emplace_back();
    }
    out[first + static_cast<std::size_t>(m.next[r])].push_back(component[k]);
  }
}

}  // namespace primgrasp::lccp
