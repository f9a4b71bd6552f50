#include "render/face_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace dvm::render {
namespace {

double Luminance(const uint8_t* p) { return 0.114 * p[0] + 0.587 * p[1] + 0.299 * p[2]; }

// Simple image analysis, blind to the renderer's internals: the mouth interior is dark;
// lips are redder than skin (normalised red well above the skin's).
struct MouthPixels {
  int dark = 0;
  int left = 1 << 30, right = -1;  // extent of lip-or-dark pixels
  int top = 1 << 30, bottom = -1;  // … in the column `middle_x`
  double centroid_x = 0.0, centroid_y = 0.0;
};

MouthPixels Analyse(const media::VideoFrame& f, int x0, int y0, int x1, int y1, int middle_x = -1) {
  MouthPixels m;
  int count = 0;
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const uint8_t* p = f.pixels.data() + (static_cast<size_t>(y) * f.width + x) * 3;
      const double lum = Luminance(p);
      const double redness = p[2] / (1.0 + p[0] + p[1] + p[2]);
      const bool dark = lum < 60.0;
      if (dark) ++m.dark;
      if (dark || redness > 0.445) {
        m.left = std::min(m.left, x);
        m.right = std::max(m.right, x);
        if (x == middle_x) {
          m.top = std::min(m.top, y);
          m.bottom = std::max(m.bottom, y);
        }
        m.centroid_x += x;
        m.centroid_y += y;
        ++count;
      }
    }
  }
  if (count > 0) {
    m.centroid_x /= count;
    m.centroid_y /= count;
  }
  return m;
}

SceneOptions Plain() {
  SceneOptions o;
  o.width_px = 360;
  o.height_px = 288;
  o.mouth_width_px = 100.0;
  o.seed = 4;
  o.speaker_seed = 4;
  return o;
}

TEST(FaceScene, DarkInteriorAndLipExtentFollowTheTruth) {
  FaceScene scene(Plain());
  media::VideoFrame frame;
  int last_dark = -1;
  for (double opening : {0.0, 0.04, 0.08, 0.16, 0.24, 0.32, 0.40}) {
    const FrameTruth t = scene.Render(0.0, {1.0, opening, 0.16, 0.16 + opening * 0.8}, &frame);
    ASSERT_FALSE(t.clamped);
    EXPECT_NEAR(t.shape_px.opening_px, opening * 100.0, 1e-9);
    const MouthPixels m = Analyse(frame, 0, 0, frame.width, frame.height,
                                  static_cast<int>(std::lround(t.pose.centre_x_px)));
    if (opening == 0.0) {
      EXPECT_EQ(m.dark, 0);
    } else {
      EXPECT_GT(m.dark, last_dark) << "opening " << opening;
    }
    last_dark = m.dark;
    // Lip extent: corners are sharp wedges, so the outermost lip pixels sit within a few
    // px inside the true corners; in the middle column top and bottom are within a pixel
    // of the outer midpoints.
    EXPECT_NEAR(m.right - m.left + 1, t.shape_px.width_px, 4.0);
    EXPECT_NEAR(m.bottom - m.top + 1, t.shape_px.upper_px + t.shape_px.lower_px, 2.0);
  }
}

TEST(FaceScene, WidthAndPoseOfTheImageFollowTheTruth) {
  SceneOptions options = Plain();
  options.motion = true;
  options.motion_shift_mw = 0.2;
  FaceScene scene(options);
  media::VideoFrame frame;
  for (double t_ms : {0.0, 700.0, 1400.0, 2100.0}) {
    for (double width : {0.7, 1.1}) {
      const FrameTruth t = scene.Render(t_ms, {width, 0.05, 0.14, 0.18}, &frame);
      const MouthPixels m = Analyse(frame, 0, 0, frame.width, frame.height);
      EXPECT_NEAR(m.right - m.left + 1, t.shape_px.width_px, 4.0);
      // The lips' pixel centroid sits near the corner line's midpoint, a little below it
      // (the lower lip is the larger): it moves with the head as the truth says.
      EXPECT_NEAR(m.centroid_x, t.pose.centre_x_px, 1.5);
      EXPECT_NEAR(m.centroid_y - t.pose.centre_y_px, 0.5 * (0.18 - 0.14) * t.mw0_px, 2.0);
    }
  }
}

TEST(FaceScene, SameSeedsSameFramesAndNoiseIsFreshEachFrame) {
  SceneOptions options = Plain();
  options.noise_sigma = 3.0;
  options.light_drift = 0.1;
  options.blur_sigma_px = 0.8;
  options.motion = true;
  FaceScene a(options), b(options);
  media::VideoFrame fa, fb, fa2;
  a.Render(120.0, {1.0, 0.2, 0.15, 0.3}, &fa);
  b.Render(120.0, {1.0, 0.2, 0.15, 0.3}, &fb);
  EXPECT_EQ(fa.pixels, fb.pixels);
  a.Render(120.0, {1.0, 0.2, 0.15, 0.3}, &fa2);  // same scene, next frame: new noise
  double sum = 0.0, sum2 = 0.0;
  for (size_t i = 0; i < fa.pixels.size(); ++i) {
    const double d = double(fa.pixels[i]) - fa2.pixels[i];
    sum += d;
    sum2 += d * d;
  }
  const double n = fa.pixels.size();
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, std::sqrt(2.0) * 3.0, 0.3);  // two independent draws of σ = 3
  options.seed = 5;
  FaceScene c(options);
  media::VideoFrame fc;
  c.Render(120.0, {1.0, 0.2, 0.15, 0.3}, &fc);
  EXPECT_NE(fa.pixels, fc.pixels);
}

TEST(FaceScene, LightDriftChangesBrightnessSlowly) {
  SceneOptions options = Plain();
  options.light_drift = 0.15;
  FaceScene scene(options);
  media::VideoFrame frame;
  double lo = 1e9, hi = 0.0;
  for (int k = 0; k < 40; ++k) {
    scene.Render(k * 200.0, {1.0, 0.0, 0.12, 0.14}, &frame);
    double mean = 0.0;
    for (uint8_t v : frame.pixels) mean += v;
    mean /= frame.pixels.size();
    lo = std::min(lo, mean);
    hi = std::max(hi, mean);
  }
  EXPECT_GT(hi / lo, 1.08);
  EXPECT_LT(hi / lo, (1.0 + 0.15) / (1.0 - 0.15));
}

TEST(FaceScene, CompositesOntoAFacePhotograph) {
  if (!std::filesystem::exists(kSampleFacePhoto)) GTEST_SKIP() << kSampleFacePhoto << " is missing";
  SceneOptions options = Plain();
  options.face_path = kSampleFacePhoto;
  options.mouth_width_px = 60.0;
  FaceScene scene(options);
  media::VideoFrame open, closed;
  const FrameTruth t = scene.Render(0.0, {0.95, 0.4, 0.18, 0.4}, &open);
  scene.Render(0.0, {1.0, 0.0, 0.12, 0.14}, &closed);
  // Around the drawn mouth (the photo has dark places of its own: nostrils, shadows).
  const int cx = static_cast<int>(t.pose.centre_x_px), cy = static_cast<int>(t.pose.centre_y_px);
  const MouthPixels m_open = Analyse(open, cx - 33, cy - 15, cx + 33, cy + 30);
  const MouthPixels m_closed = Analyse(closed, cx - 33, cy - 15, cx + 33, cy + 30);
  EXPECT_GT(m_open.dark, 200);
  EXPECT_EQ(m_closed.dark, 0);  // the photo's own mouth is painted out
  EXPECT_THROW(FaceScene([] {
                 SceneOptions o = Plain();
                 o.face_path = "/nonexistent/face.jpg";
                 return o;
               }()),
               std::runtime_error);
}

TEST(FaceScene, OptionsAreValidated) {
  SceneOptions o = Plain();
  o.mouth_width_px = 300.0;  // does not fit 360 px across
  EXPECT_THROW(FaceScene{o}, std::invalid_argument);
  o = Plain();
  o.noise_sigma = -1.0;
  EXPECT_THROW(FaceScene{o}, std::invalid_argument);
}

}  // namespace
}  // namespace dvm::render
