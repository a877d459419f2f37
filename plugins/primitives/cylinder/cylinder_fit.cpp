// Cylinder fit (Sec. IV-B): RANSAC hypothesis, Levenberg-Marquardt refinement, c_c and c_h
// (Fig. 5), upright/lateral, protrusions.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "common/levenberg_marquardt.h"
#include "common/param_writer.h"
#include "common/point_budget.h"
#include "common/ransac.h"
#include "common/status_writer.h"
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/sac_model_cylinder.h>

#include "cylinder.h"
#include "primgrasp/point_grid.h"
#include "primgrasp/thread_scratch.h"
#include "cylinder_residuals.h"
#include "knn_normals.h"
#include "protrusion.h"

namespace primgrasp {
namespace {

using Model = pcl::SampleConsensusModelCylinder<pcl::PointXYZ, pcl::Normal>;

constexpr int kMinPoints = 20;  // below this neither normals nor a 7-parameter fit are meaningful

// Buffers of one fit, kept per thread across fits and frames (fit is const and may run on
// several threads at once): a reused buffer allocates only when a cluster outgrows it.
struct FitScratch {
  std::vector<float> xyz;  // build_cells' points as floats
  PointGrid grid;          // build_cells' grid
  std::vector<int> budget, sample_points, inliers, all, in, wall, rest, wall_axis, cap, use_cap;
  std::vector<char> is_inlier;
  pcl::Indices usable;
  // The clouds the PCL model reads; it holds them by shared pointer only during the fit.
  std::shared_ptr<pcl::PointCloud<pcl::PointXYZ>> cloud =
      std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::shared_ptr<pcl::PointCloud<pcl::Normal>> normals =
      std::make_shared<pcl::PointCloud<pcl::Normal>>();
  std::vector<Eigen::Vector2d> flat, use;  // circle_about_axis
  std::vector<double> res, sorted;         // residuals, their sorted copy
  cylinder_detail::Protrusion protrusion;
  cylinder_detail::KnnScratch knn;  // estimate_normals, for a cluster without normals
  std::vector<Eigen::Vector3f> estimated;
  // circle_about_axis' least squares: up to kInlineRows rows in storage of that capacity (no
  // heap, whatever the row count of the round), more in heap matrices.
  static constexpr int kInlineRows = 2048;
  using InlineMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::ColMajor, kInlineRows, 3>;
  using InlineVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kInlineRows, 1>;
  InlineMatrix inline_lhs;
  InlineVector inline_rhs;
  Eigen::ColPivHouseholderQR<InlineMatrix> inline_qr;
  Eigen::MatrixXd lhs;
  Eigen::VectorXd rhs;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
};
FitScratch& fit_scratch() {
  return thread_scratch<FitScratch>();
}

// PCL's cylinder model, seeded and kept per thread (plugin_support::SeededModel), with two more
// changes that leave every RANSAC decision as it was:
// - countWithinDistance, where RANSAC spends its time, counts the same points with the same
//   arithmetic, but visits the points cell by cell (cubes of side `cell`, built once): a cell
//   whose every point is farther from the cylinder's shell than the distance test allows is
//   skipped whole, and within a cell the division, square roots, normalisations and arc
//   cosine are skipped for a point that cannot pass (below). fast_count_matches_pcl() checks
//   the counts.
// - With bound_by_best, a count that can no longer beat the best so far stops early (RANSAC only
//   asks whether it does); bounded_count_keeps_ransac_decisions() checks that.
// and one that changes them: with set_sample_checks, a sample that cannot be one cylinder is
// scored as no inlier without being counted (computeModelCoefficients, plausible_sample).
class SeededCylinderModel : public plugin_support::SeededModel<Model> {
 public:
  using plugin_support::SeededModel<Model>::SeededModel;

  // The points at `indices` of the cloud given at construction (its contents may have changed),
  // sampled from `seed`, in cells of side `cell`: the state of a model constructed anew on them.
  // The model is kept per thread and restarted for each fit (CylinderRansac below).
  void restart(const pcl::IndicesPtr& indices, std::uint64_t seed, double cell) {
    plugin_support::SeededModel<Model>::restart(indices, seed);
    build_cells(cell);
  }

  // Sample checks (CylinderOptions::min_normal_angle_deg, max_radius_mismatch; 0 turns each
  // off). Kept with the model, set for each fit.
  void set_sample_checks(double min_normal_angle_deg, double max_radius_mismatch) {
    max_normal_cos_ =
        min_normal_angle_deg > 0.0 ? std::cos(min_normal_angle_deg * M_PI / 180.0) : INFINITY;
    max_radius_mismatch_ = max_radius_mismatch > 0.0 ? max_radius_mismatch : INFINITY;
  }

  // PCL's hypothesis from two points and their normals: the axis along the common perpendicular
  // of the two normal lines (n1 x n2), through the foot of the first; the radius is the first
  // point's distance to it. A sample that fails the checks (plausible_sample) comes back as a
  // model of radius -1, which countWithinDistance scores as no inlier without visiting a point:
  // RANSAC counts the draw toward its stopping rule and max_iterations, as it counts any sample
  // that is not all inliers.
  bool computeModelCoefficients(const pcl::Indices& samples,
                                Eigen::VectorXf& coeff) const override {
    if (!Model::computeModelCoefficients(samples, coeff)) return false;
    if (!plausible_sample(samples, coeff)) coeff[6] = -1.0f;
    return true;
  }

  std::size_t countWithinDistance(const Eigen::VectorXf& coeff,
                                  const double threshold) const override {
    if (!(coeff[6] > 0.0f) || !isModelValid(coeff)) return 0;
    const Eigen::Vector4f line_pt(coeff[0], coeff[1], coeff[2], 0.0f);
    const Eigen::Vector4f line_dir(coeff[3], coeff[4], coeff[5], 0.0f);
    const float ptdotdir = line_pt.dot(line_dir);
    const float dirdotdir = 1.0f / line_dir.dot(line_dir);
    const double w = normal_distance_weight_;
    // The distance test alone: |d - r| <= band, d the point's distance to the axis. A cell
    // whose centre is at distance d_c passes only if [d_c - rho, d_c + rho] (rho: its farthest
    // point from the centre; triangle inequality) meets [r - band, r + band]; 10 um of slack
    // cover the float rounding of PCL's distance (coordinates ~1 m, float epsilon 1.2e-7).
    const double band = w < 1.0 ? threshold / (1.0 - w) : INFINITY;
    const Eigen::Vector3d axis_pt = line_pt.head<3>().cast<double>();
    const Eigen::Vector3d axis_dir = line_dir.head<3>().cast<double>().normalized();
    // Within a cell, the same test on the squared cross product times |dir|^2 (before PCL's
    // division and square root), widened by a relative 1e-5 for their rounding.
    const float dir_sq = line_dir.squaredNorm();
    const double lo = coeff[6] - band, hi = coeff[6] + band;
    const double sq_lo = lo > 0.0 ? lo * lo * dir_sq * (1.0 - 1e-5) : -1.0;
    const double sq_hi = std::isfinite(hi) ? hi * hi * dir_sq * (1.0 + 1e-5) : INFINITY;
    // A point passes only if w * angle < threshold, i.e. angle < threshold / w; its angle is
    // acos(|cos|), so a |cos| below cos(threshold / w), less a relative 1e-6 for the rounding
    // of acos, fails without computing it. (w = 0: every angle passes.)
    const double angle_max = w > 0.0 ? threshold / w : INFINITY;
    const double cos_floor = angle_max < M_PI / 2 ? std::cos(angle_max) * (1.0 - 1e-6) : -1.0;
    const double cos_floor_sq = cos_floor > 0.0 ? cos_floor * cos_floor * (1.0 - 1e-4) : -1.0;
    std::size_t count = 0;
    const std::size_t total = by_cell_.size();
    for (const Cell& cell : cells_) {
      // Stop once even every point left could not lift the count above the best so far.
      if (bound_ && count + (total - static_cast<std::size_t>(cell.begin)) <= best_) return count;
      const Eigen::Vector3d v = cell.center - axis_pt;
      const double d_c = (v - v.dot(axis_dir) * axis_dir).norm();
      if (d_c + cell.radius + 1e-5 < lo || d_c - cell.radius - 1e-5 > hi) continue;
      for (int k = cell.begin; k < cell.end; ++k) {
        const auto index = by_cell_[static_cast<std::size_t>(k)];
        const pcl::PointXYZ& p = (*input_)[index];
        const Eigen::Vector4f pt(p.x, p.y, p.z, 0.0f);
        const float cross_sq = line_dir.cross3(line_pt - pt).squaredNorm();
        if (cross_sq < sq_lo || cross_sq > sq_hi) continue;
        // pcl::sqrPointToLineDistance is this cross product's squared norm over |dir|^2.
        const double sq_dist = cross_sq / dir_sq;
        const double weighted_euclid = (1.0 - w) * std::abs(std::sqrt(sq_dist) - coeff[6]);
        if (weighted_euclid > threshold) continue;
        const float t = (pt.dot(line_dir) - ptdotdir) * dirdotdir;
        Eigen::Vector4f dir = pt - (line_pt + t * line_dir);
        const pcl::Normal& m = (*normals_)[index];
        const Eigen::Vector4f n(m.normal[0], m.normal[1], m.normal[2], 0.0f);
        // The same cosine bound before PCL's three normalisations, on squares:
        // (n . dir)^2 < cos_floor^2 |n|^2 |dir|^2, less a relative 1e-4 for the float rounding.
        const float nd = n.dot(dir);
        if (static_cast<double>(nd) * nd <
            cos_floor_sq * static_cast<double>(n.squaredNorm()) * dir.squaredNorm()) {
          continue;
        }
        dir.normalize();
        // pcl::getAngle3D's cosine, then its clamp and arc cosine only where needed.
        double c = n.normalized().dot(dir.normalized());
        if (std::abs(c) < cos_floor) continue;
        c = std::clamp(c, -1.0, 1.0);
        double angle = std::abs(std::acos(c));
        angle = std::min(angle, M_PI - angle);
        if (std::abs(w * angle + weighted_euclid) < threshold) ++count;
      }
    }
    if (bound_) best_ = std::max(best_, count);
    return count;
  }

  // RANSAC (plugin_support::Ransac, as pcl::RandomSampleConsensus) uses a count only to ask
  // whether it beats the best so far. With the bound on, a count that cannot is left unfinished:
  // the value returned is then at most the best count returned before it (the exact one is too),
  // and any count above that is exact, so every decision of RANSAC stays the same. Off by default;
  // one model serves one sequential RANSAC run (the best so far is the model's state).
  void bound_by_best(bool on) {
    bound_ = on;
    best_ = 0;
  }

  std::size_t pcl_count(const Eigen::VectorXf& coeff, double threshold) const {
    return Model::countWithinDistance(coeff, threshold);
  }

 private:
  // Whether the sample's hypothesis `coeff` can be a cylinder through both points:
  // - the normals are not within the minimum angle of each other (parallel or opposite): their
  //   cross product, the axis, is then mostly noise; two normals of one plane patch are such a
  //   pair, and the cylinder they give lies in the plane;
  // - the second point lies at the radius from the axis, within the allowed fraction (its
  //   normal line meets the axis by construction, at any distance).
  bool plausible_sample(const pcl::Indices& samples, const Eigen::VectorXf& coeff) const {
    const Eigen::Vector3f n1 = (*normals_)[samples[0]].getNormalVector3fMap();
    const Eigen::Vector3f n2 = (*normals_)[samples[1]].getNormalVector3fMap();
    if (std::abs(n1.dot(n2)) > max_normal_cos_ * n1.norm() * n2.norm()) return false;
    if (!std::isfinite(max_radius_mismatch_)) return true;
    const Eigen::Vector3f point = coeff.head<3>(), dir = coeff.segment<3>(3);
    const Eigen::Vector3f p2 = (*input_)[samples[1]].getVector3fMap();
    const float r2 = (p2 - point).cross(dir).norm() / dir.norm();
    return std::abs(r2 - coeff[6]) <= max_radius_mismatch_ * coeff[6];
  }

  double max_normal_cos_ = INFINITY;       // |n1 . n2| above this: near-parallel normals
  double max_radius_mismatch_ = INFINITY;  // |r2 - r| above this times r: not one cylinder
  bool bound_ = false;
  mutable std::size_t best_ = 0;  // the highest count returned since bound_by_best(true)

  struct Cell {
    Eigen::Vector3d center;  // of its points' bounding box
    double radius;           // farthest point from the centre
    int begin, end;          // into by_cell_
  };

  // The model's points bucketed by cube of side `cell` (PointGrid), in cell order.
  void build_cells(double cell) {
    const pcl::Indices& indices = *indices_;
    FitScratch& s = fit_scratch();
    std::vector<float>& xyz = s.xyz;
    xyz.resize(3 * indices.size());
    for (std::size_t k = 0; k < indices.size(); ++k) {
      Eigen::Map<Eigen::Vector3f>(xyz.data() + 3 * k) = (*input_)[indices[k]].getVector3fMap();
    }
    PointGrid& grid = s.grid;
    grid.build(xyz.data(), indices.size(), 3, cell);
    by_cell_.clear();
    by_cell_.reserve(indices.size());
    cells_.clear();
    cells_.reserve(grid.num_cells());
    for (std::uint32_t c = 0; c < grid.num_cells(); ++c) {
      Cell out{Eigen::Vector3d::Zero(), 0.0, static_cast<int>(by_cell_.size()), 0};
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
      for (const int* k = grid.cell_begin(c); k != grid.cell_end(c); ++k) {
        by_cell_.push_back(indices[static_cast<std::size_t>(*k)]);
        const Eigen::Vector3d p = grid.point(static_cast<std::size_t>(*k)).cast<double>();
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      out.end = static_cast<int>(by_cell_.size());
      out.center = 0.5 * (lo + hi);
      for (int k = out.begin; k < out.end; ++k) {
        const Eigen::Vector3d p =
            (*input_)[by_cell_[static_cast<std::size_t>(k)]].getVector3fMap().cast<double>();
        out.radius = std::max(out.radius, (p - out.center).norm());
      }
      cells_.push_back(out);
    }
  }

  std::vector<Cell> cells_;
  pcl::Indices by_cell_;
};

// The RANSAC of one fit, kept per thread with FitScratch (the model reads its clouds).
struct CylinderRansac {
  pcl::IndicesPtr sample = std::make_shared<pcl::Indices>();  // the model's indices
  SeededCylinderModel model{fit_scratch().cloud};
  plugin_support::Ransac<pcl::PointXYZ> ransac;
};

struct Cyl {
  Eigen::Vector3d point;
  Eigen::Vector3d axis;
  double radius;
  bool finite() const { return point.allFinite() && axis.allFinite() && std::isfinite(radius); }
};

double surface_distance(const Cyl& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - c.point;
  return (d - d.dot(c.axis) * c.axis).norm() - c.radius;
}

// Levenberg-Marquardt over the axis line (cylinder_residuals.h's chart around c) and the
// radius, bounded (not clamped afterwards): the solve with the radius free; if its radius leaves
// [radius_min, radius_max], the solve with the radius fixed at the nearer bound, from c (the
// minimum on that bound; plugin_support::levenberg_marquardt_bounded_last). Every inlier's
// residual is Huber-robustified.
bool refine(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& inliers,
            const CylinderOptions& o, Cyl& c) {
  const cylinder_detail::CylinderChart chart(c.point, c.axis);
  const int rows = plugin_support::padded_rows(inliers.size(), o.max_points);
  const double huber = o.distance_threshold;
  Eigen::Matrix<double, 5, 1> x;
  x << 0.0, 0.0, 0.0, 0.0, std::clamp(c.radius, o.radius_min, o.radius_max);
  const bool solved = plugin_support::levenberg_marquardt_bounded_last(
      cylinder_detail::CylinderResiduals<true>(chart, pts, inliers, huber, rows), x, o.radius_min,
      o.radius_max, [&](double radius) {
        return cylinder_detail::CylinderResiduals<false>(chart, pts, inliers, huber, rows, radius);
      });
  if (!solved) return false;
  Cyl out{chart.point(x.data()), chart.direction(x.data()).normalized(), x[4]};
  if (!out.finite()) return false;
  c = out;
  return true;
}

// Final inliers: within `threshold` of the surface and, where the point has a normal, with the
// normal within kMaxNormalAngleDeg of the radial direction. The normal test keeps the rim of a
// cap (its normals bend toward the axis) out of c_c and c_h (Fig. 5).
constexpr double kMaxNormalAngleDeg = 30.0;

// Among `candidates` (indices into pts), ascending, into `inliers` (not one of `candidates`).
void collect_inliers(const std::vector<Eigen::Vector3d>& pts,
                     const pcl::PointCloud<pcl::Normal>& normals, const Cyl& c, double threshold,
                     const std::vector<int>& candidates, std::vector<int>& inliers) {
  const double min_cos = std::cos(kMaxNormalAngleDeg * M_PI / 180.0);
  inliers.clear();
  for (const int i : candidates) {
    if (std::abs(surface_distance(c, pts[i])) > threshold) continue;
    const Eigen::Vector3d n = normals[i].getNormalVector3fMap().cast<double>();
    if (n.allFinite()) {
      const Eigen::Vector3d d = pts[i] - c.point;
      const Eigen::Vector3d radial = d - d.dot(c.axis) * c.axis;
      if (std::abs(n.normalized().dot(radial.normalized())) < min_cos) continue;
    }
    inliers.push_back(static_cast<int>(i));
  }
}

// How many of `candidates` (ascending) lie on the closed cylinder: `wall`, their wall inliers
// (collect_inliers over the same candidates), plus the points on a cap (within `threshold` of
// the plane through either end of the wall inliers, inside the radius). A short tin or bowl
// seen from above shows more lid than wall.
std::size_t on_solid_count(const std::vector<Eigen::Vector3d>& pts, const Cyl& c, double threshold,
                           const std::vector<int>& candidates, const std::vector<int>& wall) {
  double t_lo = INFINITY, t_hi = -INFINITY;
  for (int i : wall) {
    const double t = (pts[i] - c.point).dot(c.axis);
    t_lo = std::min(t_lo, t);
    t_hi = std::max(t_hi, t);
  }
  std::vector<int>& rest = fit_scratch().rest;
  rest.clear();
  std::set_difference(candidates.begin(), candidates.end(), wall.begin(), wall.end(),
                      std::back_inserter(rest));
  std::size_t on_solid = wall.size();
  for (int i : rest) {
    const double t = (pts[i] - c.point).dot(c.axis);
    if ((std::abs(t - t_hi) <= threshold || std::abs(t - t_lo) <= threshold) &&
        surface_distance(c, pts[i]) <= threshold) {
      ++on_solid;
    }
  }
  return on_solid;
}

// The trimming rule of the circle and cap-plane fits below: into `kept`, the entries of `all`
// whose residual is at most max(floor, 2.5 x the median residual).
template <typename T>
void trim_by_residual(const std::vector<T>& all, const std::vector<double>& residuals, double floor,
                      std::vector<T>& kept) {
  std::vector<double>& sorted = fit_scratch().sorted;
  sorted.assign(residuals.begin(), residuals.end());
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double keep = std::max(floor, 2.5 * sorted[sorted.size() / 2]);
  kept.clear();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (residuals[i] <= keep) kept.push_back(all[i]);
  }
}

// 2 c.q + (r^2 - |c|^2) = |q|^2 for every point q of `use`, in the least-squares sense, in the
// matrices given (storage of fixed capacity or on the heap): x = (c, r^2 - |c|^2).
template <typename Matrix, typename Vector, typename QR>
Eigen::Vector3d solve_circle(const std::vector<Eigen::Vector2d>& use, Matrix& M, Vector& b,
                             QR& qr) {
  const Eigen::Index rows = static_cast<Eigen::Index>(use.size());
  M.resize(rows, 3);
  b.resize(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const Eigen::Vector2d& q = use[static_cast<std::size_t>(i)];
    M.row(i) << 2 * q.x(), 2 * q.y(), 1.0;
    b(i) = q.squaredNorm();
  }
  return qr.compute(M).solve(b);
}

// Least-squares circle of the points projected on the plane normal to `axis` (algebraic fit,
// refitted 5 times on the points within max(threshold / 2, 2.5 x the median residual)): the
// cylinder about `axis` through every wall point, not the part RANSAC settled on. False when fewer
// than 10 points or the radius is outside the limits.
bool circle_about_axis(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& wall,
                       const Eigen::Vector3d& axis, const CylinderOptions& o, Cyl& out) {
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  FitScratch& s = fit_scratch();
  std::vector<Eigen::Vector2d>& flat = s.flat;
  flat.clear();
  for (int i : wall) flat.emplace_back(pts[i].dot(u), pts[i].dot(v));
  std::vector<Eigen::Vector2d>& use = s.use;
  use.assign(flat.begin(), flat.end());
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
  for (int round = 0; round < 6; ++round) {
    if (use.size() < 10) return false;
    const Eigen::Vector3d x = use.size() <= static_cast<std::size_t>(FitScratch::kInlineRows)
                                  ? solve_circle(use, s.inline_lhs, s.inline_rhs, s.inline_qr)
                                  : solve_circle(use, s.lhs, s.rhs, s.qr);
    centre = x.head<2>();
    radius = std::sqrt(std::max(0.0, x(2) + centre.squaredNorm()));
    std::vector<double>& res = s.res;
    res.clear();
    for (const Eigen::Vector2d& q : flat) res.push_back(std::abs((q - centre).norm() - radius));
    trim_by_residual(flat, res, 0.5 * o.distance_threshold, use);
  }
  if (!(std::isfinite(radius) && radius >= o.radius_min && radius <= o.radius_max)) return false;
  double along = 0.0;
  for (int i : wall) along += pts[i].dot(axis);
  along /= static_cast<double>(wall.size());
  out = Cyl{centre.x() * u + centre.y() * v + along * axis, axis, radius};
  return out.finite();
}

// Two more hypotheses beside the RANSAC + LM one (docs/primitives-cylinder.md, Fit step 5b), the
// one with the most points on the closed solid (on_solid_count over `sample`) kept in `c`:
// - the circle about the same axis through every wall point (normal within 60 deg of the radial
//   plane), refined by LM: RANSAC can settle on the front wall alone and leave the far wall of an
//   open cup, seen through the opening, inside the solid;
// - the axis of a visible cap (the normal of the trimmed least-squares plane of the points whose
//   normal is within 20 deg of the axis, when they are at least 10% of the sample) with its
//   circle: a short wall seen over part of its arc fixes the axis less well than a lid.
class Hypotheses {
 public:
  Hypotheses(const std::vector<Eigen::Vector3d>& pts, const pcl::PointCloud<pcl::Normal>& normals,
             const CylinderOptions& o, const std::vector<int>& sample, Cyl& c)
      : pts_(pts), normals_(normals), o_(o), sample_(sample), s_(fit_scratch()), c_(c), start_(c) {
    best_ = on_solid(c);
  }

  void run() {
    try_whole_wall();
    try_cap_axis();
  }

 private:
  // The circle about the RANSAC + LM axis through the whole wall, refined by LM twice.
  void try_whole_wall() {
    Cyl h;
    if (!circle_about_axis(pts_, wall_points(start_.axis), start_.axis, o_, h)) return;
    for (int round = 0; round < 2; ++round) {
      collect_inliers(pts_, normals_, h, o_.distance_threshold, sample_, s_.in);
      if (s_.in.size() < 7 || !refine(pts_, s_.in, o_, h)) break;
    }
    consider(h);
  }

  // The cap's axis with the circle about it (no LM: the LM on the wall alone would turn the axis
  // back).
  void try_cap_axis() {
    Eigen::Vector3d axis;
    if (!cap_normal(axis)) return;
    Cyl h;
    if (circle_about_axis(pts_, wall_points(axis), axis.normalized(), o_, h)) consider(h);
  }

  // The normal of the cap's least-squares plane, refitted 5 times on the cap points within
  // max(threshold / 2, 2.5 x the median distance) of it (the lid, not other up-facing points),
  // turned toward the starting axis. False when the cap is too small or the normal not finite.
  bool cap_normal(Eigen::Vector3d& axis) {
    std::vector<int>& cap = s_.cap;
    cap.clear();
    for (int i : sample_) {
      const Eigen::Vector3d n = normals_[i].getNormalVector3fMap().cast<double>();
      if (n.allFinite() && std::abs(n.normalized().dot(start_.axis)) > std::cos(M_PI / 9)) {
        cap.push_back(i);
      }
    }
    if (cap.size() < 10 || cap.size() * 10 < sample_.size()) return false;
    axis = start_.axis;
    std::vector<int>& use = s_.use_cap;
    use.assign(cap.begin(), cap.end());
    for (int round = 0; round < 6 && use.size() >= 10; ++round) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (int i : use) mean += pts_[i];
      mean /= static_cast<double>(use.size());
      Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
      for (int i : use) cov += (pts_[i] - mean) * (pts_[i] - mean).transpose();
      axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(0);
      std::vector<double>& res = s_.res;
      res.clear();
      for (int i : cap) res.push_back(std::abs((pts_[i] - mean).dot(axis)));
      trim_by_residual(cap, res, 0.5 * o_.distance_threshold, use);
    }
    if (!axis.allFinite()) return false;
    if (axis.dot(start_.axis) < 0) axis = -axis;
    return true;
  }

  // The sample points whose normal is within 60 deg of the plane normal to `axis`.
  const std::vector<int>& wall_points(const Eigen::Vector3d& axis) {
    std::vector<int>& w = s_.wall_axis;
    w.clear();
    for (int i : sample_) {
      const Eigen::Vector3d n = normals_[i].getNormalVector3fMap().cast<double>();
      if (n.allFinite() && std::abs(n.normalized().dot(axis)) < std::cos(M_PI / 6)) w.push_back(i);
    }
    return w;
  }

  std::size_t on_solid(const Cyl& h) {
    collect_inliers(pts_, normals_, h, o_.distance_threshold, sample_, s_.wall);
    return on_solid_count(pts_, h, o_.distance_threshold, sample_, s_.wall);
  }

  void consider(const Cyl& h) {
    const std::size_t count = on_solid(h);
    if (count > best_) {
      best_ = count;
      c_ = h;
    }
  }

  const std::vector<Eigen::Vector3d>& pts_;
  const pcl::PointCloud<pcl::Normal>& normals_;
  const CylinderOptions& o_;
  const std::vector<int>& sample_;
  FitScratch& s_;
  Cyl& c_;            // the best so far
  const Cyl start_;   // the RANSAC + LM cylinder
  std::size_t best_;  // its count of points on the closed solid
};

// Degrees of the circumference covered by the inliers, in 10-degree bins.
double arc_coverage_deg(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& inliers,
                        const Cyl& c) {
  const Eigen::Vector3d u = c.axis.unitOrthogonal();
  const Eigen::Vector3d v = c.axis.cross(u);
  constexpr int kBins = 36;
  std::array<int, kBins> count{};
  for (int i : inliers) {
    const Eigen::Vector3d d = pts[i] - c.point;
    const double phi = std::atan2(d.dot(v), d.dot(u)) + M_PI;  // [0, 2 pi]
    ++count[std::min(kBins - 1, static_cast<int>(phi / (2 * M_PI) * kBins))];
  }
  return 360.0 / kBins * static_cast<double>(std::count_if(count.begin(), count.end(), [](int n) {
           return n > 0;
         }));
}

// Every failure message starts so; written over the result's status in place
// (plugin_support::set_failure).
constexpr const char* kFailure = "cylinder: ";
using plugin_support::set_failure;

// One fit of fit_cylinder, step by step as docs/primitives-cylinder.md ("Fit") numbers the steps:
// each step a method, what it hands on in members. Writes into `result` (type, inliers and rmse
// already reset; the parameters only on success); a step that fails writes its reason and returns
// false, which ends the fit.
class CylinderFit {
 public:
  CylinderFit(const Cluster& cluster, const CylinderOptions& o, std::uint64_t seed,
              FitResult& result)
      : cluster_(cluster),
        pts_(cluster.points),
        n_(pts_.size()),
        o_(o),
        seed_(seed),
        result_(result) {}

  void run() {
    if (!check_points() || !check_spread() || !estimate_normals() || !ransac_hypothesis() ||
        !refine_rounds() || !accept_first()) {
      return;
    }
    try_hypotheses();
    orient_axis();
    measure_extent();
    find_protrusion();
    write_model();
  }

 private:
  // Step 1: an empty cluster or a non-finite point -> invalid_input; too few points -> degenerate.
  bool check_points() {
    if (n_ == 0) {
      set_failure(result_.status, Status::Code::kInvalidInput, kFailure, "empty cluster");
      return false;
    }
    for (const Eigen::Vector3d& p : pts_) {
      if (!p.allFinite()) {
        set_failure(result_.status, Status::Code::kInvalidInput, kFailure,
                    "cluster has a non-finite point");
        return false;
      }
    }
    if (n_ < static_cast<std::size_t>(kMinPoints)) {
      set_failure(result_.status, Status::Code::kDegenerate, kFailure,
                  "%zu points, need at least %d", n_, kMinPoints);
      return false;
    }
    return true;
  }

  // Step 1: collinear points span no surface: the second principal extent is below the noise level
  // -> degenerate.
  bool check_spread() {
    centroid_ = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& p : pts_) centroid_ += p;
    centroid_ /= static_cast<double>(n_);
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& p : pts_) cov += (p - centroid_) * (p - centroid_).transpose();
    cov /= static_cast<double>(n_);
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
    if (!(std::sqrt(std::max(ev[1], 0.0)) > 0.5 * o_.distance_threshold)) {
      set_failure(result_.status, Status::Code::kDegenerate, kFailure,
                  "points are collinear (second extent %.4f m, need > %.4f m)",
                  std::sqrt(std::max(ev[1], 0.0)), 0.5 * o_.distance_threshold);
      return false;
    }
    return true;
  }

  // Step 2: the points as PCL's cloud; the cluster's normals when it has one finite normal per
  // point, else those of each point's normal_neighbors nearest (knn_normals.h); the points with
  // a finite normal.
  bool estimate_normals() {
    pcl::PointCloud<pcl::PointXYZ>& cloud = *s_.cloud;
    cloud.clear();
    cloud.reserve(n_);
    for (const Eigen::Vector3d& p : pts_) {
      cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                    static_cast<float>(p.z())));
    }
    if (has_normals()) {
      copy_normals();
    } else {
      cylinder_detail::knn_normals(
          pts_, std::min<int>(o_.normal_neighbors, static_cast<int>(n_) - 1), s_.knn, s_.estimated);
      s_.normals->clear();
      s_.normals->reserve(n_);
      for (const Eigen::Vector3f& m : s_.estimated) {
        s_.normals->push_back(pcl::Normal(m.x(), m.y(), m.z()));
      }
    }
    pcl::Indices& usable = s_.usable;
    usable.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      const pcl::Normal& m = (*s_.normals)[i];
      if (std::isfinite(m.normal_x) && std::isfinite(m.normal_y) && std::isfinite(m.normal_z)) {
        usable.push_back(static_cast<int>(i));
      }
    }
    if (usable.size() < static_cast<std::size_t>(kMinPoints)) {
      set_failure(result_.status, Status::Code::kDegenerate, kFailure,
                  "%zu points with a normal, need at least %d", usable.size(), kMinPoints);
      return false;
    }
    return true;
  }

  bool has_normals() const {
    if (cluster_.normals.size() != n_) return false;
    for (const Eigen::Vector3d& m : cluster_.normals) {
      if (!m.allFinite()) return false;
    }
    return true;
  }

  void copy_normals() {
    pcl::PointCloud<pcl::Normal>& normals = *s_.normals;
    normals.clear();
    normals.reserve(n_);
    for (const Eigen::Vector3d& m : cluster_.normals) {
      normals.push_back(pcl::Normal(static_cast<float>(m.x()), static_cast<float>(m.y()),
                                    static_cast<float>(m.z())));
    }
  }

  // Step 3: the RANSAC hypothesis with the paper's radius limits, on the point budget's even
  // subsample of the points with a normal (the model's indices; its inliers are cluster indices).
  bool ransac_hypothesis() {
    pcl::Indices& sample = *r_.sample;
    sample.clear();
    plugin_support::even_sample(s_.usable.size(), o_.max_points, s_.budget);
    for (const int k : s_.budget) sample.push_back(s_.usable[static_cast<std::size_t>(k)]);
    // Cells of twice the distance threshold: about the shell's width, a few points per cell.
    SeededCylinderModel& model = r_.model;
    model.restart(r_.sample, seed_, 2.0 * o_.distance_threshold);
    model.setInputNormals(s_.normals);
    model.setNormalDistanceWeight(o_.normal_distance_weight);
    model.setRadiusLimits(o_.radius_min, o_.radius_max);
    model.set_sample_checks(o_.min_normal_angle_deg, o_.max_radius_mismatch);
    model.bound_by_best(true);
    if (!r_.ransac.compute(model, o_.distance_threshold, o_.max_iterations)) {
      set_failure(result_.status, Status::Code::kNoModel, kFailure,
                  "RANSAC found no cylinder with radius in [%.3f, %.3f] m", o_.radius_min,
                  o_.radius_max);
      return false;
    }
    const Eigen::VectorXf& coeff = r_.ransac.coefficients();
    c_ = Cyl{coeff.head<3>().cast<double>(), coeff.segment<3>(3).cast<double>(),
             static_cast<double>(coeff[6])};
    if (!c_.finite() || !(c_.axis.norm() > 0.5) || r_.ransac.inliers().size() < 7) {
      set_failure(result_.status, Status::Code::kNoModel, kFailure,
                  "RANSAC returned no usable cylinder");
      return false;
    }
    c_.axis.normalize();
    return true;
  }

  // Step 4: LM on the RANSAC inliers, the inliers re-collected by distance among the subsample, LM
  // once more.
  bool refine_rounds() {
    const pcl::Indices& sample = *r_.sample;
    s_.sample_points.assign(sample.begin(), sample.end());
    const pcl::Indices& ransac_inliers = r_.ransac.inliers();
    std::vector<int>& inliers = s_.inliers;
    inliers.assign(ransac_inliers.begin(), ransac_inliers.end());
    for (int round = 0; round < 2; ++round) {
      if (!refine(pts_, inliers, o_, c_)) {
        set_failure(result_.status, Status::Code::kInternal, kFailure,
                    "Levenberg-Marquardt refinement failed");
        return false;
      }
      collect_inliers(pts_, *s_.normals, c_, o_.distance_threshold, s_.sample_points, inliers);
      if (inliers.size() < 7) break;
    }
    return true;
  }

  // Step 5 on the RANSAC + LM cylinder: the final inliers among every point, then accept().
  bool accept_first() {
    std::vector<int>& all = s_.all;
    all.resize(n_);
    std::iota(all.begin(), all.end(), 0);
    return accept(c_, s_.inliers);
  }

  // Step 5, the plugin's acceptance on every point: enough inliers, enough of the cluster on the
  // closed cylinder, wall or cap (on_solid_count: counting the wall alone would reject every short
  // tin or bowl, synthetic Ø90-160 x 40-80 mm: 25-37% wall), and enough of the circumference. The
  // verdict goes into result.status (ok or why not); true when accepted.
  bool accept(const Cyl& h, std::vector<int>& in) {
    const std::vector<int>& all = s_.all;
    collect_inliers(pts_, *s_.normals, h, o_.distance_threshold, all, in);
    if (in.size() < static_cast<std::size_t>(kMinPoints)) {
      set_failure(result_.status, Status::Code::kNoModel, kFailure,
                  "%zu inliers after refinement, need %d", in.size(), kMinPoints);
      return false;
    }
    const double ratio =
        static_cast<double>(on_solid_count(pts_, h, o_.distance_threshold, all, in)) /
        static_cast<double>(n_);
    if (ratio < o_.min_inlier_ratio) {
      set_failure(result_.status, Status::Code::kNoModel, kFailure,
                  "%.0f%% of the points are on the cylinder (wall or cap), need %.0f%%",
                  100 * ratio, 100 * o_.min_inlier_ratio);
      return false;
    }
    const double arc = arc_coverage_deg(pts_, in, h);
    if (arc < o_.min_arc_deg) {
      set_failure(result_.status, Status::Code::kNoModel, kFailure,
                  "inliers cover %.0f deg of the circumference, need %.0f deg", arc,
                  o_.min_arc_deg);
      return false;
    }
    plugin_support::set_ok(result_.status);
    return true;
  }

  // Step 5b: the other hypotheses only improve the description of a cylinder the plugin accepted;
  // they never accept a cluster it rejected (a box's two faces hold a large circle, and the box's
  // own solid is not always the better description). Kept only if accepted too.
  void try_hypotheses() {
    const Cyl ransac_lm = c_;
    Hypotheses(pts_, *s_.normals, o_, s_.sample_points, c_).run();
    if (!accept(c_, s_.inliers)) {
      c_ = ransac_lm;
      accept(c_, s_.inliers);
    }
  }

  // Step 6, the axis sign: up when upright; for a lateral cylinder its horizontal part points to +X
  // (to +Y when it has no X part), which does not flip with noise in axis.z.
  void orient_axis() {
    const double tilt_deg = std::acos(std::min(1.0, std::abs(c_.axis.z()))) * 180.0 / M_PI;
    upright_ = tilt_deg <= o_.upright_max_tilt_deg;
    if (upright_) {
      if (c_.axis.z() < 0) c_.axis = -c_.axis;
    } else if (c_.axis.x() < -1e-9 || (std::abs(c_.axis.x()) <= 1e-9 && c_.axis.y() < 0)) {
      c_.axis = -c_.axis;
    }
  }

  // Step 7, Fig. 5: c_c = mean of the inliers' projections on the axis, c_h = their extent; the
  // RMSE of the inliers.
  void measure_extent() {
    const std::vector<int>& inliers = s_.inliers;
    double t_sum = 0.0, sq = 0.0;
    t_min_ = INFINITY;
    t_max_ = -INFINITY;
    for (int i : inliers) {
      const double t = (pts_[i] - c_.point).dot(c_.axis);
      t_sum += t;
      t_min_ = std::min(t_min_, t);
      t_max_ = std::max(t_max_, t);
      const double d = surface_distance(c_, pts_[i]);
      sq += d * d;
    }
    t_mean_ = t_sum / static_cast<double>(inliers.size());
    c_c_ = c_.point + t_mean_ * c_.axis;
    c_h_ = t_max_ - t_min_;
    rmse_ = std::sqrt(sq / static_cast<double>(inliers.size()));
  }

  // The protrusion beyond the wall inliers (Sec. IV-B-2, protrusion.h).
  void find_protrusion() {
    std::vector<char>& is_inlier = s_.is_inlier;
    is_inlier.assign(n_, 0);
    for (int i : s_.inliers) is_inlier[i] = 1;
    cylinder_detail::find_protrusion(pts_, is_inlier, c_c_, c_.axis, c_.radius, t_min_ - t_mean_,
                                     t_max_ - t_mean_, o_.protrusion, s_.protrusion);
  }

  // The model, in place over an earlier model's entries (Primitive::fit_into), in the documented
  // order.
  void write_model() {
    if (!(c_c_.allFinite() && std::isfinite(c_h_) && std::isfinite(rmse_))) {
      set_failure(result_.status, Status::Code::kInternal, kFailure, "non-finite model");
      return;
    }
    const cylinder_detail::Protrusion& protrusion = s_.protrusion;
    PrimitiveModel& m = result_.model;
    plugin_support::ParamWriter params(m, 9);
    params.put("axis", ParamType::kDirection, c_.axis);
    params.put("point", ParamType::kPoint, c_c_);
    params.put("radius", ParamType::kLength, {c_.radius});
    params.put("height", ParamType::kLength, {c_h_});
    params.put("centroid", ParamType::kPoint, centroid_);
    params.put("upright", ParamType::kBoolean, {upright_ ? 1.0 : 0.0});
    params.put("protrusion", ParamType::kBoolean, {protrusion.found ? 1.0 : 0.0});
    params.put("protrusion_direction", ParamType::kDirection, protrusion.direction);
    params.put("protrusion_points", ParamType::kIndices, protrusion.points.begin(),
               protrusion.points.end());
    params.finish();
    m.inliers.assign(s_.inliers.begin(), s_.inliers.end());
    m.rmse = rmse_;
    plugin_support::set_ok(result_.status);
  }

  const Cluster& cluster_;
  const std::vector<Eigen::Vector3d>& pts_;
  const std::size_t n_;
  const CylinderOptions& o_;
  const std::uint64_t seed_;
  FitResult& result_;
  FitScratch& s_ = fit_scratch();                         // this thread's buffers
  CylinderRansac& r_ = thread_scratch<CylinderRansac>();  // and RANSAC
  Eigen::Vector3d centroid_ = Eigen::Vector3d::Zero();    // of every point
  Cyl c_{};                                               // the cylinder so far
  bool upright_ = false;
  double t_min_ = 0.0, t_max_ = 0.0,
         t_mean_ = 0.0;  // the inliers' projections on the axis
  Eigen::Vector3d c_c_ = Eigen::Vector3d::Zero();
  double c_h_ = 0.0, rmse_ = 0.0;
};

}  // namespace

void fit_cylinder(const Cluster& cluster, const CylinderOptions& o, std::uint64_t seed,
                  FitResult& result) {
  plugin_support::begin_fit(result, "cylinder");
  CylinderFit(cluster, o, seed, result).run();
  plugin_support::end_fit(result);
}

FitResult fit_cylinder(const Cluster& cluster, const CylinderOptions& o, std::uint64_t seed) {
  FitResult result;
  fit_cylinder(cluster, o, seed, result);
  return result;
}

namespace cylinder_detail {

namespace {
// The test hooks' model over `points` with `normals`, every point in it.
std::unique_ptr<SeededCylinderModel> test_model(const std::vector<Eigen::Vector3d>& points,
                                                const std::vector<Eigen::Vector3d>& normals,
                                                double normal_distance_weight, double threshold) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  auto cloud_normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(points[i].x()),
                                   static_cast<float>(points[i].y()),
                                   static_cast<float>(points[i].z())));
    cloud_normals->push_back(pcl::Normal(static_cast<float>(normals[i].x()),
                                         static_cast<float>(normals[i].y()),
                                         static_cast<float>(normals[i].z())));
  }
  auto all = std::make_shared<pcl::Indices>(points.size());
  std::iota(all->begin(), all->end(), 0);
  auto model = std::make_unique<SeededCylinderModel>(cloud);
  model->restart(all, 1, 2.0 * threshold);
  model->setInputNormals(cloud_normals);
  model->setNormalDistanceWeight(normal_distance_weight);
  return model;
}
}  // namespace

bool fast_count_matches_pcl(const std::vector<Eigen::Vector3d>& points,
                            const std::vector<Eigen::Vector3d>& normals,
                            const std::vector<std::vector<float>>& hypotheses,
                            double normal_distance_weight, double threshold,
                            std::vector<std::size_t>* counts) {
  const auto model = test_model(points, normals, normal_distance_weight, threshold);
  bool same = true;
  for (const std::vector<float>& h : hypotheses) {
    const Eigen::VectorXf coeff = Eigen::Map<const Eigen::VectorXf>(h.data(), 7);
    const std::size_t fast = model->countWithinDistance(coeff, threshold);
    if (counts != nullptr) counts->push_back(fast);
    same = same && fast == model->pcl_count(coeff, threshold);
  }
  return same;
}

bool bounded_count_keeps_ransac_decisions(const std::vector<Eigen::Vector3d>& points,
                                          const std::vector<Eigen::Vector3d>& normals,
                                          const std::vector<std::vector<float>>& hypotheses,
                                          double normal_distance_weight, double threshold,
                                          std::size_t* unfinished) {
  const auto model = test_model(points, normals, normal_distance_weight, threshold);
  model->bound_by_best(true);
  bool same = true;
  std::size_t best = 0, short_counts = 0;
  for (const std::vector<float>& h : hypotheses) {
    const Eigen::VectorXf coeff = Eigen::Map<const Eigen::VectorXf>(h.data(), 7);
    const std::size_t bounded = model->countWithinDistance(coeff, threshold);
    const std::size_t exact = model->pcl_count(coeff, threshold);
    same = same && (bounded > best) == (exact > best) && (bounded <= best || bounded == exact);
    if (bounded != exact) ++short_counts;
    best = std::max(best, exact);
  }
  if (unfinished != nullptr) *unfinished = short_counts;
  return same;
}

bool sample_gives_hypothesis(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1,
                             const Eigen::Vector3d& p2, const Eigen::Vector3d& n2,
                             const CylinderOptions& options) {
  const auto model =
      test_model({p1, p2}, {n1, n2}, options.normal_distance_weight, options.distance_threshold);
  model->setRadiusLimits(options.radius_min, options.radius_max);
  model->set_sample_checks(options.min_normal_angle_deg, options.max_radius_mismatch);
  Eigen::VectorXf coeff;
  return model->computeModelCoefficients({0, 1}, coeff) && coeff[6] > 0.0f;
}

}  // namespace cylinder_detail
}  // namespace primgrasp
