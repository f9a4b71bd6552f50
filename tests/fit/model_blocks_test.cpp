#include "fit/model_blocks.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvm::fit {
namespace {

TEST(ModelBlocks, RoundTripsTheModelThroughDecaysAtTheReference) {
  model::VisemeModel m = model::DefaultModel();
  m.exponent_c = 1.2;
  m.visemes["a"].parameters["width"] = {1.5, 0.011, 0.017, -8.0, 0.93};
  m.closure[0].window_ms = 37.0;
  ModelBlocks blocks(m);
  const double* a = blocks.Viseme("a", 0);
  EXPECT_DOUBLE_EQ(a[kAlpha], 1.5);
  EXPECT_NEAR(a[kDecayBefore], 0.011 * std::pow(100.0, 1.2), 1e-12);
  EXPECT_EQ(a[kTarget], 0.93);
  EXPECT_EQ(blocks.Closure("b", 1)[kWindow], 37.0);
  EXPECT_EQ(blocks.Closure("a", 1), nullptr);

  const model::VisemeModel back = blocks.ToModel();
  for (const auto& [name, entry] : m.visemes) {
    for (const auto& [p, d] : entry.parameters) {
      const model::Dominance& b = back.visemes.at(name).parameters.at(p);
      EXPECT_NEAR(b.theta_before, d.theta_before, 1e-15) << name << "." << p;
      EXPECT_NEAR(b.theta_after, d.theta_after, 1e-15);
      EXPECT_EQ(b.alpha, d.alpha);
      EXPECT_EQ(b.target, d.target);
    }
  }
  EXPECT_NEAR(back.silence.at("opening").left.theta, m.silence.at("opening").left.theta, 1e-15);
}

TEST(ModelBlocks, ChangingCKeepsTheDecayAtTheReferenceDistance) {
  ModelBlocks blocks(model::DefaultModel());
  *blocks.ExponentC() = 1.3;
  const model::VisemeModel m = blocks.ToModel();
  const model::Dominance& a = m.visemes.at("a").parameters.at("width");
  // θ·100^c is what the block holds: 0.025·100 at c = 1.
  EXPECT_NEAR(a.theta_before * std::pow(100.0, 1.3), 2.5, 1e-12);
}

TEST(ModelBlocks, RejectsAnInvalidModelAndAnUnknownViseme) {
  model::VisemeModel bad = model::DefaultModel();
  bad.exponent_c = -1.0;
  EXPECT_THROW(ModelBlocks{bad}, std::invalid_argument);
  ModelBlocks blocks(model::DefaultModel());
  EXPECT_THROW(blocks.Viseme("zz", 0), std::invalid_argument);
}

TEST(ModelBlocks, BoundsKeepMagnitudesDecaysAndWindowsPositive) {
  const BlockBounds v = VisemeBounds(-0.1, 1.5);
  EXPECT_GT(v.lower[kAlpha], 0.0);
  EXPECT_GT(v.lower[kDecayBefore], 0.0);
  EXPECT_GT(v.lower[kDecayAfter], 0.0);
  EXPECT_EQ(v.lower[kTarget], -0.1);
  EXPECT_EQ(v.upper[kTarget], 1.5);
  EXPECT_GT(ClosureBounds().lower[kWindow], 0.0);
  EXPECT_GT(ExponentBounds().lower[0], 0.0);
  EXPECT_GT(SilenceBounds().lower[kRightAlpha], 0.0);
  EXPECT_GT(AnchorBounds().lower[0], 0.0);
}

}  // namespace
}  // namespace dvm::fit
