#include "render/mouth_geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvm::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTeethHalfWidth = 0.75;  // in u

double UpperShape(const MouthStyle& s, double u) {
  const double bow = 1.0 + s.bow_rise * (1.0 - std::exp(-(u / s.bow_sigma) * (u / s.bow_sigma)));
  return (1.0 - u * u) * (1.0 + s.upper_fullness * u * u) * (1.0 + s.upper_skew * u) * bow;
}

double LowerShape(const MouthStyle& s, double u) {
  return (1.0 - u * u) * (1.0 + s.lower_fullness * u * u) * (1.0 + s.lower_skew * u);
}

double InnerShape(const MouthStyle& s, double u) {
  return (1.0 - u * u) * (1.0 + s.inner_fullness * u * u);
}

// Vertex k of 2n + 1 from the left corner: Chebyshev spacing, dense at the corners where
// the contours turn fastest, with the middle exactly at u = 0.
double SampleU(int k, int n) {
  if (k == n) return 0.0;
  if (k == 0) return -1.0;
  if (k == 2 * n) return 1.0;
  return -std::cos(kPi * k / (2.0 * n));
}

bool Finite(double v) { return std::isfinite(v); }

// Where the polyline crosses the line through `centre` along `normal` (perpendicular to
// `axis`): its height along `normal`.
double HeightAtMiddle(const std::vector<Point2>& line, Point2 centre, Point2 axis, Point2 normal) {
  auto along = [&](const Point2& p) { return (p.x - centre.x) * axis.x + (p.y - centre.y) * axis.y; };
  auto height = [&](const Point2& p) {
    return (p.x - centre.x) * normal.x + (p.y - centre.y) * normal.y;
  };
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const double a0 = along(line[k]);
    const double a1 = along(line[k + 1]);
    if (a0 <= 0.0 && a1 >= 0.0 && a1 > a0) {
      const double t = -a0 / (a1 - a0);
      return height(line[k]) + t * (height(line[k + 1]) - height(line[k]));
    }
  }
  throw std::invalid_argument("mouth contour does not cross its middle");
}

}  // namespace

bool MouthStyle::IsValid(std::string* why) const {
  auto fail = [&](const char* message) {
    if (why) *why = message;
    return false;
  };
  if (!(bow_rise >= 0.0 && bow_rise < 1.0)) return fail("bow rise must lie in [0, 1)");
  if (!(bow_sigma > 0.01 && bow_sigma < 1.0)) return fail("bow sigma must lie in (0.01, 1)");
  if (!(inner_fullness >= 0.0 && inner_fullness <= upper_fullness &&
        inner_fullness <= lower_fullness && upper_fullness < 1.0 && lower_fullness < 1.0)) {
    return fail("fullness must satisfy 0 <= inner <= upper, lower < 1");
  }
  if (!(std::abs(upper_skew) < 0.3 && std::abs(lower_skew) < 0.3)) return fail("skews must lie in (-0.3, 0.3)");
  if (!(upper_lip_share > 0.1 && upper_lip_share < 0.9)) return fail("upper lip share must lie in (0.1, 0.9)");
  if (!(min_lip_thickness > 0.0 && min_lip_thickness < 0.2)) return fail("minimum lip thickness must lie in (0, 0.2)");
  if (!(teeth_show >= 0.0 && teeth_show < 0.5)) return fail("teeth show must lie in [0, 0.5)");
  if (samples_per_half < 4 || samples_per_half > 1000) return fail("samples per half must lie in 4..1000");
  return true;
}

MouthProfile ProfileAt(const MouthOutline& outline, const MouthStyle& style, double u) {
  u = std::clamp(u, -1.0, 1.0);
  MouthProfile p;
  p.outer_upper = outline.drawn.upper_px * UpperShape(style, u);
  p.outer_lower = -outline.drawn.lower_px * LowerShape(style, u);
  const double inner = InnerShape(style, u);
  p.inner_upper = outline.inner_upper_mid_px * inner;
  p.inner_lower = -outline.inner_lower_mid_px * inner;
  return p;
}

MouthOutline BuildMouthOutline(const MouthShape& shape, const MouthPose& pose,
                               const MouthStyle& style) {
  std::string why;
  if (!style.IsValid(&why)) throw std::invalid_argument("mouth style: " + why);
  for (double v : {shape.width_px, shape.opening_px, shape.upper_px, shape.lower_px,
                   pose.centre_x_px, pose.centre_y_px, pose.angle_rad}) {
    if (!Finite(v)) throw std::invalid_argument("mouth shape and pose must be finite");
  }
  MouthOutline out;
  MouthShape s = shape;
  s.width_px = std::max(s.width_px, 2.0);
  s.upper_px = std::max(s.upper_px, 0.25);
  s.lower_px = std::max(s.lower_px, 0.25);
  s.opening_px = std::max(s.opening_px, 0.0);
  // Each lip at the middle: at least the minimum, and thick enough that the skewed outer
  // contour stays outside the inner one all the way to the corners.
  const double min_upper = std::max(style.min_lip_thickness * s.width_px,
                                    1.001 * std::abs(style.upper_skew) * s.upper_px);
  const double min_lower = std::max(style.min_lip_thickness * s.width_px,
                                    1.001 * std::abs(style.lower_skew) * s.lower_px);
  const double max_opening = std::max(0.0, s.upper_px + s.lower_px - min_upper - min_lower);
  if (s.opening_px > max_opening) s.opening_px = max_opening;
  const double thickness = s.upper_px + s.lower_px - s.opening_px;
  const double upper_lip =
      thickness < min_upper + min_lower  // too thin even closed: share what there is
          ? thickness * min_upper / (min_upper + min_lower)
          : std::clamp(style.upper_lip_share * thickness, min_upper, thickness - min_lower);
  out.inner_upper_mid_px = s.upper_px - upper_lip;
  out.inner_lower_mid_px = s.opening_px - out.inner_upper_mid_px;
  out.clamped = s.width_px != shape.width_px || s.upper_px != shape.upper_px ||
                s.lower_px != shape.lower_px || s.opening_px != shape.opening_px;
  out.drawn = s;
  out.half_width_px = s.width_px / 2.0;

  const Point2 axis{std::cos(pose.angle_rad), std::sin(pose.angle_rad)};
  const Point2 up{axis.y, -axis.x};
  auto to_image = [&](double x, double y) {
    return Point2{pose.centre_x_px + x * axis.x + y * up.x, pose.centre_y_px + x * axis.y + y * up.y};
  };
  const int n = style.samples_per_half;
  std::vector<double> u(2 * n + 1);
  for (int k = 0; k <= 2 * n; ++k) u[k] = SampleU(k, n);
  std::vector<MouthProfile> profile;
  profile.reserve(u.size());
  for (double uk : u) profile.push_back(ProfileAt(out, style, uk));
  for (size_t k = 0; k < u.size(); ++k) {
    const double x = u[k] * out.half_width_px;
    out.outer_upper.push_back(to_image(x, profile[k].outer_upper));
    out.outer_lower.push_back(to_image(x, profile[k].outer_lower));
    out.inner_upper.push_back(to_image(x, profile[k].inner_upper));
    out.inner_lower.push_back(to_image(x, profile[k].inner_lower));
  }

  // Upper teeth: from the inner upper lip down to an arched edge `teeth_show` below its
  // middle (at most 60 % of the opening, so a dark gap always shows under them), never
  // past the lower lip. Sharing the inner contour's vertices keeps the polygon exactly
  // inside the opening.
  if (s.opening_px > 0.0 && style.teeth_show > 0.0) {
    const double depth = std::min(style.teeth_show * s.width_px, 0.6 * s.opening_px);
    out.teeth_depth_px = depth;
    std::vector<double> gap(u.size());
    std::vector<double> bottom(u.size());
    for (size_t k = 0; k < u.size(); ++k) {
      const double edge = out.inner_upper_mid_px - depth * (1.0 - 0.35 * u[k] * u[k]);
      bottom[k] = std::max(edge, profile[k].inner_lower);
      // The dental arch is narrower than the mouth: no teeth in its corners.
      gap[k] = std::abs(u[k]) > kTeethHalfWidth ? -1.0 : profile[k].inner_upper - bottom[k];
    }
    size_t first = n, last = n;
    if (gap[n] > 0.0) {
      while (first > 0 && gap[first - 1] > 0.0) --first;
      while (last + 1 < u.size() && gap[last + 1] > 0.0) ++last;
      std::vector<Point2> top_line, bottom_line;
      auto crossing = [&](size_t inside, size_t outside) {
        const double t = gap[inside] / (gap[inside] - gap[outside]);
        const double x = (u[inside] + t * (u[outside] - u[inside])) * out.half_width_px;
        const double y = profile[inside].inner_upper +
                         t * (profile[outside].inner_upper - profile[inside].inner_upper);
        return to_image(x, y);
      };
      if (first > 0) out.teeth.push_back(crossing(first, first - 1));
      for (size_t k = first; k <= last; ++k) out.teeth.push_back(out.inner_upper[k]);
      if (last + 1 < u.size()) out.teeth.push_back(crossing(last, last + 1));
      for (size_t k = last + 1; k-- > first;) {
        out.teeth.push_back(to_image(u[k] * out.half_width_px, bottom[k]));
      }
    }
  }
  return out;
}

std::vector<Point2> OuterPolygon(const MouthOutline& outline) {
  std::vector<Point2> polygon = outline.outer_upper;
  polygon.insert(polygon.end(), outline.outer_lower.rbegin() + 1, outline.outer_lower.rend() - 1);
  return polygon;
}

std::vector<Point2> InnerPolygon(const MouthOutline& outline) {
  std::vector<Point2> polygon = outline.inner_upper;
  polygon.insert(polygon.end(), outline.inner_lower.rbegin() + 1, outline.inner_lower.rend() - 1);
  return polygon;
}

MouthMeasurement MeasureMouth(const MouthOutline& outline) {
  if (outline.outer_upper.size() < 2) throw std::invalid_argument("mouth contour is empty");
  const Point2 left = outline.outer_upper.front();
  const Point2 right = outline.outer_upper.back();
  const double width = std::hypot(right.x - left.x, right.y - left.y);
  if (!(width > 0.0)) throw std::invalid_argument("mouth corners coincide");
  const Point2 axis{(right.x - left.x) / width, (right.y - left.y) / width};
  const Point2 up{axis.y, -axis.x};
  const Point2 centre{(left.x + right.x) / 2.0, (left.y + right.y) / 2.0};
  MouthMeasurement m;
  m.pose = {centre.x, centre.y, std::atan2(axis.y, axis.x)};
  m.shape.width_px = width;
  m.shape.upper_px = HeightAtMiddle(outline.outer_upper, centre, axis, up);
  m.shape.lower_px = -HeightAtMiddle(outline.outer_lower, centre, axis, up);
  m.shape.opening_px = HeightAtMiddle(outline.inner_upper, centre, axis, up) -
                       HeightAtMiddle(outline.inner_lower, centre, axis, up);
  return m;
}

}  // namespace dvm::render
