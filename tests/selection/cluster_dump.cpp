// Not a test: a diagnostic of the fit comparison (docs/primitives.md). Segments a cloud as the
// Detector does, takes the cluster of best IoU with one labelled object (label / 10 == id; or
// the largest cluster with id -1), fits every configured primitive on it and writes per point
// the cylinder frame (t along the axis from c_c, rho from the axis), the MLS normal and each
// primitive's surface distance, as CSV on stdout; the fitted models go to stderr.
//   selection_cluster_dump CLOUD.pcd OBJECT_ID [CONFIG.yaml]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "primgrasp/config.h"
#include "primgrasp/io.h"
#include "primgrasp/primitive.h"
#include "primgrasp/registry.h"
#include "primgrasp/segmenter.h"
#include "segmentation/segmentation.h"

using namespace primgrasp;

namespace {
const std::vector<double>* param(const PrimitiveModel& m, const std::string& name) {
  for (const NamedParam& p : m.params) {
    if (p.name == name) return &p.values;
  }
  return nullptr;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s CLOUD OBJECT_ID [CONFIG]\n", argv[0]);
    return 2;
  }
  const PointCloud cloud = load_cloud(argv[1]);
  const int id = std::atoi(argv[2]);
  PluginRegistry registry;
  const DeploymentConfig config =
      argc > 3 ? load_config(argv[3], registry) : load_config_string("{}\n", "-", registry);
  const auto segmenter =
      registry.create_segmenter(config.segmenter, config.plugin_configs.at(config.segmenter));
  const internal::SceneSegmentation scene = internal::segment_scene(cloud, config, *segmenter);
  std::set<int> gt;
  for (std::size_t i = 0; i < cloud.labels.size(); ++i) {
    if (static_cast<int>(cloud.labels[i] / 10) == id) gt.insert(static_cast<int>(i));
  }
  const Cluster* best = nullptr;
  double best_score = -1.0;
  for (const Cluster& c : scene.clusters) {
    double score = static_cast<double>(c.points.size());
    if (id >= 0) {
      std::size_t inter = 0;
      for (int i : c.indices) inter += gt.count(i);
      score =
          static_cast<double>(inter) / static_cast<double>(gt.size() + c.indices.size() - inter);
    }
    if (id >= 0) {
      std::size_t inter = 0;
      for (int i : c.indices) inter += gt.count(i);
      if (inter > 0) {
        std::fprintf(stderr, "cluster %d: %zu points, %zu of object %d's %zu\n", c.id,
                     c.points.size(), inter, id, gt.size());
      }
    }
    if (score > best_score) best_score = score, best = &c;
  }
  if (best == nullptr) {
    std::fprintf(stderr, "no cluster\n");
    return 1;
  }
  std::fprintf(stderr, "cluster %d: %zu points, IoU/size %.3f\n", best->id, best->points.size(),
               best_score);
  std::vector<std::string> names;
  std::vector<std::vector<double>> dist;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(), c_c = Eigen::Vector3d::Zero();
  FitContext ctx;
  ctx.seed = config.support_plane.seed + static_cast<std::uint64_t>(best->id);
  for (const std::string& name : config.primitives) {
    auto it = config.plugin_configs.find(name);
    const std::shared_ptr<Primitive> p = registry.create_primitive(
        name, it != config.plugin_configs.end() ? it->second : nlohmann::json::object());
    const FitResult f = p->fit(*best, ctx);
    std::fprintf(stderr, "%s: %s", name.c_str(), f.status.ok() ? "ok" : f.status.message.c_str());
    if (!f.status.ok()) {
      std::fprintf(stderr, "\n");
      continue;
    }
    for (const NamedParam& q : f.model.params) {
      if (q.values.size() > 6) continue;
      std::fprintf(stderr, " %s=[", q.name.c_str());
      for (double v : q.values) std::fprintf(stderr, "%.4f ", v);
      std::fprintf(stderr, "]");
    }
    std::vector<double> d = p->surface_distances(f.model, best->points);
    std::size_t within = 0;
    for (double v : d) within += v <= config.selection.fit_tolerance;
    std::fprintf(stderr, " inliers %zu explained %.3f\n", f.model.inliers.size(),
                 d.empty() ? -1.0 : static_cast<double>(within) / d.size());
    if (name == "cylinder") {
      const auto* a = param(f.model, "axis");
      const auto* q = param(f.model, "point");
      axis = Eigen::Vector3d((*a)[0], (*a)[1], (*a)[2]).normalized();
      c_c = Eigen::Vector3d((*q)[0], (*q)[1], (*q)[2]);
    }
    names.push_back(name);
    dist.push_back(std::move(d));
  }
  std::printf("x,y,z,nx,ny,nz,t,rho,nr,na");
  for (const std::string& n : names) std::printf(",d_%s", n.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < best->points.size(); ++i) {
    const Eigen::Vector3d& p = best->points[i];
    const Eigen::Vector3d n =
        i < best->normals.size() ? best->normals[i] : Eigen::Vector3d(NAN, NAN, NAN);
    const double t = (p - c_c).dot(axis);
    const Eigen::Vector3d radial = p - c_c - t * axis;
    const double rho = radial.norm();
    std::printf("%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.5f,%.5f,%.4f,%.4f", p.x(), p.y(), p.z(), n.x(),
                n.y(), n.z(), t, rho, n.dot(radial / std::max(rho, 1e-9)), n.dot(axis));
    for (const auto& d : dist) std::printf(",%.5f", d.empty() ? -1.0 : d[i]);
    std::printf("\n");
  }
  return 0;
}
