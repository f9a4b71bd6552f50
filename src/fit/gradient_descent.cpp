#include "fit/gradient_descent.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace dvm::fit {
namespace {

class FreeVector {
 public:
  FreeVector(ceres::Problem* problem, const std::vector<double*>& blocks)
      : problem_(problem), blocks_(blocks) {
    for (double* b : blocks_) {
      const int size = problem_->ParameterBlockSize(b);
      for (int i = 0; i < size; ++i) {
        lower_.push_back(problem_->GetParameterLowerBound(b, i));
        upper_.push_back(problem_->GetParameterUpperBound(b, i));
      }
    }
  }

  std::vector<double> Get() const {
    std::vector<double> x;
    x.reserve(lower_.size());
    for (double* b : blocks_) x.insert(x.end(), b, b + problem_->ParameterBlockSize(b));
    return x;
  }

  void Set(const std::vector<double>& x) const {
    size_t k = 0;
    for (double* b : blocks_) {
      const int size = problem_->ParameterBlockSize(b);
      std::copy(x.begin() + static_cast<long>(k), x.begin() + static_cast<long>(k) + size, b);
      k += static_cast<size_t>(size);
    }
  }

  double Project(size_t i, double v) const { return std::clamp(v, lower_[i], upper_[i]); }

  // Cost at x (written into the blocks) and, when asked, its gradient; false when a cost
  // function failed there.
  bool Evaluate(const std::vector<double>& x, double* cost, std::vector<double>* gradient) const {
    Set(x);
    ceres::Problem::EvaluateOptions options;
    options.parameter_blocks = blocks_;
    options.num_threads = 1;
    return problem_->Evaluate(options, cost, nullptr, gradient, nullptr) && std::isfinite(*cost);
  }

 private:
  ceres::Problem* problem_;
  std::vector<double*> blocks_;
  std::vector<double> lower_, upper_;
};

}  // namespace

SolveReport SolveWithGradientDescent(FitProblem* problem, const GradientDescentOptions& options) {
  SolveReport report;
  if (problem->Empty()) return report;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  const FreeVector free(&problem->problem(), problem->free_blocks());
  std::vector<double> x = free.Get();
  double cost = 0.0;
  std::vector<double> gradient;
  if (!free.Evaluate(x, &cost, &gradient)) {
    report.message = "the cost cannot be evaluated at the start";
    return report;
  }
  report.initial_cost = cost;
  report.trace_seconds.push_back(elapsed());
  report.trace_cost.push_back(cost);
  double largest = 0.0;
  for (double g : gradient) largest = std::max(largest, std::fabs(g));
  // The first trial step moves the steepest coordinate by 0.1.
  double step = largest > 0.0 ? 0.1 / largest : 1.0;

  std::vector<double> trial(x.size());
  std::vector<double> trial_gradient;
  report.message = "iteration limit";
  while (report.iterations < options.max_iterations) {
    if (elapsed() > options.max_seconds) {
      report.message = "time limit";
      break;
    }
    bool accepted = false;
    double trial_cost = 0.0;
    for (int halvings = 0; halvings < 60 && !accepted; ++halvings) {
      double decrease = 0.0;  // gᵀ(x − x') for the Armijo test
      for (size_t i = 0; i < x.size(); ++i) {
        trial[i] = free.Project(i, x[i] - step * gradient[i]);
        decrease += gradient[i] * (x[i] - trial[i]);
      }
      if (decrease <= 0.0) break;  // projected gradient is zero: a bound-constrained minimum
      if (free.Evaluate(trial, &trial_cost, nullptr) && trial_cost <= cost - 1e-4 * decrease) {
        accepted = true;
      } else {
        step *= 0.5;
      }
    }
    if (!accepted) {
      report.message = "no descent step left";
      break;
    }
    const double fall = cost - trial_cost;
    x.swap(trial);
    free.Evaluate(x, &cost, &gradient);
    ++report.iterations;
    step *= 2.0;
    report.trace_seconds.push_back(elapsed());
    report.trace_cost.push_back(cost);
    if (options.trace) options.trace(report.trace_seconds.back(), cost);
    if (fall <= options.function_tolerance * std::max(cost, 1e-300)) {
      report.message = "function tolerance";
      break;
    }
  }
  free.Set(x);
  report.final_cost = cost;
  report.seconds = elapsed();
  return report;
}

}  // namespace dvm::fit
