// The lccp segmenter's supervoxels (supervoxels.h) on synthetic planes whose voxels, normals and
// adjacency are known: a fronto-parallel square at 1 m falls on a 16 x 16 voxel grid (PCL's
// centred octree origin), a tilted plane gives every voxel the plane's normal, and two planes
// apart share no supervoxel edge.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "supervoxels.h"

namespace {

using primgrasp::lccp::compute_supervoxels;
using primgrasp::lccp::SupervoxelParams;
using primgrasp::lccp::Supervoxels;
using primgrasp::lccp::Voxels;

// An n x n grid of points `spacing` apart from (x0, y0), z = z0 + slope * x.
std::vector<float> plane(int n, float spacing, float x0, float y0, float z0, float slope) {
  std::vector<float> xyz;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float x = x0 + spacing * static_cast<float>(i),
                  y = y0 + spacing * static_cast<float>(j);
      xyz.insert(xyz.end(), {x, y, z0 + slope * x});
    }
  }
  return xyz;
}

// 80 x 80 points 1.5 mm apart at z = 1: extent 118.5 mm, so the octree holds 16 voxels of
// 7.5 mm per axis, its origin 0.75 mm below the first point; no point lies within 0.75 mm of a
// voxel boundary, and each voxel holds 5 x 5 points.
std::vector<float> square_at_1m() {
  return plane(80, 0.0015f, -0.06f, -0.06f, 1.0f, 0.0f);
}

struct Result {
  Voxels voxels;
  Supervoxels supervoxels;
};

Result run(const std::vector<float>& xyz, const SupervoxelParams& p = {}) {
  Result r;
  compute_supervoxels(xyz.data(), nullptr, xyz.size() / 3, p, r.voxels, r.supervoxels);
  return r;
}

int degree(const Voxels& v, std::size_t i) {
  return v.first[i + 1] - v.first[i];
}

TEST(LccpSupervoxels, SquareAtOneMetreFallsOnASixteenBySixteenGrid) {
  const std::vector<float> xyz = square_at_1m();
  const Result r = run(xyz);
  const Voxels& v = r.voxels;
  ASSERT_EQ(v.centre.size(), 256u);
  std::vector<int> count(v.centre.size(), 0);
  std::vector<Eigen::Vector3d> sum(v.centre.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < xyz.size() / 3; ++k) {
    ASSERT_GE(v.of_point[k], 0);
    const std::size_t i = static_cast<std::size_t>(v.of_point[k]);
    ++count[i];
    sum[i] += Eigen::Vector3d(xyz[3 * k], xyz[3 * k + 1], xyz[3 * k + 2]);
  }
  for (std::size_t i = 0; i < v.centre.size(); ++i) {
    EXPECT_EQ(count[i], 25) << "voxel " << i;
    EXPECT_LT((v.centre[i].cast<double>() - sum[i] / count[i]).norm(), 1e-6);
    EXPECT_LT((v.normal[i] - Eigen::Vector3f(0, 0, -1)).norm(), 1e-5) << "voxel " << i;
  }
  // On a 16 x 16 grid: 4 corners with 3 neighbours, 56 border voxels with 5, 196 inside with 8.
  std::vector<int> by_degree(27, 0);
  for (std::size_t i = 0; i < v.centre.size(); ++i) ++by_degree[degree(v, i)];
  EXPECT_EQ(by_degree[3], 4);
  EXPECT_EQ(by_degree[5], 56);
  EXPECT_EQ(by_degree[8], 196);
  // Neighbours are 7.5 mm apart along an axis or a diagonal, and symmetric.
  for (std::size_t i = 0; i < v.centre.size(); ++i) {
    for (int e = v.first[i]; e < v.first[i + 1]; ++e) {
      const std::size_t j = static_cast<std::size_t>(v.neighbours[static_cast<std::size_t>(e)]);
      const float d = (v.centre[i] - v.centre[j]).norm();
      EXPECT_TRUE(std::abs(d - 0.0075f) < 1e-5f || std::abs(d - 0.0075f * std::sqrt(2.0f)) < 1e-5f);
      const auto* begin = v.neighbours.data() + v.first[j];
      const auto* end = v.neighbours.data() + v.first[j + 1];
      EXPECT_NE(std::find(begin, end, static_cast<int>(i)), end);
    }
  }
}

TEST(LccpSupervoxels, VoxelsOfATiltedPlaneHaveItsNormalTowardTheSensor) {
  const Result r = run(plane(60, 0.002f, -0.06f, -0.06f, 0.9f, 0.5f));
  const Eigen::Vector3f expected = Eigen::Vector3f(0.5f, 0.0f, -1.0f).normalized();
  ASSERT_GT(r.voxels.centre.size(), 100u);
  for (std::size_t i = 0; i < r.voxels.centre.size(); ++i) {
    EXPECT_LT((r.voxels.normal[i] - expected).norm(), 1e-4) << "voxel " << i;
  }
  for (const Eigen::Vector3f& n : r.supervoxels.normal) EXPECT_LT((n - expected).norm(), 1e-4);
}

// The pairs of supervoxels owning neighbouring voxels, from the voxels.
std::set<std::pair<int, int>> touching_pairs(const Result& r) {
  std::set<std::pair<int, int>> pairs;
  const Voxels& v = r.voxels;
  for (std::size_t i = 0; i < v.centre.size(); ++i) {
    for (int e = v.first[i]; e < v.first[i + 1]; ++e) {
      const int a = r.supervoxels.of_voxel[i];
      const int b = r.supervoxels.of_voxel[static_cast<std::size_t>(v.neighbours[e])];
      if (a >= 0 && b >= 0 && a != b) pairs.emplace(std::min(a, b), std::max(a, b));
    }
  }
  return pairs;
}

TEST(LccpSupervoxels, SquareIsCoveredBySeedCellsAndAdjacencyIsExact) {
  const Result r = run(square_at_1m());
  const Supervoxels& s = r.supervoxels;
  // Voxel centres span 112.5 mm: 4 or 5 seed cells of 3 cm per axis, one seed each.
  EXPECT_GE(s.centre.size(), 16u);
  EXPECT_LE(s.centre.size(), 25u);
  std::vector<int> owned(s.centre.size(), 0);
  std::vector<Eigen::Vector3d> sum(s.centre.size(), Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < r.voxels.centre.size(); ++i) {
    ASSERT_GE(s.of_voxel[i], 0) << "voxel " << i << " has no supervoxel";
    ++owned[static_cast<std::size_t>(s.of_voxel[i])];
    sum[static_cast<std::size_t>(s.of_voxel[i])] += r.voxels.centre[i].cast<double>();
  }
  for (std::size_t a = 0; a < s.centre.size(); ++a) {
    ASSERT_GT(owned[a], 0);
    EXPECT_LT((s.centre[a].cast<double>() - sum[a] / owned[a]).norm(), 1e-6);
    EXPECT_LT((s.normal[a] - Eigen::Vector3f(0, 0, -1)).norm(), 1e-5);
  }
  const std::set<std::pair<int, int>> expected = touching_pairs(r);
  const std::set<std::pair<int, int>> listed(s.adjacent.begin(), s.adjacent.end());
  EXPECT_EQ(listed, expected);
  EXPECT_EQ(listed.size(), s.adjacent.size());  // no repeats
  EXPECT_GE(listed.size(), s.centre.size());    // a grid of patches touches all round
}

TEST(LccpSupervoxels, PlanesApartShareNoSupervoxelEdge) {
  std::vector<float> xyz = plane(40, 0.0015f, -0.08f, -0.03f, 1.0f, 0.0f);
  const std::vector<float> right = plane(40, 0.0015f, 0.03f, -0.03f, 1.0f, 0.0f);
  xyz.insert(xyz.end(), right.begin(), right.end());  // 5 cm gap along x
  const Result r = run(xyz);
  const std::size_t half = xyz.size() / 6;
  std::vector<int> side(r.supervoxels.centre.size(), -1);  // 0 left, 1 right, 2 both
  for (std::size_t k = 0; k < xyz.size() / 3; ++k) {
    const int sv = r.supervoxels.of_voxel[static_cast<std::size_t>(r.voxels.of_point[k])];
    ASSERT_GE(sv, 0);
    int& s = side[static_cast<std::size_t>(sv)];
    const int here = k < half ? 0 : 1;
    s = s < 0 || s == here ? here : 2;
  }
  for (int s : side) EXPECT_NE(s, 2);
  ASSERT_FALSE(r.supervoxels.adjacent.empty());
  for (const auto& [a, b] : r.supervoxels.adjacent) {
    EXPECT_EQ(side[static_cast<std::size_t>(a)], side[static_cast<std::size_t>(b)]);
  }
}

TEST(LccpSupervoxels, PointsBehindTheSensorOrNotFiniteGetNoVoxel) {
  std::vector<float> xyz = square_at_1m();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  xyz.insert(xyz.end(), {0.0f, 0.0f, 0.0f, 0.1f, 0.0f, -0.5f, nan, 0.0f, 1.0f});
  const Result r = run(xyz);
  const std::size_t n = xyz.size() / 3;
  for (std::size_t k = n - 3; k < n; ++k) EXPECT_EQ(r.voxels.of_point[k], -1);
  for (std::size_t k = 0; k < n - 3; ++k) EXPECT_GE(r.voxels.of_point[k], 0);
  EXPECT_EQ(r.voxels.centre.size(), 256u);
}

TEST(LccpSupervoxels, NoPointsNoSupervoxels) {
  const Result r = run({});
  EXPECT_TRUE(r.voxels.centre.empty());
  EXPECT_TRUE(r.supervoxels.centre.empty());
  EXPECT_TRUE(r.supervoxels.adjacent.empty());
}

}  // namespace
