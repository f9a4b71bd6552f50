#pragma once
// The deformable lip template (after Yuille, Hallinan & Cohen 1992 and Hennecke, Prasad &
// Stork 1994): outer and inner lip contours as parametric curves about the corner line.
//
// Local frame: u runs along the corner line from the left corner (u = −half_width) to the
// right one (u = +half_width), v is perpendicular to it, positive downwards (towards the
// chin); an image point is centre + u·(cos angle, sin angle) + v·(−sin angle, cos angle),
// image y down. With ξ = u / half_width:
//
//   outer upper  v = −outer_upper · F(ξ; upper_quartic, bow)
//   outer lower  v = +outer_lower · F(ξ; lower_quartic, 0)
//   inner upper  v = −inner_upper · G(ξ_i),  inner lower  v = +inner_lower · G(ξ_i),
//                with ξ_i = u / inner_half_width
//   F(ξ; q, b) = B(ξ) · [1 − 4qξ² + b ξ²/(ξ² + σ²)] · (1 + skew·ξ),  σ = 0.3
//   B(ξ)       = (1 − a)(1−ξ²) + a √(1−ξ²),   a = corner_bluntness
//   G(ξ)       = (1−ξ²)(1 − 4 inner_quartic ξ²) · (1 + skew·ξ)
//
// With a = 0, (1−ξ²)(1−4qξ²) is Hennecke's h(1−x²/w²) + 4q(x⁴/w⁴ − x²/w²); a → 1 rounds
// the corners towards an ellipse's; the bow term lifts the two peaks of a Cupid's bow
// without moving the midpoint; skew leans all contours towards one corner. Every curve has its stated height at the midpoint (ξ = 0) and meets
// the corner line at its corners, so the SPEC §1 parameters read straight off the
// template: width = 2·half_width, opening = inner_upper + inner_lower (≥ 0; 0 when the
// lips are closed, inner_upper may then be negative), upper = outer_upper, lower =
// outer_lower. All lengths in image pixels.

#include <cmath>
#include <vector>

namespace dvm::tracking {

struct LipTemplate {
  double centre_x_px = 0.0;  // midpoint of the corner line
  double centre_y_px = 0.0;
  double angle_rad = 0.0;    // direction of the corner line, left → right corner
  double half_width_px = 0.0;
  double outer_upper_px = 0.0;
  double outer_lower_px = 0.0;
  double inner_upper_px = 0.0;
  double inner_lower_px = 0.0;
  double inner_half_width_px = 0.0;
  double upper_quartic = 0.0;
  double lower_quartic = 0.0;
  double inner_quartic = 0.0;
  double bow = 0.0;
  double corner_bluntness = 0.0;
  double skew = 0.0;

  double opening_px() const;  // inner_upper + inner_lower, never below 0
};

// SPEC §1 mouth parameters in px.
struct MouthMeasures {
  double width_px = 0.0;
  double opening_px = 0.0;
  double upper_px = 0.0;
  double lower_px = 0.0;
};

MouthMeasures Measure(const LipTemplate& lips);

enum class Contour { kOuterUpper, kOuterLower, kInnerUpper, kInnerLower };

// v of a contour at u (local frame); 0 beyond its corners.
double ContourV(const LipTemplate& lips, Contour contour, double u_px);

// Shape factor F or G at ξ (0 outside [−1, 1]). Inline: the template fitter evaluates
// them millions of times a second.
inline double OuterShape(double xi, double quartic, double bow, double bluntness, double skew) {
  constexpr double kBowSigma = 0.3;  // width of the Cupid's-bow dip, in half-widths
  const double xi2 = xi * xi;
  if (xi2 >= 1.0) return 0.0;
  const double plain = 1.0 - xi2;
  // A rational dip rather than 1 − exp(−ξ²/σ²): same shape, cheap inside the fit loop.
  const double base = bluntness == 0.0 ? plain : (1.0 - bluntness) * plain + bluntness * std::sqrt(plain);
  const double dip = bow * xi2 / (xi2 + kBowSigma * kBowSigma);
  return base * (1.0 - 4.0 * quartic * xi2 + dip) * (1.0 + skew * xi);
}

inline double InnerShape(double xi, double quartic, double skew) {
  const double xi2 = xi * xi;
  if (xi2 >= 1.0) return 0.0;
  return (1.0 - xi2) * (1.0 - 4.0 * quartic * xi2) * (1.0 + skew * xi);
}

struct PointPx {
  double x_px = 0.0;
  double y_px = 0.0;
};

PointPx LocalToImage(const LipTemplate& lips, double u_px, double v_px);

// The contour as an image polyline of `points` points from left to right corner.
std::vector<PointPx> ContourPolyline(const LipTemplate& lips, Contour contour, int points);

}  // namespace dvm::tracking
