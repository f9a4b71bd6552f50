#pragma once
// The paper's learning method (section 4: "利用梯度下降法找到误差最小的模型参数值"):
// plain gradient descent on the same loss, kept as the baseline that Ceres is measured
// against. Steepest descent in the raw parameters, with a backtracking (Armijo) step that
// doubles after every accepted step and halves on rejection, projected onto the problem's
// bounds — the kindest plain variant, so the comparison flatters the baseline rather than
// Ceres.
//
//   dvm::fit::GradientDescentOptions gd;
//   gd.max_iterations = 5000;
//   dvm::fit::SolveReport r = dvm::fit::SolveWithGradientDescent(&problem, gd);

#include <functional>
#include <limits>

#include "fit/fit_problem.h"

namespace dvm::fit {

struct GradientDescentOptions {
  int max_iterations = 3000;          // accepted steps
  double function_tolerance = 1e-10;  // stop when a step lowers the cost by less than this share
  double max_seconds = std::numeric_limits<double>::infinity();
  // After every accepted step: seconds since the start, cost (½ Σ ρ(r²)).
  std::function<void(double seconds, double cost)> trace;
};

SolveReport SolveWithGradientDescent(FitProblem* problem, const GradientDescentOptions& options);

}  // namespace dvm::fit
