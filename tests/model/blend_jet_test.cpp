// The model code differentiated with ceres::Jet, as the fitter will use it.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/blend.h"
#include "model/synthesis.h"
#include "test_model_builders.h"

namespace dvm::model {
namespace {

constexpr int kDims = 6;  // α_a, θ_a, offset_a, target_a, c, θ_L
using Jet = ceres::Jet<double, kDims>;

// F(t) with the hand model, a chosen set of its numbers as Jets.
Jet Evaluate(const double x[kDims], double t_ms, const Timeline& timeline) {
  VisemeModel m = testing::HandModel();
  m.closure.push_back({"b", "opening", 30.0, 40.0});
  const CompiledUtterance c = CompileUtterance(m, timeline);
  const ParameterTerms<double> plain = TermsForParameter(m, c.slot_visemes, "opening");

  ParameterTerms<Jet> terms;
  auto lift = [](double v) { return Jet(v); };
  for (size_t k = 0; k < plain.visemes.size(); ++k) {
    const auto& v = plain.visemes[k];
    VisemeTerms<Jet> j{lift(v.log_alpha), lift(v.theta_before), lift(v.theta_after),
                       lift(v.offset_ms), lift(v.target), v.has_closure,
                       lift(v.closure_ratio), lift(v.closure_window_ms)};
    if (c.slot_visemes[k] == "a") {
      j.log_alpha = log(Jet(x[0], 0));
      j.theta_before = Jet(x[1], 1);
      j.theta_after = Jet(x[1], 1);
      j.offset_ms = Jet(x[2], 2);
      j.target = Jet(x[3], 3);
    }
    terms.visemes.push_back(j);
  }
  const auto& s = plain.silence;
  terms.silence = {lift(s.target), lift(s.left_log_alpha), Jet(x[5], 5), lift(s.left_offset_ms),
                   lift(s.right_log_alpha), lift(s.right_theta), lift(s.right_offset_ms)};
  terms.exponent_c = Jet(x[4], 4);
  Blender<Jet> blend(c.layout, terms);
  return blend.At(t_ms);
}

double Value(const double x[kDims], double t_ms, const Timeline& timeline) {
  return Evaluate(x, t_ms, timeline).a;
}

void ExpectJetMatchesFiniteDifferences(double t_ms, const Timeline& timeline) {
  const double x[kDims] = {1.3, 0.03, 7.0, 0.45, 1.1, 0.02};
  const Jet f = Evaluate(x, t_ms, timeline);
  ASSERT_TRUE(std::isfinite(f.a));
  for (int k = 0; k < kDims; ++k) {
    ASSERT_TRUE(std::isfinite(f.v[k])) << "d/dx" << k << " at t = " << t_ms;
    double xp[kDims], xm[kDims];
    std::copy(x, x + kDims, xp);
    std::copy(x, x + kDims, xm);
    const double h = 1e-6 * std::max(1.0, std::abs(x[k]));
    xp[k] += h;
    xm[k] -= h;
    const double numeric = (Value(xp, t_ms, timeline) - Value(xm, t_ms, timeline)) / (2 * h);
    EXPECT_NEAR(f.v[k], numeric, 1e-6 * std::max(1.0, std::abs(numeric)))
        << "d/dx" << k << " at t = " << t_ms;
  }
}

TEST(BlendJet, DerivativesMatchFiniteDifferences) {
  const Timeline t{{}, {{100, 160, "b"}, {160, 400, "a"}, {520, 600, "i"}, {600, 700, "a"}}};
  for (double t_ms : {0.0, 133.0, 150.0, 250.0, 311.0, 460.0, 650.0, 900.0}) {
    ExpectJetMatchesFiniteDifferences(t_ms, t);
  }
}

TEST(BlendJet, DerivativeAtThePeakIsFinite) {
  // a's peak is at centre 280 + offset 7 = 287: τ = 0 exactly.
  const Timeline t{{}, {{160, 400, "a"}}};
  const double x[kDims] = {1.3, 0.03, 7.0, 0.45, 1.1, 0.02};
  const Jet f = Evaluate(x, 287.0, t);
  ASSERT_TRUE(std::isfinite(f.a));
  for (int k = 0; k < kDims; ++k) EXPECT_TRUE(std::isfinite(f.v[k])) << "d/dx" << k;
  // |τ|^c itself: zero value and zero derivative at τ = 0, for c below, at and above 1.
  for (double c : {0.7, 1.0, 1.4}) {
    const Jet p = PowAbs(Jet(0.0, 0), Jet(c, 1));
    EXPECT_EQ(p.a, 0.0);
    EXPECT_EQ(p.v[0], 0.0);
    EXPECT_EQ(p.v[1], 0.0);
  }
}

TEST(BlendJet, JetValueEqualsDoubleValue) {
  const Timeline t{{}, {{100, 160, "b"}, {160, 400, "a"}}};
  VisemeModel m = testing::HandModel();
  m.closure.push_back({"b", "opening", 30.0, 40.0});
  m.exponent_c = 1.1;
  m.visemes["a"].parameters["opening"] = {1.3, 0.03, 0.03, 7.0, 0.45};
  const double x[kDims] = {1.3, 0.03, 7.0, 0.45, 1.1, 0.02};
  for (double t_ms : {50.0, 130.0, 287.0, 500.0}) {
    EXPECT_NEAR(Value(x, t_ms, t), testing::Synth1(m, t, t_ms), 1e-14);
  }
}

}  // namespace
}  // namespace dvm::model
