#pragma once
// Internal to dvm_tracking: what the template fitter and the contour refinements share —
// the search coordinates, the mouth-aligned score patch and the template's geometry in it.
// Not a public interface: everything is in dvm::tracking::detail.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "tracking/lip_colour_model.h"
#include "tracking/lip_template.h"

namespace dvm::tracking::detail {

// Search coordinates, in the patch frame (px). Corners and midpoints are searched rather
// than centre, angle and heights: each then moves only the part of a contour it owns, so
// a coordinate search converges in a few sweeps.
enum Param {
  kLeftU, kRightU, kLeftV, kRightV,  // the two corners
  kTopV, kBottomV,                   // outer upper / lower midpoints
  kUpperQ, kLowerQ, kBow, kBlunt, kSkew,  // outer shape terms
  kInnerMid, kOpening,               // inner gap centre offset below the corner line, gap
  kInnerHalf, kInnerQ,               // inner corners, inner shape
  kParamCount
};
using Params = std::array<double, kParamCount>;

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kMinHeightPx = 0.5;
constexpr double kMinLipPx = 0.5;
// A lip is at least this share of its outer height thick at the middle, so the inner
// contour may not swallow a lip that is darker than the other (a thin dark upper lip) —
// but need not be thicker than this share of the half-width: a wide-open jaw stretches
// the lips thin (a 60 px mouth's "a": the lower lip 3.5 px of 25, and with a fuller
// opening both lips 1.5 px, the renderer's thinnest, 0.025 of the width).
constexpr double kMinLipShare = 0.2;
constexpr double kMinLipHalfWidthShare = 0.05;

inline double MinLip(double height, double half_width) {
  return std::max(kMinLipPx, std::min(kMinLipShare * height, kMinLipHalfWidthShare * half_width));
}
constexpr double kSmallOpeningPx = 3.0;

// The aligned patch: pixel (i, j) has its centre at u = (i − ci)·step, v = (j − cj)·step in
// the patch frame (origin centre_x/y, axes along angle). Scores are stored column-major.
struct Patch {
  double centre_x = 0, centre_y = 0, angle = 0, step = 1;
  int cols = 0, rows = 0;
  double ci = 0, cj = 0;
  std::vector<float> s, t;      // lip-vs-skin, interior-vs-lip scores
  std::vector<float> m;         // s clamped to [−1, 1]: mouth (lip or interior) vs skin
  std::vector<double> ps, pt, pm;  // trapezoid prefix sums down each column
  std::vector<float> ds, dt;    // central differences down each column
  cv::Mat bgr;                  // the frame resampled on the patch grid (CV_8UC3, row j, column i)

  double U(int i) const { return (i - ci) * step; }
  double Row(double v) const { return v / step + cj; }
};

// The integral of a column's values from row 0 to fractional row r (trapezoids, values
// linear between rows; extended flat beyond the ends).
inline double Prefix(const std::vector<float>& values, const std::vector<double>& prefix, int rows,
              int column, double r) {
  const size_t base = static_cast<size_t>(column) * rows;
  if (r <= 0.0) return values[base] * r;
  if (r >= rows - 1) return prefix[base + rows - 1] + values[base + rows - 1] * (r - (rows - 1));
  const int j = static_cast<int>(r);
  const double tau = r - j;
  const double a = values[base + j], b = values[base + j + 1];
  return prefix[base + j] + a * tau + 0.5 * (b - a) * tau * tau;
}

// A column's value at fractional row r, linearly interpolated.
inline double Sample(const std::vector<float>& values, int rows, int column, double r) {
  const size_t base = static_cast<size_t>(column) * rows;
  if (r <= 0.0) return values[base];
  if (r >= rows - 1) return values[base + rows - 1];
  const int j = static_cast<int>(r);
  const double tau = r - j;
  return values[base + j] * (1.0 - tau) + values[base + j + 1] * tau;
}

// Warps the frame into the patch around `lips` and scores every pixel with `colours`: one
// patch pixel per image pixel up to mouths 120 px wide, fewer beyond (for the search's
// speed), unless `full_resolution`.
Patch BuildPatch(const cv::Mat& bgr, const LipColourModel& colours, const LipTemplate& lips,
                 bool full_resolution = false);

// The template in the patch frame, derived from search coordinates.
struct Geometry {
  double du, dv, cos_a, sin_a, half, upper, lower;
  double upper_q, lower_q, bow, blunt, skew;
  double inner_upper, inner_lower, inner_half, inner_q;
};

Geometry FromParams(const Params& x);
Params ToParams(const LipTemplate& lips, const Patch& patch);
LipTemplate ToTemplate(const Params& x, const Patch& patch);

enum class Curve { kUpper, kLower, kInnerUpper, kInnerLower };

// Local v of a curve at local u'.
inline double CurveV(const Geometry& g, Curve curve, double u) {
  switch (curve) {
    case Curve::kUpper: return -g.upper * OuterShape(u / g.half, g.upper_q, g.bow, g.blunt, g.skew);
    case Curve::kLower: return g.lower * OuterShape(u / g.half, g.lower_q, 0.0, g.blunt, g.skew);
    case Curve::kInnerUpper: return -g.inner_upper * InnerShape(u / g.inner_half, g.inner_q, g.skew);
    case Curve::kInnerLower: return g.inner_lower * InnerShape(u / g.inner_half, g.inner_q, g.skew);
  }
  return 0.0;
}

// Patch v where the curve crosses patch column u (one fixed-point step for the rotation);
// *local_u receives the local u' of the crossing.
inline double ColumnV(const Geometry& g, Curve curve, double u, double* local_u) {
  const double u0 = (u - g.du) / g.cos_a;
  const double v0 = CurveV(g, curve, u0);
  const double u1 = (u - g.du + v0 * g.sin_a) / g.cos_a;
  const double v1 = CurveV(g, curve, u1);
  if (local_u != nullptr) *local_u = u0;
  return g.dv + u1 * g.sin_a + v1 * g.cos_a;
}

// The crossings of one curve with patch columns first..last, as ColumnV gives them: patch
// rows into rows[0 .. last − first], local u' into local_u (may be null). Branch-free so
// that the compiler vectorises it: the fitter's energies call it thousands of times a frame.
void ColumnRows(const Geometry& g, Curve curve, const Patch& patch, int first, int last,
                double* rows, double* local_u);

struct Bounds {
  Params lo, hi;
};

// Coordinate search with parabolic steps on the coordinates listed in `active`.
template <typename EnergyFn>
int CoordinateSearch(const EnergyFn& energy, const Bounds& bounds,
                     const std::vector<int>& active, const Params& first_step,
                     const Params& min_step, int max_evaluations, Params* x) {
  Params step = first_step;
  double e0 = energy(*x);
  int evaluations = 1;
  auto try_at = [&](int k, double value, double* e) {
    Params y = *x;
    y[k] = std::clamp(value, bounds.lo[k], bounds.hi[k]);
    *e = energy(y);
    ++evaluations;
    return y[k];
  };
  while (evaluations < max_evaluations) {
    bool active_left = false;
    for (int k : active) {
      if (step[k] < min_step[k]) continue;
      active_left = true;
      const double h = step[k];
      double ep, em;
      const double xp = try_at(k, (*x)[k] + h, &ep);
      const double xm = try_at(k, (*x)[k] - h, &em);
      double best_value = (*x)[k], best_e = e0;
      if (ep > best_e) { best_e = ep; best_value = xp; }
      if (em > best_e) { best_e = em; best_value = xm; }
      const double curvature = em - 2.0 * e0 + ep;
      if (curvature < 0.0 && std::isfinite(curvature)) {
        const double offset = std::clamp(0.5 * h * (em - ep) / curvature, -4.0 * h, 4.0 * h);
        double ev;
        const double xv = try_at(k, (*x)[k] + offset, &ev);
        if (ev > best_e) { best_e = ev; best_value = xv; }
      }
      const double moved = std::abs(best_value - (*x)[k]);
      if (best_e > e0) {
        (*x)[k] = best_value;
        e0 = best_e;
        step[k] = moved >= 0.99 * h ? std::min(2.0 * h, 8.0 * first_step[k]) : std::max(moved, 0.3 * h);
      } else {
        step[k] = 0.3 * h;
      }
    }
    if (!active_left) break;
  }
  return evaluations;
}

}  // namespace dvm::tracking::detail
