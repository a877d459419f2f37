// Test helper: a ceres::CostFunction's analytic Jacobians against central differences.
#pragma once

#include <vector>

#include <ceres/cost_function.h>
#include <gtest/gtest.h>

namespace primgrasp::testing {

// Evaluates `cost` at `blocks` (one vector per parameter block, sizes as the cost declares)
// and expects every Jacobian entry within `tolerance` of (r(x + h) - r(x - h)) / 2h. Returns
// the residuals at `blocks`.
inline std::vector<double> expect_jacobian_matches_central_differences(
    const ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
    double h = 1e-7, double tolerance = 1e-5) {
  const std::vector<int>& sizes = cost.parameter_block_sizes();
  const int n = cost.num_residuals();
  std::vector<const double*> params;
  std::vector<std::vector<double>> jac;
  std::vector<double*> jacobians;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    params.push_back(blocks[b].data());
    jac.emplace_back(static_cast<std::size_t>(n * sizes[b]));
  }
  for (auto& j : jac) jacobians.push_back(j.data());
  std::vector<double> residuals(static_cast<std::size_t>(n));
  EXPECT_TRUE(cost.Evaluate(params.data(), residuals.data(), jacobians.data()));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    for (int j = 0; j < sizes[b]; ++j) {
      std::vector<double> plus(static_cast<std::size_t>(n)), minus(static_cast<std::size_t>(n));
      const double keep = blocks[b][j];
      blocks[b][j] = keep + h;
      EXPECT_TRUE(cost.Evaluate(params.data(), plus.data(), nullptr));
      blocks[b][j] = keep - h;
      EXPECT_TRUE(cost.Evaluate(params.data(), minus.data(), nullptr));
      blocks[b][j] = keep;
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(jac[b][static_cast<std::size_t>(i * sizes[b] + j)],
                    (plus[i] - minus[i]) / (2 * h), tolerance)
            << "block " << b << " coordinate " << j << " residual " << i;
      }
    }
  }
  return residuals;
}

}  // namespace primgrasp::testing
