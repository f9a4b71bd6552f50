#pragma once
// The drawn mouth's geometry: outer and inner lip contours that realise SPEC §1's four
// parameters exactly, and the measurement of those parameters on a contour.
//
// Mouth frame: x along the corner line (right corner at +width/2), y up, origin at the
// corner line's midpoint. With u = x / (width/2) in [-1, 1]:
//   outer upper  y =  upper · (1−u²)(1+β_u u²)(1+s_u u) · bow(u),  bow(u) = 1 + b(1−e^{−(u/σ)²})
//   outer lower  y = −lower · (1−u²)(1+β_l u²)(1+s_l u)
//   inner upper  y =  h_u · (1−u²)(1+γ u²)
//   inner lower  y = −h_l · (1−u²)(1+γ u²),   h_u + h_l = opening
// so at the middle (u = 0) the outer contours sit exactly `upper` above and `lower` below
// the corner line and the inner gap is exactly `opening`. bow(u) raises the upper lip
// either side of a central dip (Cupid's bow); s_u, s_l make the two corners differ
// slightly; all four contours meet at the two corners. The lips' thickness at the middle,
// upper + lower − opening, is shared between them by `upper_lip_share`; a shape whose
// lips would be thinner than `min_lip_thickness` is drawn with the opening reduced
// (reported as clamped), never with crossing contours.
//
// Image coordinates: pixel (i, j) has its centre at (i, j), y down. A pose places the
// mouth frame: centre, angle of the corner line (radians, image coordinates: positive
// turns the right corner down), and the mouth frame's y axis points up the face.
//
//   dvm::render::MouthShape shape{120.0, 30.0, 18.0, 40.0};
//   auto outline = dvm::render::BuildMouthOutline(shape, {320.0, 300.0, 0.02}, {});
//   dvm::render::MouthMeasurement m = dvm::render::MeasureMouth(outline);  // == shape

#include <string>
#include <vector>

namespace dvm::render {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// SPEC §1's parameters in px: corner to corner, inner gap at the middle, outer upper and
// lower lip midpoints above and below the corner line.
struct MouthShape {
  double width_px = 0.0;
  double opening_px = 0.0;
  double upper_px = 0.0;
  double lower_px = 0.0;
};

struct MouthPose {
  double centre_x_px = 0.0;  // midpoint of the corner line
  double centre_y_px = 0.0;
  double angle_rad = 0.0;    // of the corner line, image coordinates
};

// The speaker's look: constant over a recording. Lengths are fractions of the width.
struct MouthStyle {
  double bow_rise = 0.22;          // b: how far the bow's peaks rise above the dip
  double bow_sigma = 0.2;          // σ: half-width of the dip, in u
  double upper_fullness = 0.3;     // β_u
  double lower_fullness = 0.5;     // β_l
  double inner_fullness = 0.2;     // γ (≤ β_u and β_l keeps the inner contour inside)
  double upper_skew = 0.04;        // s_u, |s_u| < 0.3
  double lower_skew = -0.03;       // s_l, |s_l| < 0.3
  double upper_lip_share = 0.42;   // the upper lip's share of the lips' total thickness
  double min_lip_thickness = 0.025;  // each lip at the middle, fraction of the width
  double teeth_show = 0.09;        // upper teeth's visible height when wide open (at
                                   // most 60 % of the opening)
  int samples_per_half = 48;       // contour vertices from a corner to the middle

  bool IsValid(std::string* why) const;
};

// The contours in image px, each from the left corner (u = −1) to the right corner
// (u = +1), all sharing the two corner points; vertex `samples_per_half` is the middle.
// `teeth` is a closed polygon inside the inner contour (empty when the mouth is closed).
struct MouthOutline {
  std::vector<Point2> outer_upper;
  std::vector<Point2> outer_lower;
  std::vector<Point2> inner_upper;
  std::vector<Point2> inner_lower;
  std::vector<Point2> teeth;
  MouthShape drawn;     // the shape realised after clamping (equals the request if not)
  bool clamped = false;
  // The profile, for shading: mouth-frame heights at u for the drawn shape.
  double half_width_px = 0.0;
  double inner_upper_mid_px = 0.0;  // h_u
  double inner_lower_mid_px = 0.0;  // h_l
  double teeth_depth_px = 0.0;      // visible height of the teeth at the middle
};

// Throws std::invalid_argument for a non-finite shape or pose or an invalid style. Shapes
// with width < 2 px, upper or lower < 0.25 px or a negative opening are clamped first.
MouthOutline BuildMouthOutline(const MouthShape& shape, const MouthPose& pose,
                               const MouthStyle& style);

// The outer, inner upper and inner lower profile heights (mouth frame, px) at u.
struct MouthProfile {
  double outer_upper = 0.0;
  double outer_lower = 0.0;  // negative: below the corner line
  double inner_upper = 0.0;
  double inner_lower = 0.0;
};
MouthProfile ProfileAt(const MouthOutline& outline, const MouthStyle& style, double u);

// The closed polygons: outer region (outer upper left→right, outer lower right→left) and
// inner region (the mouth opening), in image px.
std::vector<Point2> OuterPolygon(const MouthOutline& outline);
std::vector<Point2> InnerPolygon(const MouthOutline& outline);

// SPEC §1 measured on a contour: corners are the contours' end points, the middle is
// where the perpendicular through the corner line's midpoint crosses each contour.
struct MouthMeasurement {
  MouthShape shape;
  MouthPose pose;
};
MouthMeasurement MeasureMouth(const MouthOutline& outline);

}  // namespace dvm::render
