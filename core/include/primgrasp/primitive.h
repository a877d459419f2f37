// primgrasp/primitive.h -- a geometric primitive: its Delta band, its fit, its grasps.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

class GraspStrategy;

struct FitContext {
  std::uint64_t seed = 42;  // RANSAC seed: the same seed and cluster give the same model
  // True when the model only takes part in selection.method `compare`: the core scores it with
  // surface_distances() and calls complete() on it only if it wins. A plugin may then leave out
  // what only its grasps or the output need (the box leaves out its oriented box).
  bool for_comparison = false;
};

// A primitive plugin (sphere, cylinder, box, ...).
//
// Selection (Sec. IV-A): the core computes Delta (Eq. 5) for a cluster and picks the primitive
// whose band() contains it. The bands of all loaded primitives must tile [0, 1] without overlap
// (checked when the detector is built; a gap or overlap is a ConfigError). The band comes from the
// plugin's config subtree (`band: [lo, hi]`), so a new primitive claims its own.
//
// Contract of fit():
// - `cluster.points` are in the base frame, metres, finite. The cluster may be degenerate
//   (empty, 3 points, collinear, coplanar, a noisy blob).
// - Returns status ok and a model whose `type` equals type(), with finite parameters, inlier
//   indices into cluster.points and the RMSE of the inliers; or a non-ok status with a one-line
//   reason ("3 points, need at least 10"). Never throws on data, never returns NaN parameters
//   with an ok status.
// - Deterministic for the same cluster and FitContext::seed.
// - Const and free of mutable state: safe to call concurrently.
class PRIMGRASP_EXPORT Primitive {
 public:
  virtual ~Primitive();
  virtual const std::string& type() const = 0;
  virtual Band band() const = 0;
  virtual FitResult fit(const Cluster& cluster, const FitContext& context) const = 0;
  // The grasp strategy for this primitive's models; lives as long as the primitive.
  virtual const GraspStrategy& grasp_strategy() const = 0;

  // Fit comparison (selection.method `compare`, docs/primitives.md): the unsigned distance, m,
  // from each point to the surface of the solid that `model` (a model fit() returned) describes
  // -- the closed shape, caps and faces included, not only the part the fit used -- so the
  // core can ask which of several fitted primitives explains a cluster best without knowing
  // their parameters. One finite value >= 0 per point, in order. Const and thread-safe.
  // The default returns an empty vector: the primitive then does not take part in the
  // comparison and is chosen by its Delta band alone (Table I).
  virtual std::vector<double> surface_distances(const PrimitiveModel& model,
                                                const std::vector<Eigen::Vector3d>& points) const;

  // Completes a model that fit() returned with context.for_comparison true, so that it equals
  // what fit() returns with for_comparison false for the same cluster and seed (same params, in
  // the same order; checked by the conformance kit). Non-ok status with a one-line reason if
  // that fails (the object then gets no primitive). Const and thread-safe. The default does
  // nothing and returns ok: for a plugin that leaves nothing out.
  virtual Status complete(PrimitiveModel& model, const Cluster& cluster,
                          const FitContext& context) const;

  // Buffers kept across frames (issue 7: no allocation per frame beyond the output). The
  // detector keeps one FitResult per compared fit and one distance vector per thread from frame
  // to frame, and calls these instead of fit() and surface_distances():
  // - fit_into: fit(cluster, context)'s result written into `out` over whatever it held (an
  //   earlier result of this or another primitive, or nothing), equal to fit()'s in every field
  //   (the conformance kit checks it, also after a failed fit), reusing out's strings and
  //   vectors where the plugin writes in place (plugins/common/param_writer.h). The default
  //   assigns fit()'s result.
  // - surface_distances_into: surface_distances(model, points) into `out`, its buffer reused.
  //   The default assigns surface_distances()'s result.
  virtual void fit_into(const Cluster& cluster, const FitContext& context, FitResult& out) const;
  virtual void surface_distances_into(const PrimitiveModel& model,
                                      const std::vector<Eigen::Vector3d>& points,
                                      std::vector<double>& out) const;
};

}  // namespace primgrasp
