#include "render/mouth_geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace dvm::render {
namespace {

bool InsidePolygon(const std::vector<Point2>& polygon, Point2 p) {
  bool inside = false;
  for (size_t k = 0, l = polygon.size() - 1; k < polygon.size(); l = k++) {
    const Point2& a = polygon[k];
    const Point2& b = polygon[l];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

// Shrinks a polygon a hair toward its centroid, so vertices shared with the outer polygon
// (the corners, the teeth's top edge) test as inside.
std::vector<Point2> Shrunk(const std::vector<Point2>& polygon, double amount) {
  Point2 c;
  for (const Point2& p : polygon) {
    c.x += p.x / polygon.size();
    c.y += p.y / polygon.size();
  }
  std::vector<Point2> out;
  for (const Point2& p : polygon) out.push_back({c.x + (p.x - c.x) * (1 - amount), c.y + (p.y - c.y) * (1 - amount)});
  return out;
}

TEST(MouthGeometry, MeasuredShapeEqualsRequestOverManyShapesPosesAndStyles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double width = 40.0 + 160.0 * unit(rng);
    const MouthShape shape{width, width * 0.45 * unit(rng), width * (0.1 + 0.12 * unit(rng)),
                           width * (0.12 + 0.3 * unit(rng))};
    const MouthPose pose{100.0 + 300.0 * unit(rng), 80.0 + 200.0 * unit(rng), -0.4 + 0.8 * unit(rng)};
    MouthStyle style;
    style.upper_skew = -0.05 + 0.1 * unit(rng);
    style.lower_skew = -0.04 + 0.08 * unit(rng);
    style.bow_rise = 0.1 + 0.2 * unit(rng);
    const MouthOutline outline = BuildMouthOutline(shape, pose, style);
    const MouthMeasurement m = MeasureMouth(outline);
    const MouthShape& want = outline.drawn;
    EXPECT_NEAR(m.shape.width_px, want.width_px, 1e-9);
    EXPECT_NEAR(m.shape.opening_px, want.opening_px, 1e-9);
    EXPECT_NEAR(m.shape.upper_px, want.upper_px, 1e-9);
    EXPECT_NEAR(m.shape.lower_px, want.lower_px, 1e-9);
    EXPECT_NEAR(m.pose.centre_x_px, pose.centre_x_px, 1e-9);
    EXPECT_NEAR(m.pose.centre_y_px, pose.centre_y_px, 1e-9);
    EXPECT_NEAR(m.pose.angle_rad, pose.angle_rad, 1e-12);
    if (!outline.clamped) {
      EXPECT_NEAR(m.shape.opening_px, shape.opening_px, 1e-9);
      EXPECT_NEAR(m.shape.upper_px, shape.upper_px, 1e-9);
    }
  }
}

TEST(MouthGeometry, InnerContourAndTeethStayInsideTheLips) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const MouthShape shape{120.0, 60.0 * unit(rng), 14.0 + 12.0 * unit(rng), 16.0 + 36.0 * unit(rng)};
    MouthStyle style;
    style.upper_skew = -0.05 + 0.1 * unit(rng);
    style.lower_skew = -0.04 + 0.08 * unit(rng);
    const MouthOutline outline = BuildMouthOutline(shape, {200.0, 150.0, 0.3 * (unit(rng) - 0.5)}, style);
    const auto outer = OuterPolygon(outline);
    const auto inner = InnerPolygon(outline);
    for (const Point2& p : Shrunk(inner, 1e-4)) ASSERT_TRUE(InsidePolygon(outer, p)) << "trial " << trial;
    // Any point in the teeth is in the opening, any point in the opening is in the lips.
    for (int k = 0; k < 2000; ++k) {
      const Point2 p{130.0 + 140.0 * unit(rng), 90.0 + 120.0 * unit(rng)};
      if (!outline.teeth.empty() && InsidePolygon(outline.teeth, p)) {
        ASSERT_TRUE(InsidePolygon(inner, p)) << "trial " << trial;
      }
      if (InsidePolygon(inner, p)) {
        ASSERT_TRUE(InsidePolygon(outer, p)) << "trial " << trial;
      }
    }
  }
}

TEST(MouthGeometry, UpperLipHasACupidsBowAndCornersDiffer) {
  MouthStyle style;
  style.upper_skew = 0.04;
  const MouthShape shape{120.0, 10.0, 16.0, 20.0};
  const MouthOutline o = BuildMouthOutline(shape, {0.0, 0.0, 0.0}, style);
  // Image y is down: heights above the corner line are −y.
  double peak_left = 0.0, peak_right = 0.0;
  const size_t middle = static_cast<size_t>(style.samples_per_half);
  for (size_t k = 0; k < o.outer_upper.size(); ++k) {
    const double h = -o.outer_upper[k].y;
    if (k < middle) peak_left = std::max(peak_left, h);
    if (k > middle) peak_right = std::max(peak_right, h);
  }
  EXPECT_NEAR(-o.outer_upper[middle].y, 16.0, 1e-12);
  EXPECT_GT(peak_left, 16.0 * 1.05);   // the bow rises either side of the central dip
  EXPECT_GT(peak_right, 16.0 * 1.05);
  EXPECT_GT(std::abs(peak_right - peak_left), 0.2);  // and the two sides are not mirror images
}

TEST(MouthGeometry, TooLargeOpeningIsClampedAndTheTruthSaysSo) {
  const MouthShape shape{100.0, 60.0, 15.0, 30.0};  // would need lips of negative thickness
  const MouthOutline o = BuildMouthOutline(shape, {50.0, 50.0, 0.0}, MouthStyle{});
  EXPECT_TRUE(o.clamped);
  const MouthMeasurement m = MeasureMouth(o);
  EXPECT_LT(m.shape.opening_px, 45.0 - 2 * 0.025 * 100.0 + 1e-9);
  EXPECT_NEAR(m.shape.opening_px, o.drawn.opening_px, 1e-9);
  EXPECT_FALSE(BuildMouthOutline({100.0, 10.0, 15.0, 30.0}, {50.0, 50.0, 0.0}, MouthStyle{}).clamped);
}

TEST(MouthGeometry, ClosedMouthHasNoOpeningAndNoTeeth) {
  const MouthOutline o = BuildMouthOutline({100.0, 0.0, 12.0, 14.0}, {50.0, 50.0, 0.1}, MouthStyle{});
  EXPECT_NEAR(MeasureMouth(o).shape.opening_px, 0.0, 1e-12);
  EXPECT_TRUE(o.teeth.empty());
}

TEST(MouthGeometry, NonFiniteInputIsRejected) {
  EXPECT_THROW(BuildMouthOutline({NAN, 0.0, 12.0, 14.0}, {}, MouthStyle{}), std::invalid_argument);
  MouthStyle bad;
  bad.upper_lip_share = 1.5;
  EXPECT_THROW(BuildMouthOutline({100.0, 0.0, 12.0, 14.0}, {}, bad), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::render
