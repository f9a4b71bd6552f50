#include "render/mouth_painter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace dvm::render {
namespace {

constexpr Bgr kSkin{120.0f, 150.0f, 200.0f};

media::VideoFrame SkinFrame(int width, int height) {
  media::VideoFrame f;
  f.width = width;
  f.height = height;
  f.pixels.resize(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < f.pixels.size(); i += 3) {
    f.pixels[i] = 120;
    f.pixels[i + 1] = 150;
    f.pixels[i + 2] = 200;
  }
  return f;
}

const uint8_t* Pixel(const media::VideoFrame& f, int x, int y) {
  return f.pixels.data() + (static_cast<size_t>(y) * f.width + x) * 3;
}

// The covered fraction of pixel (x, y) between a pure colour `inside` (read two pixels
// further in) and the skin, from the green channel, where the two differ most.
double Fraction(const media::VideoFrame& f, int x, int y, int inward) {
  const double inside = Pixel(f, x, y + inward)[1];
  return (Pixel(f, x, y)[1] - kSkin.g) / (inside - kSkin.g);
}

MouthStyle Symmetric() {
  MouthStyle style;
  style.upper_skew = 0.0;
  style.lower_skew = 0.0;
  return style;
}

TEST(MouthPainter, OuterEdgesLandAtSubPixelPositions) {
  for (double lower : {30.0, 30.3, 30.75}) {
    for (double upper : {16.0, 16.2, 16.6}) {
      media::VideoFrame f = SkinFrame(200, 120);
      const MouthStyle style = Symmetric();
      const MouthOutline o = BuildMouthOutline({120.0, 20.0, upper, lower}, {100.0, 60.0, 0.0}, style);
      MouthPainter painter;
      painter.Paint(o, style, MouthColours{}, &f);
      // Lower lip: lip above its edge at y = 60 + lower, skin below.
      const double bottom = 60.0 + lower;
      const int row_b = static_cast<int>(std::lround(bottom));
      const double measured_bottom = row_b - 0.5 + Fraction(f, 100, row_b, -2);
      EXPECT_NEAR(measured_bottom, bottom, 0.03) << "lower " << lower;
      // Upper lip: lip below its edge at y = 60 − upper (the dip of the bow).
      const double top = 60.0 - upper;
      const int row_t = static_cast<int>(std::lround(top));
      const double measured_top = row_t + 0.5 - Fraction(f, 100, row_t, 2);
      EXPECT_NEAR(measured_top, top, 0.05) << "upper " << upper;
    }
  }
}

TEST(MouthPainter, OpenMouthIsDarkInsideWithTeethUnderTheUpperLip) {
  media::VideoFrame f = SkinFrame(200, 120);
  const MouthStyle style = Symmetric();
  const MouthOutline o = BuildMouthOutline({120.0, 36.0, 18.0, 40.0}, {100.0, 50.0, 0.0}, style);
  MouthPainter painter;
  painter.Paint(o, style, MouthColours{}, &f);
  const double inner_top = 50.0 - o.inner_upper_mid_px;
  // Just under the upper lip's inner edge: teeth (bright); lower down: dark interior.
  const uint8_t* teeth = Pixel(f, 103, static_cast<int>(inner_top + 3));
  const uint8_t* dark = Pixel(f, 100, static_cast<int>(inner_top + 16));
  EXPECT_GT(teeth[0] + teeth[1] + teeth[2], 450);
  EXPECT_LT(dark[0] + dark[1] + dark[2], 150);
  // Far from the mouth the skin is untouched.
  EXPECT_EQ(Pixel(f, 5, 5)[2], 200);
}

// Every contour of a render must be visible in its pixels, or no tracker can be judged
// against it: the tongue lies behind a band of shadow, so the lower lip's inner edge is a
// step from the lip's shaded seam to the dark, not a tongue of the seam's own colour.
TEST(MouthPainter, LowerLipsInnerEdgeIsAStepToTheDark) {
  for (double opening : {8.0, 20.0, 36.0}) {
    media::VideoFrame f = SkinFrame(200, 140);
    const MouthStyle style = Symmetric();
    const MouthOutline o = BuildMouthOutline({120.0, opening, 18.0 + 0.5 * opening, 22.0 + 0.5 * opening},
                                             {100.0, 60.0, 0.0}, style);
    MouthPainter painter;
    painter.Paint(o, style, MouthColours{}, &f);
    const double edge = 60.0 + o.inner_lower_mid_px;
    auto brightness = [&](double y) {
      const uint8_t* p = Pixel(f, 100, static_cast<int>(std::lround(y)));
      return p[0] + p[1] + p[2];
    };
    const int lip = brightness(edge + 1.0);       // the lip's seam, just below the edge
    const int interior = brightness(edge - 1.0);  // just above it, inside the mouth
    EXPECT_LT(interior, 0.7 * lip) << "opening " << opening;
  }
}

TEST(MouthPainter, MouthPartlyOutsideTheFrameIsClipped) {
  media::VideoFrame f = SkinFrame(64, 48);
  const MouthStyle style = Symmetric();
  const MouthOutline o = BuildMouthOutline({120.0, 30.0, 18.0, 30.0}, {10.0, 40.0, 0.2}, style);
  MouthPainter painter;
  painter.Paint(o, style, MouthColours{}, &f);
  EXPECT_NE(Pixel(f, 10, 40)[2], 200);  // painted where it overlaps
  media::VideoFrame gray = f;
  gray.format = media::PixelFormat::kGray8;
  EXPECT_THROW(painter.Paint(o, style, MouthColours{}, &gray), std::invalid_argument);
}

}  // namespace
}  // namespace dvm::render
