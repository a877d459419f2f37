// supervoxels.h -- the lccp segmenter's supervoxels: voxels on a hashed uniform grid, grown
// from seeds into surface patches of similar normal (Papon et al., "Voxel Cloud Connectivity
// Segmentation", CVPR 2013), with the steps and the distance of PCL 1.13's SupervoxelClustering
// (single-camera transform, no refinement), on flat arrays and hash tables instead of octrees
// and a kd-tree. No PCL.
//
// 1. Voxels. A point (camera frame, m; the camera at the origin, z forward) goes to the voxel of
//    side `voxel` of (x / z, y / z, ln z): voxels of `voxel` m at 1 m, shrinking and growing
//    with depth as the sensor's point spacing does. The grid's origin is where PCL's adjacency
//    octree puts it (the points' bounds centred in a cube of 2^k voxels) and the voxels are in
//    the octree's leaf order (Morton order of their keys). A voxel holds the mean position and
//    colour of its points; its neighbours are the up to 26 voxels around it. Its normal is the
//    smallest eigenvector of the covariance of the centres of itself, its neighbours and each
//    neighbour's neighbours (counted once per path, as PCL does), turned toward the sensor; a
//    voxel without neighbours gets the direction to the sensor.
// 2. Seeds. The voxel centres are binned in cells of `seed` m, the origin where PCL's search
//    octree ends up when the centres are added in order (a cube of two cells around the first,
//    doubled away from each centre beyond it); per occupied cell, in Morton order, the voxel
//    whose centre is nearest the cell's centre is a seed, kept when more than
//    0.05 * pi * (seed / 2)^2 / voxel^2 voxel centres lie within seed / 2 of it. A voxel
//    nearest to two cells' centres seeds once.
// 3. Growth, int(1.8 * seed / voxel) - 1 rounds: each supervoxel in turn takes each neighbour
//    of its voxels whose distance to the supervoxel's centre is below the neighbour's current
//    distance (taking it from its owner); then each supervoxel's centre (mean position, colour,
//    normalised sum of normals) is recomputed and empty ones are dropped. The distance is
//    normal * (1 - |n_a . n_b|) + color * |rgb_a - rgb_b| / 255 + spatial * |p_a - p_b| / seed.
//    Before the first round a supervoxel's centre is the origin with a zero normal, as PCL's.
// 4. Supervoxels touch when voxels of the two are neighbours.
//
// Where PCL's can differ: a voxel seeding two cells (PCL keeps two supervoxels, the first with
// a voxel it no longer owns), an isolated voxel's normal (PCL: NaN), the order of float sums.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace primgrasp::lccp {

struct SupervoxelParams {
  float voxel = 0.0075f;                              // voxel side at 1 m, m (> 0)
  float seed = 0.03f;                                 // seed spacing, m (> voxel)
  float normal = 4.0f, spatial = 1.0f, color = 0.0f;  // weights of the distance (>= 0)
};

struct Voxels {
  std::vector<Eigen::Vector3f> centre, normal, rgb;  // per voxel: mean position, m; unit normal;
                                                     // mean colour 0-255
  std::vector<int> first, neighbours;                // CSR: neighbours of v at first[v]..first[v+1]
  std::vector<int> of_point;                         // per input point: its voxel, or -1
};

struct Supervoxels {
  std::vector<Eigen::Vector3f> centre, normal, rgb;  // per supervoxel
  std::vector<std::pair<int, int>> adjacent;         // touching pairs (a < b), sorted
  std::vector<int> of_voxel;                         // per voxel: its supervoxel, or -1
};

// `xyz`: n points, 3 floats each; `rgb`: n packed 0xRRGGBB colours, or null (grey). Points that
// are not finite or have z <= 0 get no voxel. Reuses `voxels` and `out`'s storage.
void compute_supervoxels(const float* xyz, const std::uint32_t* rgb, std::size_t n,
                         const SupervoxelParams& params, Voxels& voxels, Supervoxels& out);

}  // namespace primgrasp::lccp
