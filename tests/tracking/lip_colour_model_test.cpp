#include "tracking/lip_colour_model.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

namespace dvm::tracking {
namespace {

// `count` BGR rows of `mean` shaded by up to ±`shade` (as light falls on a lip), plus a
// little noise in a fixed pattern.
cv::Mat Shaded(const cv::Vec3d& mean, int count, double shade) {
  cv::Mat rows(count, 3, CV_64F);
  for (int r = 0; r < count; ++r) {
    const double f = 1.0 + shade * ((r % 9) - 4) / 4.0;
    for (int k = 0; k < 3; ++k) rows.at<double>(r, k) = f * mean[k] + (((r + 2 * k) % 5) - 2);
  }
  return rows;
}

// The photo render's lips and skin (BGR), and a dark, greyish mouth interior.
const cv::Vec3d kLip(60, 69, 156), kSkin(97, 122, 204), kInterior(30, 40, 50), kDeep(24, 32, 40);

ColourSamples Samples(bool open) {
  ColourSamples samples;
  samples.lip = Shaded(kLip, 60, 0.2);
  samples.upper_lip_rows = 30;
  samples.skin = Shaded(kSkin, 80, 0.2);
  samples.interior = open ? Shaded(kInterior, 40, 0.1) : cv::Mat(0, 3, CV_64F);
  return samples;
}

double MapScore(const LipColourModel& colours, const cv::Vec3d& bgr) {
  const cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  cv::Mat s, upper, lower;
  colours.Score(pixel, &s, &upper, &lower);
  return s.at<float>(0, 0);
}

// Shading turns the discriminant away from brightness, so it scores dark colours by their
// hue alone, here on the skin's side. Once an open mouth has shown the dark level, colours
// that dark count as lip; before, that level is a guess and the discriminant stands.
TEST(LipColourModel, FarDarkerThanTheLipsScoresAsLipOnceTheInteriorIsSeen) {
  LipColourModel closed;
  ASSERT_TRUE(closed.Learn(Samples(false), 1.0));
  EXPECT_LT(closed.LipScore(kInterior), -0.5);
  EXPECT_LT(closed.LipScore(kDeep), -0.5);
  LipColourModel open;
  ASSERT_TRUE(open.Learn(Samples(true), 1.0));
  EXPECT_NEAR(open.LipScore(kDeep), 1.0, 1e-9);
  EXPECT_GT(open.LipScore(kInterior), 0.5);
  for (const cv::Vec3d& c : {kLip, kSkin}) EXPECT_NEAR(open.LipScore(c), closed.LipScore(c), 1e-9);
  for (const LipColourModel* colours : {&closed, &open}) {
    for (const cv::Vec3d& c : {kLip, kSkin, kInterior, kDeep}) {
      EXPECT_NEAR(MapScore(*colours, c), colours->LipScore(c), 1e-4);
    }
  }
}

// A start that took a parted mouth's dark gap for lip (pale lips, as on the faces clips)
// teaches "lip" a dark red, and then the gap is not darker than the lips: the interior's
// dark branch alone (from a level guessed below that "lip") scored a pixel at a quarter of
// the skin's luma 0.48–0.50 as interior, and the inner contour stayed shut. Darker than 0.3
// of the skin's luma is interior whatever the lips taught, and a real lip (0.65 of this
// skin's luma; the darkest on GRID and the faces 0.54) is not lifted by it.
TEST(LipColourModel, FarDarkerThanTheSkinIsInteriorWhateverTheLipsTaught) {
  const cv::Vec3d gap_as_lip(50, 45, 95), gap(30, 26, 56);
  ASSERT_LT(Luma(gap), 0.3 * Luma(kSkin));
  ColourSamples locked;
  locked.lip = Shaded(gap_as_lip, 60, 0.2);
  locked.upper_lip_rows = 30;
  locked.skin = Shaded(kSkin, 80, 0.2);
  locked.interior = cv::Mat(0, 3, CV_64F);
  LipColourModel colours;
  ASSERT_TRUE(colours.Learn(locked, 1.0));
  for (LipColourModel::Side side : {LipColourModel::Side::kUpper, LipColourModel::Side::kLower}) {
    EXPECT_GE(colours.InteriorScore(gap, side), 1.0);
  }
  LipColourModel lips;
  ASSERT_TRUE(lips.Learn(Samples(false), 1.0));
  for (LipColourModel::Side side : {LipColourModel::Side::kUpper, LipColourModel::Side::kLower}) {
    EXPECT_LT(lips.InteriorScore(kLip, side), -0.8);
  }
  // The score maps the fitter reads say the same.
  cv::Mat pixels(1, 2, CV_8UC3);
  pixels.at<cv::Vec3b>(0, 0) = gap;
  pixels.at<cv::Vec3b>(0, 1) = kLip;
  cv::Mat s, upper, lower;
  colours.Score(pixels, &s, &upper, &lower);
  EXPECT_NEAR(upper.at<float>(0, 0), colours.InteriorScore(gap, LipColourModel::Side::kUpper), 1e-4);
  EXPECT_NEAR(lower.at<float>(0, 0), colours.InteriorScore(gap, LipColourModel::Side::kLower), 1e-4);
  lips.Score(pixels, &s, &upper, &lower);
  EXPECT_NEAR(upper.at<float>(0, 1), lips.InteriorScore(kLip, LipColourModel::Side::kUpper), 1e-4);
}

}  // namespace
}  // namespace dvm::tracking
