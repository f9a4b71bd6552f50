#include "fit/target_uncertainty.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <map>

namespace dvm::fit {

Uncertainty EstimateUncertainty(const CompiledCorpus& corpus, const std::vector<size_t>& recordings,
                                const std::vector<size_t>& parameters, const FreeSet& free,
                                ModelBlocks* blocks, const ProblemOptions& options) {
  Uncertainty result;
  TargetErrors& errors = result.target_se_mw;
  for (const std::string& v : free.visemes) {
    errors[v].assign(corpus.parameters().size(), std::numeric_limits<double>::quiet_NaN());
  }
  ProblemOptions plain = options;
  // The curvature of the least-squares loss itself: a robust loss would rescale rows.
  plain.robust = RobustLoss::kNone;
  plain.threads = 1;
  FitProblem problem(corpus, recordings, parameters, free, blocks, plain);
  if (problem.Empty()) return result;

  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = problem.free_blocks();
  evaluate.num_threads = 1;
  double cost = 0.0;
  ceres::CRSMatrix jacobian;
  if (!problem.problem().Evaluate(evaluate, &cost, nullptr, nullptr, &jacobian)) return result;
  const int n = jacobian.num_rows, p = jacobian.num_cols;
  if (n <= p) return result;

  // JᵀJ from the sparse rows; the weak priors on dominance (fit_problem.h) are among the
  // rows, so a number the curves leave open is held by them rather than infinitely loose.
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(p, p);
  for (int r = 0; r < n; ++r) {
    for (int a = jacobian.rows[r]; a < jacobian.rows[r + 1]; ++a) {
      for (int b = a; b < jacobian.rows[r + 1]; ++b) {
        normal(jacobian.cols[a], jacobian.cols[b]) += jacobian.values[a] * jacobian.values[b];
      }
    }
  }
  normal = normal.selfadjointView<Eigen::Upper>();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
  if (eigen.info() != Eigen::Success) return result;
  const Eigen::VectorXd& lambda = eigen.eigenvalues();
  const double cutoff = 1e-12 * std::max(0.0, lambda.maxCoeff());
  // σ² from the same rows: 2·cost = Σr² over n rows and p numbers.
  const double variance = 2.0 * cost / static_cast<double>(n - p);

  std::map<const double*, int> column;
  int offset = 0;
  for (double* block : problem.free_blocks()) {
    column[block] = offset;
    offset += problem.problem().ParameterBlockSize(block);
  }
  // The inverse's diagonal. A number with a share in a direction the curves do not bend
  // at all is not determined: its error is unbounded, reported as NaN.
  auto standard_error = [&](int j) {
    double inverse = 0.0, unbent = 0.0;
    for (int k = 0; k < p; ++k) {
      const double weight = eigen.eigenvectors()(j, k);
      if (lambda[k] > cutoff) {
        inverse += weight * weight / lambda[k];
      } else {
        unbent += weight * weight;
      }
    }
    return unbent < 1e-6 ? std::sqrt(variance * inverse) : std::numeric_limits<double>::quiet_NaN();
  };
  for (auto& [viseme, per_parameter] : errors) {
    for (size_t q = 0; q < per_parameter.size(); ++q) {
      const auto found = column.find(blocks->Viseme(viseme, q));
      if (found != column.end()) per_parameter[q] = standard_error(found->second + kTarget);
    }
  }
  const auto c = column.find(blocks->ExponentC());
  if (c != column.end()) result.exponent_c_se = standard_error(c->second);
  return result;
}

}  // namespace dvm::fit
