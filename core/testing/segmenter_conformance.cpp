// The segmenter checks of primgrasp/testing/segmenter_conformance.h.
#include "primgrasp/testing/segmenter_conformance.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <set>
#include <string>
#include <vector>

namespace primgrasp::testing {
// Descriptor of a segmenter: ABI version, kind, a name [a-z0-9_]+, x.y.z version, a documented
// schema, make_segmenter set and no other factory.
CheckResult check_segmenter_descriptor(const PluginDescriptor* d) {
  CheckResult r = check_descriptor(d);
  if (!r.passed()) return r;
  if (d->kind != PluginKind::kSegmenter) r.fail("kind is not segmenter");
  if (d->config_schema != nullptr) r.merge(check_schema(d->config_schema, d->kind), "");
  return r;
}

namespace {

// A test scene in the camera frame (z forward, y down): a table 0.8 m below the optical axis
// seen from 1 m, and on it `boxes` axis-aligned boxes 6 x 6 x 8 cm, 12 cm apart, sampled on the
// visible faces (top and front) every 4 mm. Organized (one row per face sample row, NaN-padded)
// when `organized`, with a colour per box when `colour`. Candidates: the box points.
struct SegmenterScene {
  PointCloud cloud;
  std::vector<int> candidates;
  std::vector<int> box_of;  // per point: box index, -1 for the table
  SupportPlane plane;
  Eigen::Matrix4d camera_to_base = Eigen::Matrix4d::Identity();
};

SegmenterScene segmenter_scene(int boxes, bool organized, bool colour) {
  SegmenterScene s;
  const float table_y = 0.8f, step = 0.004f, side = 0.06f, height = 0.08f;
  std::vector<Eigen::Vector3f> pts;
  std::vector<int> owner;
  for (float x = -0.3f; x <= 0.3f; x += 2 * step) {  // the table, coarser
    for (float z = 0.9f; z <= 1.3f; z += 2 * step) {
      pts.emplace_back(x, table_y, z);
      owner.push_back(-1);
    }
  }
  for (int b = 0; b < boxes; ++b) {
    const float x0 = -0.15f + 0.18f * static_cast<float>(b), z0 = 1.0f;
    for (float u = 0; u <= side; u += step) {
      for (float v = 0; v <= side; v += step) {  // top face
        pts.emplace_back(x0 + u, table_y - height, z0 + v);
        owner.push_back(b);
      }
      for (float v = step; v <= height; v += step) {  // front face, facing the camera
        pts.emplace_back(x0 + u, table_y - height + v, z0);
        owner.push_back(b);
      }
    }
  }
  const std::size_t width = 64;
  const std::size_t rows = (pts.size() + width - 1) / width;
  const std::size_t n = organized ? rows * width : pts.size();
  const float nan = std::nanf("");
  s.cloud.points.assign(n, Eigen::Vector3f(nan, nan, nan));
  s.box_of.assign(n, -1);
  if (colour) s.cloud.rgb.assign(n, 0x808080u);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    s.cloud.points[i] = pts[i];
    s.box_of[i] = owner[i];
    if (colour && owner[i] >= 0) s.cloud.rgb[i] = owner[i] % 2 ? 0xc02020u : 0x2020c0u;
    if (owner[i] >= 0) s.candidates.push_back(static_cast<int>(i));
  }
  s.cloud.width = static_cast<std::uint32_t>(organized ? width : n);
  s.cloud.height = static_cast<std::uint32_t>(organized ? rows : 1);
  s.plane.found = true;
  s.plane.normal = Eigen::Vector3d(0, -1, 0);  // toward the camera
  s.plane.offset = table_y;                    // n . p + d = 0 on the table
  return s;
}

// The rules of primgrasp/segmenter.h on one output: indices are candidates, none twice.
void check_clusters(const std::vector<std::vector<int>>& clusters, const SegmenterScene& s,
                    const std::string& what, CheckResult& r) {
  std::set<int> seen;
  for (const std::vector<int>& c : clusters) {
    for (int i : c) {
      if (!std::binary_search(s.candidates.begin(), s.candidates.end(), i)) {
        r.fail(what + ": index " + std::to_string(i) + " is not a candidate");
        return;
      }
      if (!seen.insert(i).second) {
        r.fail(what + ": index " + std::to_string(i) + " is in two clusters");
        return;
      }
    }
  }
}

// Runs the segmenter, turning an exception into a failure; false when it threw.
bool run_segmenter(const Segmenter& seg, const SegmenterScene& s,
                   std::vector<std::vector<int>>& out, const std::string& what, CheckResult& r) {
  const SegmenterInput in{s.cloud, s.candidates, s.plane, s.camera_to_base, 0.02};
  try {
    seg.segment(in, out);
  } catch (const std::exception& e) {
    r.fail(what + ": threw " + e.what());
    return false;
  }
  return true;
}

// The clusters of at least 90 % of a box's points, each holding only that box: how many boxes
// come out whole and alone.
int whole_boxes(const std::vector<std::vector<int>>& clusters, const SegmenterScene& s, int boxes) {
  int whole = 0;
  for (int b = 0; b < boxes; ++b) {
    const auto total = std::count(s.box_of.begin(), s.box_of.end(), b);
    for (const std::vector<int>& c : clusters) {
      const auto mine = std::count_if(c.begin(), c.end(), [&](int i) { return s.box_of[i] == b; });
      if (mine == static_cast<long>(c.size()) && mine >= 0.9 * static_cast<double>(total)) {
        ++whole;
        break;
      }
    }
  }
  return whole;
}

}  // namespace

// Behaviour: no candidates gives no cluster; three boxes 12 cm apart on a table -- unorganized
// without colour, and organized with colour -- come out as three clusters, each box whole and
// alone; every output follows the rules of primgrasp/segmenter.h; a second run on the same input
// (with the output buffer holding the first run's clusters) gives the same clusters; name() is
// the descriptor's name when `name` is given.
CheckResult check_segmenter(const Segmenter& seg, const std::string& name) {
  CheckResult r;
  if (!name.empty() && seg.name() != name) {
    r.fail("name() is '" + seg.name() + "', expected '" + name + "'");
  }
  std::vector<std::vector<int>> out;
  SegmenterScene empty = segmenter_scene(0, false, false);
  if (run_segmenter(seg, empty, out, "no candidates", r) && !out.empty()) {
    bool any = false;
    for (const auto& c : out) any = any || !c.empty();
    if (any) r.fail("no candidates: a cluster with points");
  }
  for (const bool organized : {false, true}) {
    const std::string what = organized ? "organized, colour" : "unorganized, no colour";
    const SegmenterScene s = segmenter_scene(3, organized, organized);
    std::vector<std::vector<int>> first;
    if (!run_segmenter(seg, s, first, what, r)) continue;
    check_clusters(first, s, what, r);
    const int whole = whole_boxes(first, s, 3);
    if (whole != 3) r.fail(what + ": " + std::to_string(whole) + " of 3 separate boxes whole");
    std::vector<std::vector<int>> again = first;
    if (!run_segmenter(seg, s, again, what + ", again", r)) continue;
    auto sorted = [](std::vector<std::vector<int>> c) {
      for (auto& v : c) std::sort(v.begin(), v.end());
      c.erase(std::remove_if(c.begin(), c.end(), [](const auto& v) { return v.empty(); }), c.end());
      std::sort(c.begin(), c.end());
      return c;
    };
    if (sorted(first) != sorted(again)) r.fail(what + ": a second run gives other clusters");
  }
  return r;
}

}  // namespace primgrasp::testing
