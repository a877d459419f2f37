// Not a test: the superquadric fit against the ground truth on one-sided views of known solids
// (primgrasp/testing/shapes.h, the paper's sensor position), per shape and noise level over five
// seeds with random yaw: the worst semi-axis error (sorted semi-axes against the true ones), the
// worst centre error, the exponents' range and the fit time per cluster, with the sphere
// plugin's fit of the same clusters as the time baseline of the same run (the figures in
// docs/primitives.md, "Superquadric").
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "common/superquadric_geometry.h"
#include "primgrasp/testing/shapes.h"
#include "sphere.h"
#include "superquadric.h"

namespace {

using namespace primgrasp;
namespace shapes = primgrasp::testing::shapes;

struct Shape {
  std::string name;
  Eigen::Vector3d semi;    // true semi-axes, m
  Eigen::Vector3d centre;  // true centre, m
  std::function<Cluster(const Eigen::Matrix3d&, const shapes::Sampling&)> sample;
};

std::vector<Shape> shapes_to_fit() {
  const Eigen::Vector3d sph(0, 0, 0.04), ell(0, 0, 0.035), box(0, 0, 0.09), flat(0, 0, 0.02),
      up(0, 0, 0.065), lying(0, 0, 0.032), marker(0, 0, 0.01), tin(0, 0, 0.0165);
  return {
      {"sphere r40",
       {0.04, 0.04, 0.04},
       sph,
       [=](const Eigen::Matrix3d&, const shapes::Sampling& o) {
         return shapes::sphere(sph, 0.04, o);
       }},
      {"ellipsoid 55x40x35",
       {0.055, 0.04, 0.035},
       ell,
       [=](const Eigen::Matrix3d& r, const shapes::Sampling& o) {
         return shapes::ellipsoid(ell, r, {0.055, 0.04, 0.035}, o);
       }},
      {"box 70x100x180",
       {0.035, 0.05, 0.09},
       box,
       [=](const Eigen::Matrix3d& r, const shapes::Sampling& o) {
         return shapes::box(box, r, {0.07, 0.1, 0.18}, o);
       }},
      {"box flat 160x100x40",
       {0.08, 0.05, 0.02},
       flat,
       [=](const Eigen::Matrix3d& r, const shapes::Sampling& o) {
         return shapes::box(flat, r, {0.16, 0.1, 0.04}, o);
       }},
      {"cylinder up r33 h130",
       {0.033, 0.033, 0.065},
       up,
       [=](const Eigen::Matrix3d&, const shapes::Sampling& o) {
         return shapes::cylinder(up, {0, 0, 1}, 0.033, 0.13, o);
       }},
      {"cylinder lying r32 h160",
       {0.032, 0.032, 0.08},
       lying,
       [=](const Eigen::Matrix3d& r, const shapes::Sampling& o) {
         return shapes::cylinder(lying, r.col(0), 0.032, 0.16, o);
       }},
      {"marker r10 h140",
       {0.01, 0.01, 0.07},
       marker,
       [=](const Eigen::Matrix3d& r, const shapes::Sampling& o) {
         return shapes::cylinder(marker, r.col(0), 0.01, 0.14, o);
       }},
      {"tin r43 h33",
       {0.043, 0.043, 0.0165},
       tin,
       [=](const Eigen::Matrix3d&, const shapes::Sampling& o) {
         return shapes::cylinder(tin, {0, 0, 1}, 0.043, 0.033, o);
       }},
  };
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

struct Row {
  double size_err = 0.0, centre_err = 0.0, e_lo = 10.0, e_hi = 0.0;
  int failed = 0;
  std::vector<double> ms, sphere_ms, points;
};

void fit_one(const Shape& s, const Cluster& c, const Primitive& sq, const Primitive& sphere,
             Row& row) {
  auto t0 = std::chrono::steady_clock::now();
  const FitResult r = sq.fit(c, {});
  row.ms.push_back(ms_since(t0));
  t0 = std::chrono::steady_clock::now();
  (void)sphere.fit(c, {});
  row.sphere_ms.push_back(ms_since(t0));
  row.points.push_back(static_cast<double>(c.points.size()));
  plugin_support::SuperquadricShape shape;
  if (!r.status.ok() || !plugin_support::superquadric_from_model(r.model, shape)) {
    ++row.failed;
    return;
  }
  Eigen::Vector3d a = shape.semi_axes, t = s.semi;
  std::sort(a.data(), a.data() + 3);
  std::sort(t.data(), t.data() + 3);
  row.size_err = std::max(row.size_err, (a - t).cwiseAbs().maxCoeff());
  row.centre_err = std::max(row.centre_err, (shape.center - s.centre).norm());
  row.e_lo = std::min({row.e_lo, shape.e1, shape.e2});
  row.e_hi = std::max({row.e_hi, shape.e1, shape.e2});
}

}  // namespace

int main() {
  const auto sq = make_superquadric(nlohmann::json::object());
  const auto sphere = make_sphere(nlohmann::json::object());
  std::printf(
      "| shape | noise, mm | points | worst semi-axis error, mm | worst centre error, mm | "
      "e1, e2 range | failed | fit ms (median) | sphere fit ms (median) |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  for (const Shape& s : shapes_to_fit()) {
    for (const double noise : {0.0, 0.0005, 0.001}) {
      Row row;
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> yaw(-M_PI, M_PI);
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        shapes::Sampling o;
        o.noise = noise;
        o.seed = seed;
        fit_one(s, s.sample(shapes::yaw_rotation(yaw(rng)), o), *sq, *sphere, row);
      }
      std::printf("| %s | %.1f | %.0f | %.1f | %.1f | %.2f-%.2f | %d/5 | %.0f | %.1f |\n",
                  s.name.c_str(), 1000.0 * noise, median(row.points), 1000.0 * row.size_err,
                  1000.0 * row.centre_err, row.e_lo, row.e_hi, row.failed, median(row.ms),
                  median(row.sphere_ms));
    }
  }
  return 0;
}
