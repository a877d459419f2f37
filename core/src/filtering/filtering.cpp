#include "filtering/filtering.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "primgrasp/point_grid.h"

namespace primgrasp::internal {
namespace {


// pcl::RadiusOutlierRemoval's rule on a dense cloud: a point is kept when its min_neighbors + 1
// nearest points (itself included) all lie within radius.
void remove_outliers(const std::vector<float>& xyz, std::size_t n,
                     const OutlierRemovalOptions& o, PointGrid& grid, std::vector<int>& kept) {
  kept.clear();
  grid.build(xyz.data(), n, 3, o.radius);
  const int needed = o.min_neighbors + 1;
  for (std::size_t i = 0; i < n; ++i) {
    int count = 0;
    grid.for_each_within(grid.point(i), o.radius, [&](int, float) { return ++count < needed; },
                         /*own_cell_first=*/true);
    if (count >= needed) kept.push_back(static_cast<int>(i));
  }
}

using CoeffVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 21, 1>;  // order <= 5

// The local surface of Moving Least Squares around one query point, as
// pcl::MLSResult::computeMLSSurface builds it (Sec. III): a plane through the neighbours'
// centroid with the normal of their covariance's smallest eigenvalue; the query point projected
// on it is the origin of a (u, v, height) frame; a polynomial of total degree `order` fitted to
// the neighbours' heights with Gaussian weights exp(-d^2 / radius^2).
struct LocalSurface {
  Eigen::Vector3d origin, normal, u_axis, v_axis;
  CoeffVector c;       // basis 1, v, v^2, .., u, u v, .., u^order; empty: plane only
};

// False when there are fewer than 3 neighbours (PCL drops such points).
bool fit_local_surface(const Eigen::Vector3d& query, const std::vector<int>& nn,
                       const PointGrid& support, double radius, int order, LocalSurface& s) {
  const std::size_t k = nn.size();
  if (k < 3) return false;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int j : nn) centroid += support.point(static_cast<std::size_t>(j)).cast<double>();
  centroid /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int j : nn) {
    const Eigen::Vector3d d = support.point(static_cast<std::size_t>(j)).cast<double>() - centroid;
    cov.noalias() += d * d.transpose();
  }
  s.c.resize(0);
  const double scale = cov.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || !std::isfinite(scale)) {  // all neighbours coincide
    s.origin = query;
    s.normal = Eigen::Vector3d::UnitZ();
    s.v_axis = s.normal.unitOrthogonal();
    s.u_axis = s.normal.cross(s.v_axis);
    return true;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(cov / scale);
  s.normal = es.eigenvectors().col(0);
  s.origin = query - (query - centroid).dot(s.normal) * s.normal;
  s.v_axis = s.normal.unitOrthogonal();
  s.u_axis = s.normal.cross(s.v_axis);
  const int nr_coeff = (order + 1) * (order + 2) / 2;
  if (order <= 1 || static_cast<int>(k) < nr_coeff) return true;

  const double inv_r2 = 1.0 / (radius * radius);
  if (order == 2) {  // the default: fixed-size 6x6 normal equations
    Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
    for (int j : nn) {
      const Eigen::Vector3d d =
          support.point(static_cast<std::size_t>(j)).cast<double>() - s.origin;
      const double w = std::exp(-d.squaredNorm() * inv_r2);
      const double u = d.dot(s.u_axis), v = d.dot(s.v_axis), f = d.dot(s.normal);
      Eigen::Matrix<double, 6, 1> basis;
      basis << 1.0, v, v * v, u, u * v, u * u;
      const Eigen::Matrix<double, 6, 1> weighted = w * basis;
      normal_matrix.noalias() += weighted * basis.transpose();  // fixed size: inlined
      rhs.noalias() += f * weighted;
    }
    s.c = normal_matrix.llt().solve(rhs);
    if (!std::isfinite(s.c[0])) s.c.resize(0);  // PCL: the plane projection
    return true;
  }
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 21, 21>;
  Matrix normal_matrix = Matrix::Zero(nr_coeff, nr_coeff);
  CoeffVector rhs = CoeffVector::Zero(nr_coeff);
  CoeffVector basis(nr_coeff);
  for (int j : nn) {
    const Eigen::Vector3d d = support.point(static_cast<std::size_t>(j)).cast<double>() - s.origin;
    const double w = std::exp(-d.squaredNorm() * inv_r2);
    const double u = d.dot(s.u_axis), v = d.dot(s.v_axis), f = d.dot(s.normal);
    int b = 0;
    double u_pow = 1.0;
    for (int ui = 0; ui <= order; ++ui) {
      double v_pow = 1.0;
      for (int vi = 0; vi <= order - ui; ++vi) {
        basis[b++] = u_pow * v_pow;
        v_pow *= v;
      }
      u_pow *= u;
    }
    normal_matrix.selfadjointView<Eigen::Lower>().rankUpdate(basis, w);
    rhs.noalias() += (w * f) * basis;
  }
  s.c = normal_matrix.selfadjointView<Eigen::Lower>().llt().solve(rhs);
  if (!std::isfinite(s.c[0])) s.c.resize(0);  // PCL: the plane projection
  return true;
}

// Moves q along the local normal onto the surface at q's (u, v) and takes the surface normal
// there (pcl::MLSResult::projectPointSimpleToPolynomialSurface); for the query point itself
// (u = v = 0) this is PCL's projectQueryPoint(SIMPLE).
void project_on_surface(const LocalSurface& s, int order, const Eigen::Vector3d& q,
                        Eigen::Vector3d& point, Eigen::Vector3d& normal) {
  const Eigen::Vector3d d = q - s.origin;
  const double u = d.dot(s.u_axis), v = d.dot(s.v_axis);
  double z = 0.0, z_u = 0.0, z_v = 0.0;
  if (s.c.size() > 0) {
    double up[6], vp[6];  // powers of u and v, order <= 5
    up[0] = vp[0] = 1.0;
    for (int e = 1; e <= order; ++e) {
      up[e] = up[e - 1] * u;
      vp[e] = vp[e - 1] * v;
    }
    int j = 0;
    for (int ui = 0; ui <= order; ++ui) {
      for (int vi = 0; vi <= order - ui; ++vi) {
        const double cj = s.c[j++];
        z += cj * up[ui] * vp[vi];
        if (ui >= 1) z_u += cj * ui * up[ui - 1] * vp[vi];
        if (vi >= 1) z_v += cj * vi * up[ui] * vp[vi - 1];
      }
    }
  }
  point = s.origin + u * s.u_axis + v * s.v_axis + z * s.normal;
  normal = s.normal - z_u * s.u_axis - z_v * s.v_axis;
}

struct FilterScratch {
  std::vector<float> xyz;       // the cluster's points as floats (PCL's PointXYZ precision)
  std::vector<float> kept_xyz;  // the points left after outlier removal
  std::vector<int> kept;        // their positions in `points`
  std::vector<float> support_xyz;  // one point per voxel when smoothing.support_spacing > 0
  std::vector<int> neighbours;
  PointGrid grid;    // over the MLS support points
  PointGrid voxels;  // the kept points by support voxel
  std::vector<LocalSurface> surfaces;
  std::vector<char> surface_ok;
};

}  // namespace

FilteredCluster filter_cluster(const std::vector<Eigen::Vector3d>& points,
                               const std::vector<int>& indices,
                               const OutlierRemovalOptions& outliers,
                               const SmoothingOptions& smoothing,
                               const Eigen::Vector3d& viewpoint) {
  FilteredCluster out;
  thread_local FilterScratch scratch;
  FilterScratch& s = scratch;  // one TLS lookup, not one per access
  const std::size_t n = points.size();
  s.xyz.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) s.xyz[3 * i + k] = static_cast<float>(points[i][k]);
  }
  // `kept`: positions in `points` that survive outlier removal.
  if (outliers.enabled && n > 0) {
    remove_outliers(s.xyz, n, outliers, s.grid, s.kept);
  } else {
    s.kept.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.kept[i] = static_cast<int>(i);
  }
  if (s.kept.empty()) return out;

  if (!smoothing.enabled) {
    out.points.reserve(s.kept.size());
    out.indices.reserve(s.kept.size());
    for (int k : s.kept) {
      out.points.push_back(points[static_cast<std::size_t>(k)]);
      out.indices.push_back(indices[static_cast<std::size_t>(k)]);
    }
    return out;
  }

  // MLS over the kept points only (the removed outliers are not neighbours either).
  const std::size_t m = s.kept.size();
  s.kept_xyz.resize(3 * m);
  for (std::size_t i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) s.kept_xyz[3 * i + k] = s.xyz[3 * s.kept[i] + k];
  }
  // Support: the kept points themselves, or with support_spacing > 0 one point per voxel of that
  // side (the centroid of the voxel's points). One local surface is fitted per support point
  // (its neighbours among the support points), and every kept point is projected on the surface
  // of its own voxel (docs/segmentation.md). Without spacing each point has its own surface and
  // the result is PCL's MovingLeastSquares (SIMPLE projection, no upsampling).
  const bool reduced = smoothing.support_spacing > 0.0;
  const int order = smoothing.polynomial_order;
  const std::vector<float>* support_xyz = &s.kept_xyz;
  if (reduced) {
    s.voxels.build(s.kept_xyz.data(), m, 3, smoothing.support_spacing);
    const std::size_t cells = s.voxels.num_cells();
    s.support_xyz.assign(3 * cells, 0.0f);
    for (std::uint32_t c = 0; c < cells; ++c) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const int* it = s.voxels.cell_begin(c); it != s.voxels.cell_end(c); ++it) {
        sum += s.voxels.point(static_cast<std::size_t>(*it)).cast<double>();
      }
      sum /= static_cast<double>(s.voxels.cell_end(c) - s.voxels.cell_begin(c));
      for (int k = 0; k < 3; ++k) s.support_xyz[3 * c + k] = static_cast<float>(sum[k]);
    }
    support_xyz = &s.support_xyz;
  }
  const std::size_t num_support = support_xyz->size() / 3;
  s.grid.build(support_xyz->data(), num_support, 3, smoothing.search_radius);
  s.surfaces.resize(num_support);
  s.surface_ok.assign(num_support, 0);
  for (std::size_t i = 0; i < num_support; ++i) {
    const Eigen::Vector3f q = s.grid.point(i);
    s.neighbours.clear();
    s.grid.for_each_within(q, smoothing.search_radius, [&](int j, float) {
      s.neighbours.push_back(j);
      return true;
    });
    s.surface_ok[i] = fit_local_surface(q.cast<double>(), s.neighbours, s.grid,
                                        smoothing.search_radius, order, s.surfaces[i]);
  }
  out.points.reserve(m);
  out.normals.reserve(m);
  out.indices.reserve(m);
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t surface = reduced ? s.voxels.cell_of(i) : i;
    if (!s.surface_ok[surface]) continue;
    const Eigen::Vector3d q(s.kept_xyz[3 * i], s.kept_xyz[3 * i + 1], s.kept_xyz[3 * i + 2]);
    Eigen::Vector3d p, nrm;
    project_on_surface(s.surfaces[surface], order, q, p, nrm);
    // PCL stores the result as floats; keep that rounding.
    p = p.cast<float>().cast<double>();
    nrm = nrm.cast<float>().cast<double>();
    if (!p.allFinite() || !nrm.allFinite() || nrm.norm() < 1e-6) continue;
    nrm.normalize();
    if (nrm.dot(viewpoint - p) < 0.0) nrm = -nrm;
    out.points.push_back(p);
    out.normals.push_back(nrm);
    out.indices.push_back(indices[static_cast<std::size_t>(s.kept[i])]);
  }
  return out;
}

}  // namespace primgrasp::internal
