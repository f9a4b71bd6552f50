#include "tracking/mouth_finder.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "tracking/drawn_mouth.h"

namespace dvm::tracking {
namespace {

// Where no lip blob stands out (lips about as pale as the skin, as on the faces clips), the
// start is a guess from the face's proportions, and its lip samples span the middle of
// the mouth. A parted mouth's dark gap there is not lip: learned as lip, it made the lips
// "dark red", so that a pale lower lip scored as skin (on the faces clips the opening's
// correlation with 68-point landmarks was 0.27; 0.39 with the gap left out).
TEST(MouthFinder, GuessFromFaceLeavesAPartedMouthsGapOutOfTheLipColours) {
  testing::DrawnMouth mouth;
  mouth.centre_x_px = 120.0;
  mouth.centre_y_px = 160.0;
  mouth.width_px = 60.0;
  mouth.opening_px = 3.0;
  mouth.upper_px = 7.0;
  mouth.lower_px = 11.0;
  mouth.inner_upper_px = 0.5 * mouth.opening_px;
  mouth.inner_width_px = 46.0;
  testing::DrawOptions options;
  options.teeth_visible = false;
  options.noise_sigma = 2.0;
  cv::RNG rng(5);
  const cv::Mat frame = testing::DrawMouthFrame(mouth, options, cv::Size(240, 240), &rng);
  // The face box whose proportions put the guess on the drawn mouth.
  const int side = static_cast<int>(0.5 * mouth.width_px / 0.17);
  const cv::Rect face(static_cast<int>(mouth.centre_x_px) - side / 2,
                      static_cast<int>(mouth.centre_y_px - 0.8 * side), side, side);

  const MouthStart start = MouthFinder::GuessFromFace(frame, face);
  const cv::Mat& lip = start.samples.lip;
  ASSERT_GT(start.samples.upper_lip_rows, 12);
  ASSERT_GT(lip.rows - start.samples.upper_lip_rows, 12);
  // Nothing as dark as the gap: a quarter of the way from it to the lip at most (blurred
  // mixtures nearer the lip stay).
  const double dark = Luma(options.interior) + 0.25 * (Luma(options.lip) - Luma(options.interior));
  int gap_samples = 0;
  for (int r = 0; r < lip.rows; ++r) {
    if (Luma(cv::Vec3d(lip.at<double>(r, 0), lip.at<double>(r, 1), lip.at<double>(r, 2))) < dark) ++gap_samples;
  }
  EXPECT_EQ(gap_samples, 0) << "of " << lip.rows << " lip samples";
}

}  // namespace
}  // namespace dvm::tracking
