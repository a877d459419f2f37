// primgrasp/detector.h -- the whole pipeline, from a point cloud to grasps.
#pragma once

#include <memory>
#include <string>

#include "primgrasp/cloud.h"
#include "primgrasp/config.h"
#include "primgrasp/export.h"
#include "primgrasp/types.h"

namespace primgrasp {

class PluginRegistry;

// Built once per deployment, then called per frame:
//   1. frame: camera_to_base from the config, or from the support plane (docs/frames.md)
//   2. support plane by RANSAC + least squares               (Sec. III)
//   3. Euclidean clusters of the points above it, in the workspace
//   4. per cluster: radius outlier removal, MLS smoothing
//   5. per cluster: surface variation and Delta (Eq. 1-5), the primitive whose band holds it
//   6. that primitive's fit (Sec. IV-B), then the grasp strategies the config lists for its
//      type (by default the paper's table, II-IV) with the robot adapter
class PRIMGRASP_EXPORT Detector {
 public:
  // Loads the configured plugins from `registry`. Throws ConfigError (primitive bands that
  // overlap or leave a gap; two strategies of one type that make the same semantic group) or
  // PluginError.
  Detector(const DeploymentConfig& config, const PluginRegistry& registry);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  // Throws InputError for an empty cloud, a cloud without a finite point, a cloud with
  // infinite coordinates, or no support plane when the config requires one. Everything else
  // (no object, a cluster no primitive fits) is reported inside the Detection.
  Detection detect(const PointCloud& cloud, const std::string& source_path = "") const;
  // The same with `frame` in place of the config's frame options for this cloud only: a host
  // whose camera moves (a tf2 lookup per cloud, hosts/ros) passes each cloud's camera_to_base.
  Detection detect(const PointCloud& cloud, const std::string& source_path,
                   const FrameOptions& frame) const;

  // The grasps of `model` (a model of a configured primitive type, fitted on `cluster`; base
  // frame): what detect() runs per object. Each configured strategy of model.type in order, its
  // grasps and missing groups appended and named by Grasp::strategy / MissingGrasp::strategy.
  // Empty when no strategy serves model.type. For hosts that grasp models of their own (the
  // evaluation's ideal models).
  GraspSet grasps(const PrimitiveModel& model, const Cluster& cluster) const;

  const DeploymentConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace primgrasp
