// primgrasp/primitive.h -- a geometric primitive: its Delta band and its fit.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

struct FitContext {
  std::uint64_t seed = 42;  // RANSAC seed: the same seed and cluster give the same model
  // True when the fit is only a candidate of selection.method `compare`: it is scored by its
  // surface distances, and complete() is called on it only if it is chosen. The fit may then
  // leave out what only its grasps or the output need (the box leaves out its oriented box).
  bool for_comparison = false;
};

// A primitive plugin (sphere, cylinder, box, ...). It only fits: the grasps on its models come
// from the grasp strategy plugins that serve its type (primgrasp/grasp_strategy.h).
//
// Selection (Sec. IV-A): the core computes Delta (Eq. 5) for a cluster and picks the primitive
// whose band() contains it. The bands of all loaded primitives must tile [0, 1] without overlap
// (checked when the detector is built; a gap or overlap is a ConfigError). The band comes from the
// plugin's config subtree (`band: [lo, hi]`), so a new primitive claims its own.
//
// A plugin implements one virtual per capability, each writing into memory the caller owns
// (fit_into, surface_distances_into); fit() and surface_distances() are the returning forms
// over them. Every method is const and free of mutable state: safe to call concurrently.
class PRIMGRASP_EXPORT Primitive {
 public:
  virtual ~Primitive();
  virtual const std::string& type() const = 0;
  virtual Band band() const = 0;

  // The fit (Sec. IV-B), written into `out`:
  // - `cluster.points` are in the base frame, metres, finite. The cluster may be degenerate
  //   (empty, 3 points, collinear, coplanar, a noisy blob).
  // - Sets status ok and a model whose `type` equals type(), with finite parameters, inlier
  //   indices into cluster.points and the RMSE of the inliers; or a non-ok status with a one-line
  //   reason ("3 points, need at least 10"), the model then not used. Never throws on data, never
  //   leaves NaN parameters with an ok status.
  // - `out` may hold an earlier result (of this or another primitive, ok or not): every field is
  //   written, so that the result equals a fit into a fresh FitResult; its strings and vectors
  //   may be reused to avoid allocating (plugins/common/param_writer.h).
  // - Deterministic for the same cluster and FitContext::seed.
  virtual void fit_into(const Cluster& cluster, const FitContext& context,
                        FitResult& out) const = 0;
  FitResult fit(const Cluster& cluster, const FitContext& context) const;

  // Fit comparison (selection.method `compare`, docs/primitives.md): into `out`, the unsigned
  // distance, m, from each point to the surface of the solid that `model` (a model fit_into
  // returned) describes -- the closed shape, caps and faces included, not only the part the fit
  // used -- so that fitted primitives can be compared without knowing their parameters. One
  // finite value >= 0 per point, in order, over whatever `out` held. The default leaves `out`
  // empty: the primitive then does not take part in the comparison and is chosen by its Delta
  // band alone (Table I).
  virtual void surface_distances_into(const PrimitiveModel& model,
                                      const std::vector<Eigen::Vector3d>& points,
                                      std::vector<double>& out) const;
  std::vector<double> surface_distances(const PrimitiveModel& model,
                                        const std::vector<Eigen::Vector3d>& points) const;

  // Completes a model that fit_into returned with context.for_comparison true, so that it equals
  // what a fit with for_comparison false gives for the same cluster and seed (same params, in
  // the same order; checked by the conformance kit). Non-ok status with a one-line reason if
  // that fails (the object then gets no primitive). The default does nothing and returns ok: for
  // a plugin that leaves nothing out.
  virtual Status complete(PrimitiveModel& model, const Cluster& cluster,
                          const FitContext& context) const;
};

}  // namespace primgrasp
