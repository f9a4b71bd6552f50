#pragma once
// The cost functor of the fit: residuals F_p(t_i) − y_i of one mouth parameter over some
// valid frames of one recording, F_p being the model's blend (model/blend.h, paper eq.
// 1–7) of that recording's phones. In the shape of Ceres' examples/curve_fitting.cc:
// const observation members, a templated operator(), a static Create().
//
// Parameter blocks, in this order (sizes and meanings in model_blocks.h):
//   one viseme block per slot of the layout (5 each),
//   one closure block per slot that has a closure rule on this parameter (2 each),
//   the parameter's silence block (6), its silence anchor α_L (1), the exponent c (1).
//
//   dvm::fit::CurveObservations obs{layout, slot_closure, times_ms, values_mw};
//   problem.AddResidualBlock(dvm::fit::CurveCost::Create(obs), nullptr, blocks);

#include <ceres/cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "fit/model_blocks.h"
#include "model/blend.h"

namespace dvm::fit {

struct CurveObservations {
  std::shared_ptr<const model::UtteranceLayout> layout;  // shared by a recording's parameters
  std::vector<bool> slot_closure;  // by slot: a closure rule applies on this parameter
  std::vector<double> times_ms;    // non-decreasing
  std::vector<double> values_mw;   // the tracked parameter at those times
};

class CurveCost {
 public:
  // Jet width of each automatic-differentiation pass (DynamicAutoDiffCostFunction).
  static constexpr int kStride = 8;

  explicit CurveCost(CurveObservations observations)
      : obs_(std::move(observations)), closure_count_(CountClosures(obs_.slot_closure)) {}

  template <typename T>
  bool operator()(T const* const* blocks, T* residuals) const {
    using std::exp;
    using std::log;
    const size_t slots = obs_.slot_closure.size();
    const T c = blocks[slots + closure_count_ + 2][0];
    // θ = φ · τ_ref^(−c) (model_blocks.h).
    const T theta_per_decay = exp(-c * std::log(kDecayReferenceMs));
    model::ParameterTerms<T> terms;
    terms.visemes.resize(slots);
    size_t closure_block = slots;
    for (size_t k = 0; k < slots; ++k) {
      const T* b = blocks[k];
      model::VisemeTerms<T>& v = terms.visemes[k];
      v.log_alpha = log(b[kAlpha]);
      v.theta_before = b[kDecayBefore] * theta_per_decay;
      v.theta_after = b[kDecayAfter] * theta_per_decay;
      v.offset_ms = b[kOffset];
      v.target = b[kTarget];
      if (obs_.slot_closure[k]) {
        const T* closure = blocks[closure_block++];
        v.has_closure = true;
        v.closure_ratio = closure[kRatio];
        v.closure_window_ms = closure[kWindow];
      }
    }
    const T* s = blocks[slots + closure_count_];
    const T* anchor = blocks[slots + closure_count_ + 1];
    terms.silence = {s[kSilenceTarget],     log(anchor[0]),
                     s[kLeftDecay] * theta_per_decay,  s[kLeftOffset],
                     log(s[kRightAlpha]),   s[kRightDecay] * theta_per_decay,
                     s[kRightOffset]};
    terms.exponent_c = c;

    model::Blender<T> blend(*obs_.layout, terms);
    for (size_t i = 0; i < obs_.times_ms.size(); ++i) {
      residuals[i] = blend.At(obs_.times_ms[i]) - T(obs_.values_mw[i]);
      if (!std::isfinite(model::ScalarPart(residuals[i]))) return false;
    }
    return true;
  }

  static ceres::CostFunction* Create(CurveObservations observations) {
    const size_t slots = observations.slot_closure.size();
    const int closures = CountClosures(observations.slot_closure);
    const auto residuals = static_cast<int>(observations.times_ms.size());
    auto* cost = new ceres::DynamicAutoDiffCostFunction<CurveCost, kStride>(
        new CurveCost(std::move(observations)));
    for (size_t k = 0; k < slots; ++k) cost->AddParameterBlock(kVisemeBlockSize);
    for (int k = 0; k < closures; ++k) cost->AddParameterBlock(kClosureBlockSize);
    cost->AddParameterBlock(kSilenceBlockSize);
    cost->AddParameterBlock(1);
    cost->AddParameterBlock(1);
    cost->SetNumResiduals(residuals);
    return cost;
  }

  const CurveObservations& observations() const { return obs_; }

 private:
  static int CountClosures(const std::vector<bool>& slot_closure) {
    int count = 0;
    for (bool c : slot_closure) count += c ? 1 : 0;
    return count;
  }

  const CurveObservations obs_;
  const int closure_count_;
};

// Weak priors that hold a free block near the start model where the data cannot see it.
// A viseme that hardly moves a parameter shows only the product α·(T − T_0) of that
// parameter; without a prior the solver may then drive α to zero, sharpen θ until the
// dominance sees no frame, or push the peak out of the phone, and the target — which no
// longer matters to the loss — runs off wherever the noise takes it. Per coordinate of
// the block the residual is
//   w · log(x / x_0)   for positive numbers (α, decays φ, closure C and W), or
//   w · (x − x_0)      for signed ones (offsets; w already divided by the scale).
// Where the data pin a number down these are negligible against the frames' residuals.
struct PriorTerm {
  int index = 0;           // coordinate within the block
  bool log_scale = true;   // log(x / x_0), else x − x_0
  double start = 1.0;      // x_0 (> 0 when log_scale)
  double weight = 0.0;     // w
};

class BlockPrior : public ceres::CostFunction {
 public:
  BlockPrior(int block_size, std::vector<PriorTerm> terms) : terms_(std::move(terms)) {
    mutable_parameter_block_sizes()->push_back(block_size);
    set_num_residuals(static_cast<int>(terms_.size()));
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const double* x = parameters[0];
    const int size = parameter_block_sizes()[0];
    for (size_t k = 0; k < terms_.size(); ++k) {
      const PriorTerm& t = terms_[k];
      const double v = x[t.index];
      if (t.log_scale && !(v > 0.0)) return false;
      residuals[k] = t.weight * (t.log_scale ? std::log(v / t.start) : v - t.start);
    }
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      double* j = jacobians[0];
      std::fill(j, j + terms_.size() * static_cast<size_t>(size), 0.0);
      for (size_t k = 0; k < terms_.size(); ++k) {
        const PriorTerm& t = terms_[k];
        j[k * static_cast<size_t>(size) + static_cast<size_t>(t.index)] =
            t.log_scale ? t.weight / x[t.index] : t.weight;
      }
    }
    return true;
  }

  const std::vector<PriorTerm>& terms() const { return terms_; }

 private:
  const std::vector<PriorTerm> terms_;
};

}  // namespace dvm::fit
