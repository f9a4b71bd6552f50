#pragma once
// Test mouths drawn another way than both the lip template and `dvm render`: lips as filled
// half-ellipses (round corners) or as Catmull-Rom splines through control points (a
// Cupid's bow, pointed and slightly unequal corners, teeth under the upper lip), painted
// with exact area anti-aliasing (8× supersampled polygons averaged down), then blurred and
// given sensor noise. The truth is the drawn geometry: both styles pass exactly through
// the corners and the midpoints, so width, opening, upper and lower are known exactly.
// Shared by tests/tracking and bench/tracking.

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "tracking/lip_template.h"

namespace dvm::testing {

enum class DrawStyle { kEllipses, kSplines };

struct DrawnMouth {
  double centre_x_px = 0.0, centre_y_px = 0.0, angle_rad = 0.0;
  double width_px = 0.0, opening_px = 0.0, upper_px = 0.0, lower_px = 0.0;
  double inner_upper_px = 0.0;   // inner upper midpoint above the corner line
  double inner_width_px = 0.0;   // inner corner to inner corner
};

struct DrawOptions {
  DrawStyle style = DrawStyle::kSplines;
  cv::Vec3d skin{120, 150, 200}, lip{95, 85, 175}, interior{40, 32, 55}, teeth{205, 215, 222};
  std::optional<cv::Vec3d> upper_lip;  // the upper lip's own colour (else `lip`)
  bool teeth_visible = true;
  double blur_sigma_px = 0.7;
  double noise_sigma = 3.0;  // grey levels, per channel
};

// Draws one frame of `size` with a skin-shaded background.
cv::Mat DrawMouthFrame(const DrawnMouth& mouth, const DrawOptions& options, cv::Size size,
                       cv::RNG* rng);

// A seeded sequence: closed stretches, openings up to about 0.45 × width, width ±8 %,
// head drift and tilt. mean_width_px sets the scale.
std::vector<DrawnMouth> MouthSequence(int frames, double mean_width_px, cv::Point2d centre,
                                      unsigned seed);

// The region the tests and the bench search for a mouth of `width_px` centred at `centre`
// (as --roi does): 1.7 × 1.2 widths about it.
cv::Rect MouthRoi(cv::Point2d centre, double width_px);

// Writes frames as H.264 MP4 (media::VideoWriter) at 25 fps; returns the path.
void WriteVideo(const std::string& path, const std::vector<cv::Mat>& frames, int crf);

struct ErrorStats {
  double mae_width = 0, mae_opening = 0, mae_upper = 0, mae_lower = 0;
  double p99_opening = 0, mean_signed_width = 0, mean_signed_opening = 0;
  double closed_ok_fraction = 1.0;  // closed truth frames tracked at ≤ 0.5 px opening
  int lost = 0, frames = 0, closed_frames = 0;
  std::string Describe() const;
};

struct TrackedMouth {
  bool ok = false;
  double width_px = 0, opening_px = 0, upper_px = 0, lower_px = 0;
};

ErrorStats CompareWithTruth(const std::vector<DrawnMouth>& truth,
                            const std::vector<TrackedMouth>& tracked, int skip_first = 0);

}  // namespace dvm::testing
