#include "tracking/template_fitter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "tracking/drawn_mouth.h"
#include "tracking/mouth_finder.h"

namespace dvm::tracking {
namespace {

using testing::DrawMouthFrame;
using testing::DrawnMouth;
using testing::DrawOptions;
using testing::DrawStyle;

DrawnMouth Mouth(double width, double opening) {
  DrawnMouth m;
  m.centre_x_px = 0.5 * 2.4 * width + 0.37;
  m.centre_y_px = 0.5 * 1.8 * width - 0.21;
  m.angle_rad = 0.03;
  m.width_px = width;
  m.opening_px = opening;
  m.upper_px = 0.09 * width + 0.35 * opening;
  m.lower_px = 0.12 * width + 0.65 * opening;
  m.inner_upper_px = 0.35 * opening;
  m.inner_width_px = 0.78 * width;
  return m;
}

// Starts as the tracker does on a first frame: the pseudo-hue blob in a region around the
// mouth, colours from the blob, then fits that relearn colours from the fit.
FitResult FitFromScratch(const cv::Mat& frame, const DrawnMouth& m) {
  const cv::Rect region = testing::MouthRoi({m.centre_x_px, m.centre_y_px}, m.width_px);
  const auto start = MouthFinder::FindMouth(frame, region);
  EXPECT_TRUE(start.has_value());
  if (!start) return {};
  LipColourModel colours;
  EXPECT_TRUE(colours.Learn(start->samples, 1.0));
  TemplateFitter fitter;
  LipTemplate lips = start->lips;
  FitResult fit;
  for (int round = 0; round < 4; ++round) {
    fit = fitter.Fit(frame, colours, lips, round > 0 ? &lips : nullptr);
    lips = fit.lips;
    colours.Learn(TemplateFitter::SampleColours(frame, lips), 1.0);
  }
  return fitter.Fit(frame, colours, lips, &lips);
}

struct Case {
  DrawStyle style;
  double width, opening;
};

class DrawnMouthFit : public ::testing::TestWithParam<Case> {};

TEST_P(DrawnMouthFit, MeasuresTheDrawnGeometryToSubPixel) {
  const Case c = GetParam();
  const DrawnMouth m = Mouth(c.width, c.opening);
  DrawOptions options;
  options.style = c.style;
  options.noise_sigma = 2.0;
  options.blur_sigma_px = 0.6;
  cv::RNG rng(5);
  const cv::Mat frame = DrawMouthFrame(m, options, cv::Size(static_cast<int>(2.4 * c.width), static_cast<int>(1.8 * c.width)), &rng);
  const FitResult fit = FitFromScratch(frame, m);
  EXPECT_NEAR(fit.measures.width_px, m.width_px, 1.0);
  EXPECT_NEAR(fit.measures.opening_px, m.opening_px, 0.5);
  EXPECT_NEAR(fit.measures.upper_px, m.upper_px, 0.5);
  EXPECT_NEAR(fit.measures.lower_px, m.lower_px, 0.5);
  EXPECT_NEAR(fit.lips.centre_x_px, m.centre_x_px, 1.0);
  EXPECT_NEAR(fit.lips.centre_y_px, m.centre_y_px, 0.6);
  EXPECT_NEAR(fit.lips.angle_rad, m.angle_rad, 0.02);
  EXPECT_GT(fit.confidence, 0.7);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, DrawnMouthFit,
    ::testing::Values(Case{DrawStyle::kSplines, 100, 0}, Case{DrawStyle::kSplines, 100, 12},
                      Case{DrawStyle::kSplines, 100, 30}, Case{DrawStyle::kEllipses, 100, 0},
                      Case{DrawStyle::kEllipses, 100, 16}, Case{DrawStyle::kSplines, 40, 0},
                      Case{DrawStyle::kSplines, 40, 6}, Case{DrawStyle::kEllipses, 40, 8}));

TEST(TemplateFitter, ClosedLipsWithADarkSeamFitZeroOpening) {
  const DrawnMouth m = Mouth(80, 0.0);
  DrawOptions options;  // splines draw a darker seam where closed lips meet
  options.noise_sigma = 3.0;
  cv::RNG rng(8);
  const cv::Mat frame = DrawMouthFrame(m, options, cv::Size(192, 144), &rng);
  const FitResult fit = FitFromScratch(frame, m);
  EXPECT_EQ(fit.measures.opening_px, 0.0);
}

// Teeth under a dark upper lip that is hardly redder than the skin (GRID's swiz3n, whose
// colours these are): neither teeth nor that lip score as lip, and the outer search left
// both out, the upper lip at its thinnest and the mouth read closed.
TEST(TemplateFitter, TeethUnderADarkUpperLipAreInsideTheMouth) {
  DrawnMouth m = Mouth(40, 6.0);
  m.angle_rad = 0.0;
  DrawOptions options;
  options.skin = {45, 98, 129};
  options.upper_lip = cv::Vec3d{27, 73, 112};
  options.lip = {42, 82, 159};
  options.interior = options.teeth = {62, 145, 196};
  options.noise_sigma = 2.0;
  cv::RNG rng(7);
  const cv::Mat frame = DrawMouthFrame(m, options, cv::Size(96, 72), &rng);
  const FitResult fit = FitFromScratch(frame, m);
  EXPECT_NEAR(fit.measures.opening_px, m.opening_px, 1.0);
  EXPECT_NEAR(fit.measures.upper_px, m.upper_px, 1.0);
}

// Teeth in a 1.6 px gap of a 400 px mouth, fitted again from the fit with its closed seam
// moved 3 px off the line of teeth (where a closing gap may leave it). Before the closed-
// lips test looked beyond the seam, the window around it missed the line and the lips
// read closed (0 px from either side); now 1.74–1.75 px, as from the seam itself (1.83).
// Under more blur the interior score sees nothing of that line, and the lips read closed
// wherever the seam was; now its hue opens them (0.86 px).
TEST(TemplateFitter, AThinGapOffTheSeamIsFoundByItsHue) {
  auto refit = [](double blur, double shift) {
    const DrawnMouth m = Mouth(400, 1.6);
    DrawOptions options;
    options.blur_sigma_px = blur;
    options.noise_sigma = 2.0;
    cv::RNG rng(3);
    const cv::Mat frame = DrawMouthFrame(m, options, cv::Size(960, 720), &rng);
    const FitResult fit = FitFromScratch(frame, m);
    LipColourModel colours;
    EXPECT_TRUE(colours.Learn(TemplateFitter::SampleColours(frame, fit.lips), 1.0));
    LipTemplate start = fit.lips;
    const double seam = 0.5 * (start.inner_lower_px - start.inner_upper_px) + shift;
    start.inner_upper_px = -seam;
    start.inner_lower_px = seam;
    return TemplateFitter().Fit(frame, colours, start, &start).measures.opening_px;
  };
  for (double shift : {-3.0, 0.0, 3.0}) EXPECT_NEAR(refit(0.7, shift), 1.6, 0.5) << "seam moved " << shift << " px";
  EXPECT_GT(refit(1.2, 0.0), 0.5);
}

// A camera's blur (σ = 0.7 px) and noise (2 grey levels) on a frame drawn sharp and then
// repainted in part.
void BlurAndAddNoise(cv::Mat* frame, cv::RNG* rng) {
  cv::GaussianBlur(*frame, *frame, cv::Size(0, 0), 0.7);
  cv::Mat noise(frame->size(), CV_16SC3);
  rng->fill(noise, cv::RNG::NORMAL, 0, 2.0);
  cv::Mat noisy;
  frame->convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(*frame, CV_8UC3);
}

// A shadow under the lower lip, in GRID's lbax4n's colours (frame 60's central column: lip
// (44, 78, 200), skin (47, 110, 202), and between them 4 px of shadow with the skin's
// chroma but the lip's luma, about 27 grey levels below the skin): as dark as the lip, it
// scores as lip, and the template's lower edge lies at its foot. The lower reported ends
// where the lip's chroma does.
TEST(TemplateFitter, TheLowerLipEndsWhereItsChromaDoesNotInTheShadowBelowIt) {
  for (const double opening : {0.0, 8.0}) {
    const DrawnMouth m = Mouth(60, opening);
    DrawOptions options;
    options.skin = {47, 110, 202};
    options.lip = {44, 78, 200};
    options.blur_sigma_px = 0.0;
    options.noise_sigma = 0.0;
    cv::RNG rng(4);
    cv::Mat frame = DrawMouthFrame(m, options, cv::Size(144, 108), &rng);
    // Below each column's last lip pixel, 4 px of skin made 27 grey levels darker (the
    // skin's share of an edge pixel so, the lip's not).
    const cv::Vec3d lip = options.lip, skin = options.skin;
    const cv::Vec3d axis = skin - lip;
    auto skin_share = [&](const cv::Vec3b& p) {
      return std::clamp((cv::Vec3d(p[0], p[1], p[2]) - lip).dot(axis) / axis.dot(axis), 0.0, 1.0);
    };
    const int first = static_cast<int>(m.centre_x_px - 0.45 * m.width_px);
    const int last = static_cast<int>(m.centre_x_px + 0.45 * m.width_px);
    for (int x = first; x <= last; ++x) {
      int edge = -1;
      for (int y = static_cast<int>(m.centre_y_px); y < frame.rows && y < m.centre_y_px + m.lower_px + 3.0; ++y) {
        if (skin_share(frame.at<cv::Vec3b>(y, x)) < 0.5) edge = y;
      }
      for (int y = edge; edge >= 0 && y <= edge + 4; ++y) {
        cv::Vec3b& p = frame.at<cv::Vec3b>(y, x);
        const double darker = 27.0 * skin_share(p);
        for (int k = 0; k < 3; ++k) p[k] = cv::saturate_cast<uint8_t>(p[k] - darker);
      }
    }
    BlurAndAddNoise(&frame, &rng);
    const FitResult fit = FitFromScratch(frame, m);
    // Closed, the template's edge lies at the shadow's foot (10.9 px for 7.2); opened 8 px,
    // the lower lip drawn thicker, it keeps to the lip (12.8 for 12.4).
    if (opening == 0.0) {
      EXPECT_GT(fit.lips.outer_lower_px - m.lower_px, 2.5);
    }
    EXPECT_NEAR(fit.measures.lower_px, m.lower_px, 0.5) << "opening " << opening;
    EXPECT_NEAR(fit.measures.opening_px, m.opening_px, 0.5) << "opening " << opening;
  }
}

// A lower lip lit on its upper part, in GRID's lbax4n's colours (frame 39's central column:
// the lips and the lit part (46, 78, 200), the rest of the lower lip (31, 68, 175), then
// the gap): where the lit part meets the rest there is a step of its own, weaker than the
// gap's and brighter towards it, into more lip. Taken for the gap's lower edge, it opened
// the mouth by the lit part's thickness (frames 37–42 read 12–16 px for the landmarks'
// 5–10).
TEST(TemplateFitter, AGapEndsAtTheLowerLipNotAtTheLitPartWithinIt) {
  DrawnMouth m = Mouth(60, 8.0);
  m.lower_px = 16.0;  // lbax4n's lower lip is 11 px thick below a gap of 8
  DrawOptions options;
  options.skin = {47, 113, 204};
  options.lip = {46, 78, 200};
  options.blur_sigma_px = 0.0;
  options.noise_sigma = 0.0;
  cv::RNG rng(6);
  cv::Mat frame = DrawMouthFrame(m, options, cv::Size(144, 108), &rng);
  // In each column the lower 55 % of the lower lip's run of lip pixels, made darker.
  const cv::Vec3d lip = options.lip, darker(-15, -10, -25);
  const int first = static_cast<int>(m.centre_x_px - 0.4 * m.width_px);
  const int last = static_cast<int>(m.centre_x_px + 0.4 * m.width_px);
  const double tilt = std::tan(m.angle_rad);
  for (int x = first; x <= last; ++x) {
    const int line = static_cast<int>(std::lround(m.centre_y_px + (x - m.centre_x_px) * tilt));
    std::vector<int> run;
    for (int y = line; y < frame.rows && y < line + m.lower_px + 2.0; ++y) {
      const cv::Vec3b p = frame.at<cv::Vec3b>(y, x);
      const cv::Vec3d d = cv::Vec3d(p[0], p[1], p[2]) - lip;
      if (std::sqrt(d.dot(d)) < 30.0) run.push_back(y);
    }
    for (size_t k = run.size() * 45 / 100; k < run.size(); ++k) {
      cv::Vec3b& p = frame.at<cv::Vec3b>(run[k], x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(p[c] + darker[c]);
    }
  }
  BlurAndAddNoise(&frame, &rng);
  const FitResult fit = FitFromScratch(frame, m);
  EXPECT_NEAR(fit.measures.opening_px, m.opening_px, 0.7);
  EXPECT_NEAR(fit.lips.inner_lower_px, m.opening_px - m.inner_upper_px, 0.7);
}

// Grey teeth in a thin gap, in GRID's lwbsza's colours (frame 26's central column: lips
// (73, 86, 166), teeth (64, 81, 130), redness 0.25 and 0.18): no darker than the lips'
// shaded rims, so the gap's middle does not reach the interior's contrast, but the teeth
// have lost 0.28 of the lips' redness, which a closed seam never does (at most 0.13). The
// lips read open (by less than the gap: such teeth score as neither lip nor interior, as
// on lwbsza, whose frame 26 reads 1.4 px for the landmark net's 6.7), and closed lips
// closed. With kOpenGapHueDrop at 0.3 the open ones read 0.
TEST(TemplateFitter, GreyTeethInAThinGapOpenTheLips) {
  for (const double opening : {0.0, 4.0}) {
    DrawnMouth m = Mouth(34, opening);
    DrawOptions options;
    options.skin = {100, 136, 196};
    options.lip = {73, 86, 166};
    options.teeth = {64, 81, 130};
    options.interior = {64, 81, 130};
    options.blur_sigma_px = 0.8;
    options.noise_sigma = 2.0;
    cv::RNG rng(8);
    const cv::Mat frame = DrawMouthFrame(m, options, cv::Size(96, 72), &rng);
    const FitResult fit = FitFromScratch(frame, m);
    if (opening == 0.0) {
      EXPECT_EQ(fit.measures.opening_px, 0.0);
    } else {
      EXPECT_GT(fit.measures.opening_px, 0.5);
    }
  }
}

// An 80 px mouth 10 px open on a 192×144 frame (drawn with `options`), fitted from scratch,
// and the colours learned from that fit.
struct FittedFrame {
  DrawnMouth mouth;
  cv::Mat frame;
  FitResult fit;
  LipColourModel colours;
};

FittedFrame FitEightyPixelMouth(const DrawOptions& options, cv::RNG* rng) {
  FittedFrame f;
  f.mouth = Mouth(80, 10.0);
  f.frame = DrawMouthFrame(f.mouth, options, cv::Size(192, 144), rng);
  f.fit = FitFromScratch(f.frame, f.mouth);
  f.colours.Learn(TemplateFitter::SampleColours(f.frame, f.fit.lips), 1.0);
  return f;
}

TEST(TemplateFitter, SkinWithoutLipsGivesLowConfidence) {
  DrawOptions options;
  cv::RNG rng(3);
  const FittedFrame f = FitEightyPixelMouth(options, &rng);
  ASSERT_GT(f.fit.confidence, 0.7);
  // The same template and colours on a frame where the mouth moved away.
  DrawnMouth moved = f.mouth;
  moved.centre_y_px += 45.0;
  const cv::Mat empty = DrawMouthFrame(moved, options, cv::Size(192, 200), &rng);
  FitOptions no_passes;
  no_passes.max_passes = 1;
  LipTemplate high = f.fit.lips;
  high.centre_y_px -= 40.0;
  const FitResult lost = TemplateFitter(no_passes).Fit(empty, f.colours, high, &high);
  EXPECT_LT(lost.confidence, 0.3);
}

// A start far larger than the frame (as a bad candidate can grow into) is fitted on the
// search's coarse patch and given no confidence; it is not measured again at the frame's
// resolution, which asked for a patch of 10⁸ pixels and ran out of memory.
TEST(TemplateFitter, ATemplateLargerThanTheFrameGivesNoConfidence) {
  DrawOptions options;
  cv::RNG rng(5);
  const FittedFrame f = FitEightyPixelMouth(options, &rng);
  // All lip: the search finds no edge to shrink the template to.
  const cv::Mat lips_only(f.frame.size(), CV_8UC3, cv::Scalar(options.lip[0], options.lip[1], options.lip[2]));
  LipTemplate huge = f.fit.lips;
  huge.half_width_px = 5000.0;
  huge.outer_upper_px = 5000.0;
  huge.outer_lower_px = 8000.0;
  const FitResult lost = TemplateFitter().Fit(lips_only, f.colours, huge, nullptr);
  EXPECT_EQ(lost.confidence, 0.0);
}

TEST(TemplateFitter, OptionsSayWhatIsWrong) {
  FitOptions options;
  std::string why;
  EXPECT_TRUE(options.IsValid(&why));
  options.max_passes = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("max_passes"), std::string::npos);
  EXPECT_THROW(TemplateFitter{options}, std::invalid_argument);
}

}  // namespace
}  // namespace dvm::tracking
