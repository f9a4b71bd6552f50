#include "tracking/lip_template.h"

#include <algorithm>
#include <cmath>

namespace dvm::tracking {
double LipTemplate::opening_px() const { return std::max(0.0, inner_upper_px + inner_lower_px); }

MouthMeasures Measure(const LipTemplate& lips) {
  MouthMeasures measures;
  measures.width_px = 2.0 * lips.half_width_px;
  measures.opening_px = lips.opening_px();
  measures.upper_px = lips.outer_upper_px;
  measures.lower_px = lips.outer_lower_px;
  return measures;
}

double ContourV(const LipTemplate& lips, Contour contour, double u_px) {
  switch (contour) {
    case Contour::kOuterUpper:
      return -lips.outer_upper_px *
             OuterShape(u_px / lips.half_width_px, lips.upper_quartic, lips.bow,
                                     lips.corner_bluntness, lips.skew);
    case Contour::kOuterLower:
      return lips.outer_lower_px *
             OuterShape(u_px / lips.half_width_px, lips.lower_quartic, 0.0,
                                    lips.corner_bluntness, lips.skew);
    case Contour::kInnerUpper:
      return -lips.inner_upper_px *
             InnerShape(u_px / lips.inner_half_width_px, lips.inner_quartic, lips.skew);
    case Contour::kInnerLower:
      return lips.inner_lower_px *
             InnerShape(u_px / lips.inner_half_width_px, lips.inner_quartic, lips.skew);
  }
  return 0.0;
}

PointPx LocalToImage(const LipTemplate& lips, double u_px, double v_px) {
  const double c = std::cos(lips.angle_rad);
  const double s = std::sin(lips.angle_rad);
  return {lips.centre_x_px + u_px * c - v_px * s, lips.centre_y_px + u_px * s + v_px * c};
}

std::vector<PointPx> ContourPolyline(const LipTemplate& lips, Contour contour, int points) {
  const bool inner = contour == Contour::kInnerUpper || contour == Contour::kInnerLower;
  const double half = inner ? lips.inner_half_width_px : lips.half_width_px;
  std::vector<PointPx> line;
  line.reserve(static_cast<size_t>(std::max(points, 2)));
  for (int i = 0; i < std::max(points, 2); ++i) {
    const double u = -half + 2.0 * half * i / (std::max(points, 2) - 1);
    line.push_back(LocalToImage(lips, u, ContourV(lips, contour, u)));
  }
  return line;
}

}  // namespace dvm::tracking
