#include "tracking/mouth_finder.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "media/video_reader.h"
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

// Copies of a finder (the starts of one video) share its last face: asked of the same
// pixels, a copy answers as the finder did; asked of other pixels (the frame moved 12 px
// right), it finds that frame's face, and the finder, asked of the first frame again,
// finds the first face again.
TEST(MouthFinder, CopiesShareTheLastFaceOnlyForTheSamePixels) {
  const std::filesystem::path clip = std::filesystem::path(DVM_SHARED_MEDIA) / "grid" / "lbax4n.mpg";
  if (!std::filesystem::exists(clip)) GTEST_SKIP() << "no shared media at " << clip;
  media::FrameSourceOptions options;
  options.format = media::PixelFormat::kGray8;
  auto source = media::OpenFrameSource(clip.string(), options);
  media::VideoFrame frame;
  ASSERT_TRUE(source->Next(&frame));
  const cv::Mat gray = cv::Mat(frame.height, frame.width, CV_8UC1, frame.pixels.data()).clone();
  cv::Mat moved;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 12, 0, 1, 0);
  cv::warpAffine(gray, moved, shift, gray.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);

  MouthFinder finder;
  const std::optional<cv::Rect> face = finder.FindFace(gray);
  ASSERT_TRUE(face);
  MouthFinder copy = finder;
  EXPECT_EQ(copy.FindFace(gray.clone()), face);
  const std::optional<cv::Rect> moved_face = copy.FindFace(moved);
  ASSERT_TRUE(moved_face);
  EXPECT_EQ(moved_face, MouthFinder().FindFace(moved));
  EXPECT_NEAR(moved_face->x, face->x + 12, 4);
  EXPECT_EQ(finder.FindFace(gray), face);
}

}  // namespace
}  // namespace dvm::tracking
