#include "tracking/overlay.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <opencv2/core.hpp>

namespace dvm::tracking {
namespace {

LipTemplate Lips() {
  LipTemplate lips;
  lips.centre_x_px = 100.0;
  lips.centre_y_px = 75.0;
  lips.half_width_px = 40.0;
  lips.inner_half_width_px = 36.0;
  lips.outer_upper_px = 10.0;
  lips.outer_lower_px = 16.0;
  return lips;
}

// What the overlay shows at the middle, 12 px below the corner line (brightest channel).
int AtTwelveBelow(const LipTemplate& lips, const MouthMeasures* measures) {
  cv::Mat bgr = cv::Mat::zeros(150, 200, CV_8UC3);
  DrawTemplate(lips, true, &bgr, measures);
  const cv::Vec3b p = bgr.at<cv::Vec3b>(87, 100);
  return std::min({p[0], p[1], p[2]});
}

// The lower reported above the template's lower contour (the lip's chroma edge over a
// shadow) is marked where it lies; a lower that is the template's own is not.
TEST(DrawTemplate, MarksALowerReportedAboveTheTemplatesLowerContour) {
  const LipTemplate lips = Lips();
  MouthMeasures measures = Measure(lips);
  EXPECT_EQ(AtTwelveBelow(lips, &measures), 0);
  EXPECT_EQ(AtTwelveBelow(lips, nullptr), 0);
  measures.lower_px = 12.0;
  EXPECT_GT(AtTwelveBelow(lips, &measures), 128);
}

}  // namespace
}  // namespace dvm::tracking
