// The Levenberg-Marquardt refinement settings shared by the in-tree primitive fits (Sec. IV-B:
// "non-linear Levenberg-Marquardt optimization for the cylinder and sphere"). Include only from
// the .cpp that already includes Ceres.
#pragma once

#include <cmath>

#include <ceres/ceres.h>

namespace primgrasp::plugin_support {

// Trust-region LM with a dense QR solve (a handful of parameters), single-threaded for
// determinism, silent, at most 50 iterations.
inline ceres::Solver::Options levenberg_marquardt_options() {
  ceres::Solver::Options options;
  options.minimizer_type = ceres::TRUST_REGION;
  options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  return options;
}

// One fit's Ceres problem kept across fits (per thread: make it thread_local), so that a steady
// stream of fits allocates nothing new: its parameter blocks stay, and replace() swaps in the one
// residual block of `cost` (owned here, reused) for new data. Solving it is solving a new
// problem with the same blocks in the same order (Ceres reads the parameters from their arrays).
template <typename Cost>
struct ReusedProblem {
  static ceres::Problem::Options problem_options() {
    ceres::Problem::Options p;
    p.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // `cost`, reused
    return p;
  }
  ceres::Problem problem{problem_options()};
  Cost cost;
  ceres::ResidualBlockId block = nullptr;

  // The residual block of `cost` (reset by the caller first) over these parameter blocks.
  template <typename... Blocks>
  void replace(Blocks*... parameters) {
    if (block != nullptr) problem.RemoveResidualBlock(block);
    block = problem.AddResidualBlock(&cost, nullptr, parameters...);
  }
};

// A residual r robustified by Huber's loss of scale `delta` (Ceres' HuberLoss: rho(s) = s for
// s <= delta^2, 2 delta sqrt(s) - delta^2 above) as a pseudo-residual r' with r'^2 = rho(r^2),
// so a cost function with many residuals in one block minimises the same Huber cost as one
// block per residual with a HuberLoss. *derivative = dr'/dr, which scales the residual's
// Jacobian. delta <= 0: r unchanged.
inline double huber_residual(double r, double delta, double* derivative) {
  const double a = std::abs(r);
  if (!(delta > 0.0) || a <= delta) {
    *derivative = 1.0;
    return r;
  }
  const double robust = std::sqrt(2.0 * delta * a - delta * delta);  // > delta here
  *derivative = delta / robust;
  return r < 0.0 ? -robust : robust;
}

}  // namespace primgrasp::plugin_support
