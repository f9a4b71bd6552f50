#include "tracking/overlay.h"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace dvm::tracking {
namespace {

constexpr int kShift = 4;  // fractional bits for sub-pixel drawing
constexpr double kScale = 1 << kShift;

cv::Point Fixed(const PointPx& p) {
  return {static_cast<int>(std::lround(p.x_px * kScale)), static_cast<int>(std::lround(p.y_px * kScale))};
}

void Polyline(const LipTemplate& lips, Contour contour, const cv::Scalar& colour, cv::Mat* bgr) {
  std::vector<cv::Point> points;
  for (const PointPx& p : ContourPolyline(lips, contour, 32)) points.push_back(Fixed(p));
  cv::polylines(*bgr, points, false, colour, 1, cv::LINE_AA, kShift);
}

}  // namespace

void DrawTemplate(const LipTemplate& lips, bool ok, cv::Mat* bgr, const MouthMeasures* measures) {
  if (!(lips.half_width_px > 0.0)) return;
  if (!ok) {
    const PointPx a = LocalToImage(lips, -lips.half_width_px, -lips.outer_upper_px);
    const PointPx b = LocalToImage(lips, lips.half_width_px, lips.outer_lower_px);
    cv::rectangle(*bgr, Fixed(a), Fixed(b), cv::Scalar(0, 0, 255), 1, cv::LINE_AA, kShift);
    return;
  }
  const cv::Scalar outer(60, 220, 60), inner(0, 230, 255);
  Polyline(lips, Contour::kOuterUpper, outer, bgr);
  Polyline(lips, Contour::kOuterLower, outer, bgr);
  if (lips.opening_px() > 0.0) {
    Polyline(lips, Contour::kInnerUpper, inner, bgr);
    Polyline(lips, Contour::kInnerLower, inner, bgr);
  } else {
    Polyline(lips, Contour::kInnerUpper, cv::Scalar(255, 160, 0), bgr);  // closed: one seam
  }
  for (double side : {-1.0, 1.0}) {
    cv::circle(*bgr, Fixed(LocalToImage(lips, side * lips.half_width_px, 0.0)), 2 << kShift,
               cv::Scalar(255, 0, 255), 1, cv::LINE_AA, kShift);
  }
  constexpr double kTickHalfShare = 0.15;  // of the half-width, either side of the middle
  if (measures != nullptr && measures->lower_px < lips.outer_lower_px - 0.25) {
    const double reach = kTickHalfShare * lips.half_width_px;
    cv::line(*bgr, Fixed(LocalToImage(lips, -reach, measures->lower_px)),
             Fixed(LocalToImage(lips, reach, measures->lower_px)), cv::Scalar(255, 255, 255), 1, cv::LINE_AA,
             kShift);
  }
}

}  // namespace dvm::tracking
