#include "tracking/lip_template.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvm::tracking {
namespace {

LipTemplate Example() {
  LipTemplate lips;
  lips.centre_x_px = 100.0;
  lips.centre_y_px = 80.0;
  lips.angle_rad = 0.1;
  lips.half_width_px = 30.0;
  lips.outer_upper_px = 9.0;
  lips.outer_lower_px = 12.0;
  lips.inner_upper_px = 2.0;
  lips.inner_lower_px = 5.0;
  lips.inner_half_width_px = 24.0;
  lips.upper_quartic = 0.1;
  lips.lower_quartic = -0.2;
  lips.inner_quartic = 0.05;
  lips.bow = 0.4;
  lips.skew = 0.1;
  return lips;
}

TEST(LipTemplate, MidpointsCarryTheStatedHeightsWhateverTheShapeTerms) {
  const LipTemplate lips = Example();
  EXPECT_DOUBLE_EQ(ContourV(lips, Contour::kOuterUpper, 0.0), -9.0);
  EXPECT_DOUBLE_EQ(ContourV(lips, Contour::kOuterLower, 0.0), 12.0);
  EXPECT_DOUBLE_EQ(ContourV(lips, Contour::kInnerUpper, 0.0), -2.0);
  EXPECT_DOUBLE_EQ(ContourV(lips, Contour::kInnerLower, 0.0), 5.0);
  const MouthMeasures m = Measure(lips);
  EXPECT_DOUBLE_EQ(m.width_px, 60.0);
  EXPECT_DOUBLE_EQ(m.opening_px, 7.0);
  EXPECT_DOUBLE_EQ(m.upper_px, 9.0);
  EXPECT_DOUBLE_EQ(m.lower_px, 12.0);
}

TEST(LipTemplate, ContoursMeetAtTheCorners) {
  const LipTemplate lips = Example();
  for (Contour c : {Contour::kOuterUpper, Contour::kOuterLower}) {
    EXPECT_NEAR(ContourV(lips, c, 30.0), 0.0, 1e-12);
    EXPECT_NEAR(ContourV(lips, c, -30.0), 0.0, 1e-12);
    EXPECT_GT(std::abs(ContourV(lips, c, 29.0)), 0.0);
  }
  EXPECT_EQ(ContourV(lips, Contour::kInnerLower, 25.0), 0.0);  // beyond the inner corner
}

TEST(LipTemplate, BowLiftsThePeaksAboveTheDip) {
  const double without = OuterShape(0.35, 0.0, 0.0, 0.0, 0.0);
  const double with = OuterShape(0.35, 0.0, 0.5, 0.0, 0.0);
  EXPECT_GT(with, without);
  EXPECT_GT(with, 1.0);  // a peak higher than the midpoint: the dip of a Cupid's bow
}

TEST(LipTemplate, ClosedLipsHaveZeroOpeningEvenWithTheSeamOffTheCornerLine) {
  LipTemplate lips = Example();
  lips.inner_upper_px = -1.5;
  lips.inner_lower_px = 1.5;
  EXPECT_EQ(lips.opening_px(), 0.0);
  lips.inner_lower_px = 1.0;  // crossing contours read as closed, never negative
  EXPECT_EQ(lips.opening_px(), 0.0);
}

TEST(LipTemplate, LocalFrameRotatesWithTheCornerLine) {
  const LipTemplate lips = Example();
  const PointPx right = LocalToImage(lips, 30.0, 0.0);
  EXPECT_NEAR(right.x_px, 100.0 + 30.0 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(right.y_px, 80.0 + 30.0 * std::sin(0.1), 1e-12);  // positive angle: right corner lower
  const PointPx below = LocalToImage(lips, 0.0, 10.0);
  EXPECT_NEAR(below.x_px, 100.0 - 10.0 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(below.y_px, 80.0 + 10.0 * std::cos(0.1), 1e-12);
  const auto line = ContourPolyline(lips, Contour::kOuterLower, 9);
  ASSERT_EQ(line.size(), 9u);
  EXPECT_NEAR(line.front().x_px, LocalToImage(lips, -30.0, 0.0).x_px, 1e-9);
}

}  // namespace
}  // namespace dvm::tracking
