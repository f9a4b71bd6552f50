// The cost functor against Ceres' GradientChecker (automatic against numeric derivatives)
// and against the double-precision synthesis it must agree with.
#include "fit/curve_cost.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "fit/model_blocks.h"
#include "model/synthesis.h"

namespace dvm::fit {
namespace {

struct Fixture {
  model::VisemeModel m = model::DefaultModel();
  model::Timeline timeline{{}, {{300, 360, "b"}, {360, 560, "a"}, {800, 860, "x"}, {860, 990, "i"}}};
  std::vector<double> times;
  std::unique_ptr<ModelBlocks> blocks;
  model::CompiledUtterance compiled;

  Fixture() {
    m.exponent_c = 1.17;
    m.visemes["a"].parameters["opening"] = {1.3, 0.012, 0.02, 11.0, 0.47};
    m.visemes["b"].parameters["opening"] = {0.8, 0.03, 0.025, 4.0, 0.01};
    m.silence["opening"].right.alpha = 0.7;
    // Frames 40 ms apart, offset so that none falls exactly on a peak or window edge.
    for (double t = 3.7; t < 1400; t += 40.0) times.push_back(t);
    blocks = std::make_unique<ModelBlocks>(m);
    compiled = model::CompileUtterance(m, timeline);
  }

  // Blocks in CurveCost order for parameter p.
  std::vector<double*> Blocks(size_t p) {
    std::vector<double*> out, closures;
    for (const std::string& v : compiled.slot_visemes) {
      out.push_back(blocks->Viseme(v, p));
      if (double* c = blocks->Closure(v, p)) closures.push_back(c);
    }
    out.insert(out.end(), closures.begin(), closures.end());
    out.push_back(blocks->Silence(p));
    out.push_back(blocks->SilenceAnchor(p));
    out.push_back(blocks->ExponentC());
    return out;
  }

  std::unique_ptr<ceres::CostFunction> Cost(size_t p, const std::vector<double>& observed) {
    std::vector<bool> closure;
    for (const std::string& v : compiled.slot_visemes) closure.push_back(blocks->Closure(v, p) != nullptr);
    auto layout = std::make_shared<const model::UtteranceLayout>(compiled.layout);
    return std::unique_ptr<ceres::CostFunction>(CurveCost::Create({layout, closure, times, observed}));
  }
};

TEST(CurveCost, ResidualsAreTheSynthesisMinusTheObservations) {
  Fixture f;
  const model::Curves curves = model::Synthesize(f.m, f.timeline, f.times);
  for (size_t p = 0; p < f.m.parameters.size(); ++p) {
    std::vector<double> observed(f.times.size());
    for (size_t i = 0; i < observed.size(); ++i) observed[i] = 0.01 * static_cast<double>(i % 7);
    auto cost = f.Cost(p, observed);
    std::vector<double> residuals(f.times.size());
    ASSERT_TRUE(cost->Evaluate(f.Blocks(p).data(), residuals.data(), nullptr));
    for (size_t i = 0; i < residuals.size(); ++i) {
      EXPECT_NEAR(residuals[i], curves.values[p][i] - observed[i], 1e-12) << f.m.parameters[p] << " at " << f.times[i];
    }
  }
}

TEST(CurveCost, JacobianAgreesWithNumericDerivativesIncludingTheClosureRule) {
  Fixture f;
  // GradientChecker differentiates numerically by Ridders' method, whose first step is by
  // default 1% of each coordinate: wide enough to step over the kinks the model really
  // has (the pause is the min of two silence terms, and one frame lies 3.7 ms from the
  // left-silence centre, where |τ|^c is not twice differentiable), which spoils the
  // extrapolation. Start at 0.01%, still far above rounding.
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-4;
  for (size_t p = 0; p < f.m.parameters.size(); ++p) {
    auto cost = f.Cost(p, std::vector<double>(f.times.size(), 0.2));
    ceres::GradientChecker checker(cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
                                   options);
    ceres::GradientChecker::ProbeResults results;
    checker.Probe(f.Blocks(p).data(), 1e-6, &results);
    ASSERT_TRUE(results.return_value);
    // Probe's own verdict is relative error only, which flags entries of 1e-15 that are
    // zero to within rounding; judge with an absolute floor instead.
    for (size_t b = 0; b < results.jacobians.size(); ++b) {
      const auto& user = results.jacobians[b];
      const auto& numeric = results.numeric_jacobians[b];
      for (int row = 0; row < user.rows(); ++row) {
        for (int col = 0; col < user.cols(); ++col) {
          const double n = numeric(row, col);
          EXPECT_NEAR(user(row, col), n, 1e-6 * std::fabs(n) + 1e-9)
              << f.m.parameters[p] << " block " << b << " residual " << row << " coordinate " << col;
        }
      }
      // Every block moves some residual.
      EXPECT_GT(user.norm(), 1e-6) << f.m.parameters[p] << " block " << b;
    }
  }
}

TEST(CurveCost, DerivativesAreFiniteWhenAFrameFallsOnAPeak) {
  Fixture f;
  // a's opening peak: centre 460 + offset 11 ms.
  f.times = {471.0};
  auto cost = f.Cost(1, {0.4});
  std::vector<double*> blocks = f.Blocks(1);
  double residual = 0.0;
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  for (int32_t size : cost->parameter_block_sizes()) {
    storage.emplace_back(static_cast<size_t>(size), 0.0);
    jacobians.push_back(storage.back().data());
  }
  ASSERT_TRUE(cost->Evaluate(blocks.data(), &residual, jacobians.data()));
  for (const auto& j : storage) {
    for (double d : j) EXPECT_TRUE(std::isfinite(d));
  }
}

TEST(BlockPrior, IsWeightedLogRatioOrDifferenceWithExactDerivatives) {
  double block[kVisemeBlockSize] = {2.0, 1.0, 3.0, -20.0, 0.5};
  const BlockPrior prior(kVisemeBlockSize, {{kAlpha, true, 0.5, 0.1},
                                            {kDecayAfter, true, 1.5, 0.2},
                                            {kOffset, false, 5.0, 0.01}});
  EXPECT_EQ(prior.num_residuals(), 3);
  double residuals[3];
  double jacobian[3 * kVisemeBlockSize];
  double* jacobians[] = {jacobian};
  const double* parameters[] = {block};
  ASSERT_TRUE(prior.Evaluate(parameters, residuals, jacobians));
  EXPECT_NEAR(residuals[0], 0.1 * std::log(4.0), 1e-15);
  EXPECT_NEAR(residuals[1], 0.2 * std::log(2.0), 1e-15);
  EXPECT_NEAR(residuals[2], 0.01 * -25.0, 1e-15);
  // Against central differences.
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < kVisemeBlockSize; ++col) {
      double up[kVisemeBlockSize], down[kVisemeBlockSize];
      std::copy(block, block + kVisemeBlockSize, up);
      std::copy(block, block + kVisemeBlockSize, down);
      up[col] += 1e-6;
      down[col] -= 1e-6;
      double r_up[3], r_down[3];
      const double* pu[] = {up};
      const double* pd[] = {down};
      ASSERT_TRUE(prior.Evaluate(pu, r_up, nullptr));
      ASSERT_TRUE(prior.Evaluate(pd, r_down, nullptr));
      EXPECT_NEAR(jacobian[row * kVisemeBlockSize + col], (r_up[row] - r_down[row]) / 2e-6, 1e-8)
          << row << "," << col;
    }
  }
  // A magnitude at or below zero cannot be judged.
  block[kAlpha] = 0.0;
  EXPECT_FALSE(prior.Evaluate(parameters, residuals, nullptr));
}

}  // namespace
}  // namespace dvm::fit
