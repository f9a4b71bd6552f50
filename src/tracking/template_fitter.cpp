#include "tracking/template_fitter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace dvm::tracking {
namespace {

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
// A lip is at least this share of its outer height thick at the middle: the inner
// contour may not swallow a lip that is darker than the other (a thin dark upper lip).
constexpr double kMinLipShare = 0.2;

double MinLip(double height) { return std::max(kMinLipPx, kMinLipShare * height); }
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

  double U(int i) const { return (i - ci) * step; }
  double Row(double v) const { return v / step + cj; }
};

double Prefix(const std::vector<float>& values, const std::vector<double>& prefix, int rows,
              int column, double r) {
  const size_t base = static_cast<size_t>(column) * rows;
  if (r <= 0.0) return values[base] * r;
  if (r >= rows - 1) return prefix[base + rows - 1] + values[base + rows - 1] * (r - (rows - 1));
  const int j = static_cast<int>(r);
  const double tau = r - j;
  const double a = values[base + j], b = values[base + j + 1];
  return prefix[base + j] + a * tau + 0.5 * (b - a) * tau * tau;
}

double Sample(const std::vector<float>& values, int rows, int column, double r) {
  const size_t base = static_cast<size_t>(column) * rows;
  if (r <= 0.0) return values[base];
  if (r >= rows - 1) return values[base + rows - 1];
  const int j = static_cast<int>(r);
  const double tau = r - j;
  return values[base + j] * (1.0 - tau) + values[base + j + 1] * tau;
}

void Differences(const std::vector<float>& values, int cols, int rows, std::vector<float>* out) {
  out->assign(values.size(), 0.0f);
  for (int i = 0; i < cols; ++i) {
    const size_t base = static_cast<size_t>(i) * rows;
    for (int j = 0; j < rows; ++j) {
      const int lo = std::max(0, j - 1), hi = std::min(rows - 1, j + 1);
      (*out)[base + j] = (values[base + hi] - values[base + lo]) / static_cast<float>(std::max(1, hi - lo));
    }
  }
}

Patch BuildPatch(const cv::Mat& bgr, const LipColourModel& colours, const LipTemplate& lips) {
  Patch patch;
  const double hw = lips.half_width_px;
  patch.step = std::max(1.0, hw / 60.0);
  patch.centre_x = lips.centre_x_px;
  patch.centre_y = lips.centre_y_px;
  patch.angle = lips.angle_rad;
  const double margin_u = std::max(6.0, 0.35 * hw);
  const double margin_v = std::max(6.0, 0.45 * hw);
  const double top = lips.outer_upper_px + margin_v;
  const double bottom = lips.outer_lower_px + margin_v;
  patch.cols = static_cast<int>(std::ceil(2.0 * (hw + margin_u) / patch.step)) + 1;
  patch.rows = static_cast<int>(std::ceil((top + bottom) / patch.step)) + 1;
  patch.ci = 0.5 * (patch.cols - 1);
  patch.cj = top / patch.step;
  const double c = std::cos(patch.angle) * patch.step, s = std::sin(patch.angle) * patch.step;
  // patch (i, j) → image: centre + (i − ci)·step·e_u + (j − cj)·step·e_v
  cv::Matx23d map(c, -s, patch.centre_x - c * patch.ci + s * patch.cj,
                  s, c, patch.centre_y - s * patch.ci - c * patch.cj);
  cv::Mat aligned;
  cv::warpAffine(bgr, aligned, cv::Mat(map), cv::Size(patch.cols, patch.rows),
                 cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  cv::Mat s_map, t_upper, t_lower;
  colours.Score(aligned, &s_map, &t_upper, &t_lower);
  const size_t n = static_cast<size_t>(patch.cols) * patch.rows;
  patch.s.resize(n);
  patch.t.resize(n);
  patch.ps.resize(n);
  patch.pt.resize(n);
  patch.m.resize(n);
  patch.pm.resize(n);
  // Above the gap's centre line (as the starting template has it) the interior is read
  // against the upper lip, below it against the lower.
  std::vector<double> split_row(static_cast<size_t>(patch.cols));
  for (int i = 0; i < patch.cols; ++i) {
    const double u = patch.U(i);
    const double mid = 0.5 * (ContourV(lips, Contour::kInnerUpper, u) + ContourV(lips, Contour::kInnerLower, u));
    split_row[static_cast<size_t>(i)] = patch.Row(mid);
  }
  for (int j = 0; j < patch.rows; ++j) {
    const float* sr = s_map.ptr<float>(j);
    const float* upper = t_upper.ptr<float>(j);
    const float* lower = t_lower.ptr<float>(j);
    for (int i = 0; i < patch.cols; ++i) {
      patch.s[static_cast<size_t>(i) * patch.rows + j] = sr[i];
      patch.t[static_cast<size_t>(i) * patch.rows + j] = j < split_row[static_cast<size_t>(i)] ? upper[i] : lower[i];
    }
  }
  for (int i = 0; i < patch.cols; ++i) {
    const size_t base = static_cast<size_t>(i) * patch.rows;
    patch.ps[base] = 0.0;
    patch.pt[base] = 0.0;
    patch.pm[base] = 0.0;
    for (int j = 0; j < patch.rows; ++j) patch.m[base + j] = std::clamp(patch.s[base + j], -1.0f, 1.0f);
    for (int j = 1; j < patch.rows; ++j) {
      patch.ps[base + j] = patch.ps[base + j - 1] + 0.5 * (patch.s[base + j - 1] + patch.s[base + j]);
      patch.pm[base + j] = patch.pm[base + j - 1] + 0.5 * (patch.m[base + j - 1] + patch.m[base + j]);
    }
  }
  // A thin lip-grey line inside the mouth (where bright teeth meet the dark behind them)
  // would split the interior in two: a pixel with interior 2 px above and below is interior.
  const int gap = std::max(1, static_cast<int>(std::lround(2.0 / patch.step)));
  std::vector<float> filled = patch.t;
  for (int i = 0; i < patch.cols; ++i) {
    const size_t base = static_cast<size_t>(i) * patch.rows;
    for (int j = gap; j + gap < patch.rows; ++j) {
      const float around = std::min(patch.t[base + j - gap], patch.t[base + j + gap]);
      if (around > 0.3f) filled[base + j] = std::max(patch.t[base + j], around);
    }
  }
  patch.t.swap(filled);
  for (int i = 0; i < patch.cols; ++i) {
    const size_t base = static_cast<size_t>(i) * patch.rows;
    for (int j = 1; j < patch.rows; ++j) {
      patch.pt[base + j] = patch.pt[base + j - 1] + 0.5 * (patch.t[base + j - 1] + patch.t[base + j]);
    }
  }
  Differences(patch.s, patch.cols, patch.rows, &patch.ds);
  Differences(patch.t, patch.cols, patch.rows, &patch.dt);
  return patch;
}

// The template in the patch frame, derived from search coordinates.
struct Geometry {
  double du, dv, cos_a, sin_a, half, upper, lower;
  double upper_q, lower_q, bow, blunt, skew;
  double inner_upper, inner_lower, inner_half, inner_q;
};

Geometry FromParams(const Params& x) {
  Geometry g{};
  g.du = 0.5 * (x[kLeftU] + x[kRightU]);
  g.dv = 0.5 * (x[kLeftV] + x[kRightV]);
  const double du = x[kRightU] - x[kLeftU], dv = x[kRightV] - x[kLeftV];
  g.half = 0.5 * std::hypot(du, dv);
  g.cos_a = du / (2.0 * g.half);
  g.sin_a = dv / (2.0 * g.half);
  g.upper = (g.dv - x[kTopV]) / g.cos_a;
  g.lower = (x[kBottomV] - g.dv) / g.cos_a;
  g.upper_q = x[kUpperQ];
  g.lower_q = x[kLowerQ];
  g.bow = x[kBow];
  g.blunt = x[kBlunt];
  g.skew = x[kSkew];
  g.inner_upper = 0.5 * x[kOpening] - x[kInnerMid];
  g.inner_lower = 0.5 * x[kOpening] + x[kInnerMid];
  g.inner_half = x[kInnerHalf];
  g.inner_q = x[kInnerQ];
  return g;
}

Params ToParams(const LipTemplate& lips, const Patch& patch) {
  const double c = std::cos(patch.angle), s = std::sin(patch.angle);
  const double ex = lips.centre_x_px - patch.centre_x, ey = lips.centre_y_px - patch.centre_y;
  const double du = ex * c + ey * s, dv = -ex * s + ey * c;
  const double a = lips.angle_rad - patch.angle;
  const double ca = std::cos(a), sa = std::sin(a);
  Params x{};
  x[kLeftU] = du - lips.half_width_px * ca;
  x[kRightU] = du + lips.half_width_px * ca;
  x[kLeftV] = dv - lips.half_width_px * sa;
  x[kRightV] = dv + lips.half_width_px * sa;
  x[kTopV] = dv - lips.outer_upper_px * ca;
  x[kBottomV] = dv + lips.outer_lower_px * ca;
  x[kUpperQ] = lips.upper_quartic;
  x[kLowerQ] = lips.lower_quartic;
  x[kBow] = lips.bow;
  x[kBlunt] = lips.corner_bluntness;
  x[kSkew] = lips.skew;
  x[kInnerMid] = 0.5 * (lips.inner_lower_px - lips.inner_upper_px);
  x[kOpening] = std::max(0.0, lips.inner_upper_px + lips.inner_lower_px);
  x[kInnerHalf] = lips.inner_half_width_px;
  x[kInnerQ] = lips.inner_quartic;
  return x;
}

LipTemplate ToTemplate(const Params& x, const Patch& patch) {
  const Geometry g = FromParams(x);
  const double c = std::cos(patch.angle), s = std::sin(patch.angle);
  LipTemplate lips;
  lips.centre_x_px = patch.centre_x + g.du * c - g.dv * s;
  lips.centre_y_px = patch.centre_y + g.du * s + g.dv * c;
  lips.angle_rad = patch.angle + std::atan2(g.sin_a, g.cos_a);
  lips.half_width_px = g.half;
  lips.outer_upper_px = g.upper;
  lips.outer_lower_px = g.lower;
  lips.inner_upper_px = g.inner_upper;
  lips.inner_lower_px = g.inner_lower;
  lips.inner_half_width_px = g.inner_half;
  lips.upper_quartic = g.upper_q;
  lips.lower_quartic = g.lower_q;
  lips.inner_quartic = g.inner_q;
  lips.bow = g.bow;
  lips.corner_bluntness = g.blunt;
  lips.skew = g.skew;
  return lips;
}

enum class Curve { kUpper, kLower, kInnerUpper, kInnerLower };

// Local v of a curve at local u'.
double CurveV(const Geometry& g, Curve curve, double u) {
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
double ColumnV(const Geometry& g, Curve curve, double u, double* local_u) {
  const double u0 = (u - g.du) / g.cos_a;
  const double v0 = CurveV(g, curve, u0);
  const double u1 = (u - g.du + v0 * g.sin_a) / g.cos_a;
  const double v1 = CurveV(g, curve, u1);
  if (local_u != nullptr) *local_u = u0;
  return g.dv + u1 * g.sin_a + v1 * g.cos_a;
}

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

// Tries one quantity at evenly spaced values in [lo, hi] (set through `assign`) and keeps
// the best, when better: the coordinate search alone would stop at the first ridge (a
// grey line between teeth and the dark, or a lip that moved far since the last frame).
template <typename EnergyFn, typename AssignFn>
int Scan(const EnergyFn& energy, const AssignFn& assign, double lo, double hi,
         double spacing, Params* x) {
  double best = energy(*x);
  Params best_x = *x;
  int evaluations = 1;
  for (double value = lo; value <= hi; value += spacing) {
    Params y = *x;
    assign(value, &y);
    const double e = energy(y);
    ++evaluations;
    if (e > best) {
      best = e;
      best_x = y;
    }
  }
  *x = best_x;
  return evaluations;
}

class Energy {
 public:
  Energy(const Patch& patch, const FitOptions& options, const Params* prior, double half_width)
      : patch_(patch), options_(options), prior_(prior) {
    const double position = 1.0 + 0.1 * half_width;
    sigma_ = {position, position, position, position, position, position,
              0.2, 0.2, 0.3, 0.2, 0.1,
              position, 1.0 + 0.3 * half_width, 0.15 * half_width + 1.0, 0.2};
  }

  double Outer(const Params& x) const {
    const Geometry g = FromParams(x);
    if (!(g.half > 2.0) || g.upper < kMinHeightPx || g.lower < kMinHeightPx || g.cos_a < 0.5) {
      return kNegInf;
    }
    double total = 0.0;
    const double step = patch_.step;
    const double edge = options_.edge_weight / step;
    const int first = std::max(0, static_cast<int>(std::floor(std::min(x[kLeftU], x[kRightU]) / step + patch_.ci)) - 1);
    const int last = std::min(patch_.cols - 1, static_cast<int>(std::ceil(std::max(x[kLeftU], x[kRightU]) / step + patch_.ci)) + 1);
    for (int i = first; i <= last; ++i) {
      double local_u;
      const double v_top = ColumnV(g, Curve::kUpper, patch_.U(i), &local_u);
      const double coverage = std::clamp((g.half - std::abs(local_u)) / step + 0.5, 0.0, 1.0);
      if (coverage <= 0.0) continue;
      const double v_bottom = ColumnV(g, Curve::kLower, patch_.U(i), nullptr);
      const double r_top = patch_.Row(v_top), r_bottom = patch_.Row(v_bottom);
      const double region = Prefix(patch_.s, patch_.ps, patch_.rows, i, r_bottom) -
                            Prefix(patch_.s, patch_.ps, patch_.rows, i, r_top);
      const double edges = Sample(patch_.ds, patch_.rows, i, r_top) -
                           Sample(patch_.ds, patch_.rows, i, r_bottom);
      total += coverage * step * (region * step + edge * edges);
    }
    return total - Prior(x, 0, kInnerMid);
  }

  // Caches the outer contours for Inner(); call after the outer search.
  void FixOuter(const Params& x) {
    const Geometry g = FromParams(x);
    top_.assign(static_cast<size_t>(patch_.cols), 0.0);
    bottom_.assign(static_cast<size_t>(patch_.cols), 0.0);
    for (int i = 0; i < patch_.cols; ++i) {
      top_[static_cast<size_t>(i)] = patch_.Row(ColumnV(g, Curve::kUpper, patch_.U(i), nullptr));
      bottom_[static_cast<size_t>(i)] = patch_.Row(ColumnV(g, Curve::kLower, patch_.U(i), nullptr));
    }
  }

  double Inner(const Params& x) const {
    const Geometry g = FromParams(x);
    if (g.inner_half > g.half || g.inner_half < 1.0) return kNegInf;
    // The inner midpoints stay inside the outer ones (lips at least kMinLipPx thick).
    if (g.inner_upper > g.upper - MinLip(g.upper) || g.inner_lower > g.lower - MinLip(g.lower)) return kNegInf;
    double total = 0.0;
    const double step = patch_.step;
    const double edge = options_.edge_weight / step;
    const double lip = kMinLipPx / step;
    const double centre = g.du / step + patch_.ci;
    const double span = g.inner_half * g.cos_a / step + 1.0;
    const int first = std::max(0, static_cast<int>(std::floor(centre - span)));
    const int last = std::min(patch_.cols - 1, static_cast<int>(std::ceil(centre + span)));
    for (int i = first; i <= last; ++i) {
      double local_u;
      double r_top = patch_.Row(ColumnV(g, Curve::kInnerUpper, patch_.U(i), &local_u));
      const double coverage = std::clamp((g.inner_half - std::abs(local_u)) / step + 0.5, 0.0, 1.0);
      if (coverage <= 0.0) continue;
      double r_bottom = patch_.Row(ColumnV(g, Curve::kInnerLower, patch_.U(i), nullptr));
      r_top = std::max(r_top, top_[static_cast<size_t>(i)] + lip);
      r_bottom = std::min(r_bottom, bottom_[static_cast<size_t>(i)] - lip);
      if (r_bottom <= r_top) continue;
      const double region = Prefix(patch_.t, patch_.pt, patch_.rows, i, r_bottom) -
                            Prefix(patch_.t, patch_.pt, patch_.rows, i, r_top);
      const double edges = Sample(patch_.dt, patch_.rows, i, r_top) -
                           Sample(patch_.dt, patch_.rows, i, r_bottom);
      total += coverage * step * (region * step + edge * edges);
    }
    return total - Prior(x, kInnerMid, kParamCount);
  }

 private:
  double Prior(const Params& x, int from, int to) const {
    double penalty = 0.0;
    // Shape terms are also held weakly towards the plain parabola.
    for (int k : {kUpperQ, kLowerQ, kBow, kBlunt, kSkew, kInnerQ}) {
      if (k >= from && k < to) penalty += 0.5 * (x[k] / 0.5) * (x[k] / 0.5);
    }
    if (prior_ == nullptr || options_.prior_weight <= 0.0) return penalty;
    for (int k = from; k < to; ++k) {
      const double z = (x[k] - (*prior_)[k]) / sigma_[k];
      penalty += options_.prior_weight * z * z;
    }
    return penalty;
  }

  const Patch& patch_;
  const FitOptions& options_;
  const Params* prior_;
  Params sigma_;
  std::vector<double> top_, bottom_;
};

Bounds MakeBounds(const Params& x) {
  Bounds b;
  const double inf = std::numeric_limits<double>::infinity();
  b.lo.fill(-inf);
  b.hi.fill(inf);
  b.lo[kUpperQ] = b.lo[kLowerQ] = b.lo[kInnerQ] = -0.6;
  b.hi[kUpperQ] = b.hi[kLowerQ] = b.hi[kInnerQ] = 0.24;
  b.lo[kBow] = -0.2;
  b.hi[kBow] = 1.0;
  b.lo[kBlunt] = 0.0;
  b.hi[kBlunt] = 1.0;
  b.lo[kSkew] = -0.3;
  b.hi[kSkew] = 0.3;
  b.lo[kOpening] = 0.0;
  const Geometry g = FromParams(x);
  b.hi[kOpening] = 2.0 * (g.upper + g.lower);
  b.lo[kInnerHalf] = 0.3 * g.half;
  b.hi[kInnerHalf] = g.half;
  return b;
}

Params Steps(double half_width, double scale) {
  const double p = scale * std::max(0.5, 0.02 * half_width);
  return {p, p, p, p, p, p, 0.05 * scale, 0.05 * scale, 0.1 * scale, 0.1 * scale, 0.03 * scale,
          p, p, 2.0 * p, 0.05 * scale};
}

// Sub-pixel v offset (rows) that best places one contour over the central columns alone.
double RefineCentre(const Patch& patch, const Geometry& g, Curve curve, const FitOptions& options) {
  const bool outer = curve == Curve::kUpper || curve == Curve::kLower;
  const std::vector<float>& values = outer ? patch.s : patch.t;
  const std::vector<double>& prefix = outer ? patch.ps : patch.pt;
  const std::vector<float>& slope = outer ? patch.ds : patch.dt;
  // Moving the upper boundary down loses score above it: the sign says which side is inside.
  const double sign = (curve == Curve::kUpper || curve == Curve::kInnerUpper) ? -1.0 : 1.0;
  const double reach = std::max(1.0 * patch.step, 0.12 * g.half);
  std::vector<int> columns;
  std::vector<double> rows;
  for (int i = 0; i < patch.cols; ++i) {
    double local_u;
    const double v = ColumnV(g, curve, patch.U(i), &local_u);
    if (std::abs(local_u) <= reach) {
      columns.push_back(i);
      rows.push_back(patch.Row(v));
    }
  }
  if (columns.empty()) return 0.0;
  const double edge = options.edge_weight / patch.step;
  auto energy = [&](const Params& d) {
    double total = 0.0;
    for (size_t c = 0; c < columns.size(); ++c) {
      const double r = rows[c] + d[0];
      total += sign * Prefix(values, prefix, patch.rows, columns[c], r) * patch.step -
               sign * edge * Sample(slope, patch.rows, columns[c], r);
    }
    return total;
  };
  Params d{};
  Bounds bounds;
  bounds.lo.fill(0.0);
  bounds.hi.fill(0.0);
  const double limit = 2.5 / patch.step;
  bounds.lo[0] = -limit;
  bounds.hi[0] = limit;
  Params first{}, least{};
  first[0] = 0.5 / patch.step;
  least[0] = 0.005 / patch.step;
  CoordinateSearch(energy, bounds, {0}, first, least, 60, &d);
  return d[0];
}

// A corner re-measured from the columns near it alone. Each column's "mouth mass" (the
// integral of (s + 1)/2, s clamped to [−1, 1], over a fixed band about the corner line:
// the mouth's thickness in px there, lips and interior alike) is preserved by blur and by chroma subsampling, which both eat the thin tip
// of the lip contour itself. Near the corner the thickness grows as
// k·((1−a)·d·(1 − c·d/R) + a·√(d·R)) with the distance d from the tip (a = 0 a pointed
// corner, a = 1 an ellipse's round end; c lets the sides bow over the window R); blurred by a Gaussian of σ across the tip, plus a baseline, it is fitted by least
// squares to the columns from 6 px beyond the tip to R inside (R = 4 to 6 px). side = +1 for the right
// corner, −1 for the left; returns the tip in the patch frame (u, v), v from the columns'
// centroids (see the end).
cv::Point2d RefineCorner(const Patch& patch, const Geometry& g, double side) {
  const double tilt = g.sin_a / g.cos_a;
  const cv::Point2d corner(g.du + side * g.half * g.cos_a, g.dv + side * g.half * g.sin_a);
  // A short window (4 to 6 px): further in, a lip's own curvature and the inner corner
  // bend the profile in ways the tip model does not follow, and they pull the tip in.
  const double reach = std::clamp(0.25 * g.half, 4.0, 6.0);
  const double inner_u = corner.x - side * reach * g.cos_a;
  const double top_in = ColumnV(g, Curve::kUpper, inner_u, nullptr);
  const double bottom_in = ColumnV(g, Curve::kLower, inner_u, nullptr);
  const double line_in = corner.y - side * reach * g.sin_a;
  const double above = line_in - top_in + 3.0, below = bottom_in - line_in + 3.0;
  std::vector<double> d0, mass;
  std::vector<std::vector<double>> coverage;  // per column: mouth cover (0 to 1) per row
  const int band_above = static_cast<int>(std::ceil(above / patch.step));
  const int band_rows = band_above + static_cast<int>(std::ceil(below / patch.step)) + 1;
  for (int i = 0; i < patch.cols; ++i) {
    const double u = patch.U(i);
    const double d = side * (corner.x - u);
    if (d < -6.0 || d > reach) continue;
    const double line = corner.y + (u - corner.x) * tilt;
    const double r0 = patch.Row(line - above), r1 = patch.Row(line + below);
    double integral = Prefix(patch.m, patch.pm, patch.rows, i, r1) -
                      Prefix(patch.m, patch.pm, patch.rows, i, r0);
    // The fitted interior counts as mouth whatever its colour (teeth, dark, and the grey
    // where they meet).
    const double r_iu = std::clamp(patch.Row(ColumnV(g, Curve::kInnerUpper, u, nullptr)), r0, r1);
    const double r_il = std::clamp(patch.Row(ColumnV(g, Curve::kInnerLower, u, nullptr)), r0, r1);
    if (r_il > r_iu) {
      integral += (r_il - r_iu) - (Prefix(patch.m, patch.pm, patch.rows, i, r_il) -
                                   Prefix(patch.m, patch.pm, patch.rows, i, r_iu));
    }
    d0.push_back(d);
    mass.push_back(0.5 * (integral + (r1 - r0)) * patch.step);
    // The column's mouth cover, row by row from the corner line (for the tip's v).
    const double r_line = patch.Row(line);
    std::vector<double> cover(band_rows);
    for (int t = 0; t < band_rows; ++t) {
      const double r = r_line + (t - band_above);
      cover[t] = (r >= r_iu && r <= r_il) ? 1.0 : 0.5 * (Sample(patch.m, patch.rows, i, r) + 1.0);
    }
    coverage.push_back(std::move(cover));
  }
  if (d0.size() < 6) return corner;
  // The thickness profile is linear in slope and baseline: for given tip, roundness, blur
  // and bend those two are solved in closed form, and only the four shape numbers are
  // searched: tip and roundness first on a coarse grid (a pointed tip moved outwards is a
  // local optimum of a plain coordinate search on a round corner), then all four by
  // coordinate search from the best grid point.
  enum { kTip, kRound, kSigma, kBend };
  constexpr int kTaps = 7;
  double tap_z[kTaps], tap_w[kTaps], tap_sum = 0.0;
  for (int t = 0; t < kTaps; ++t) {  // Gaussian blur across the tip, ±2σ
    tap_z[t] = -2.0 + 4.0 * t / (kTaps - 1);
    tap_w[t] = std::exp(-0.5 * tap_z[t] * tap_z[t]);
    tap_sum += tap_w[t];
  }
  const size_t n = d0.size();
  double mass_mean = 0.0;
  for (double m : mass) mass_mean += m;
  mass_mean /= static_cast<double>(n);
  std::vector<double> model(n);
  auto energy = [&](const Params& p) {
    double model_mean = 0.0;
    for (size_t k = 0; k < n; ++k) {
      double value = 0.0;
      for (int t = 0; t < kTaps; ++t) {
        const double d = std::max(0.0, d0[k] + p[kTip] + tap_z[t] * p[kSigma]);
        value += tap_w[t] * ((1.0 - p[kRound]) * d * (1.0 - p[kBend] * d / reach) +
                             p[kRound] * std::sqrt(d * reach));
      }
      model[k] = value / tap_sum;
      model_mean += model[k];
    }
    model_mean /= static_cast<double>(n);
    double sxy = 0.0, sxx = 0.0;
    for (size_t k = 0; k < n; ++k) {
      sxy += (model[k] - model_mean) * (mass[k] - mass_mean);
      sxx += (model[k] - model_mean) * (model[k] - model_mean);
    }
    const double slope = std::max(0.02, sxx > 1e-12 ? sxy / sxx : 0.02);
    const double base = std::clamp(mass_mean - slope * model_mean, -2.0, 2.0);
    double error = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const double residual = mass[k] - base - slope * model[k];
      error += residual * residual;
    }
    return -error;
  };
  Bounds bounds;
  bounds.lo.fill(0.0);
  bounds.hi.fill(0.0);
  bounds.lo[kTip] = -0.15 * g.half - 1.0;
  bounds.hi[kTip] = 0.15 * g.half + 1.0;
  {
    // Roundness is read near what the whole contour says (the template's corner
    // bluntness, which a round-ended mouth raises to about 0.3 and a pointed one leaves
    // near 0): at the tip alone a round end and a pointed one further out look alike.
    const double expected = std::clamp(3.0 * g.blunt, 0.0, 1.0);
    bounds.lo[kRound] = std::max(0.0, expected - 0.15);
    bounds.hi[kRound] = std::min(1.0, expected + 0.15);
  }
  // The blur across the tip is held near a typical camera's (lens, sensor, resampling
  // and the column's own width): left free, it trades off against roundness and tip
  // position, and a pointed corner then reads as a rounder one further in.
  constexpr double kTipBlur = 0.8;
  bounds.lo[kSigma] = 0.7;
  bounds.hi[kSigma] = 0.9;
  bounds.lo[kBend] = -0.5;
  bounds.hi[kBend] = 0.5;
  Params x{};
  double best = kNegInf;
  for (double tip = std::max(bounds.lo[kTip], -4.0); tip <= std::min(bounds.hi[kTip], 4.0); tip += 0.5) {
    for (double round : {bounds.lo[kRound], 0.5 * (bounds.lo[kRound] + bounds.hi[kRound]), bounds.hi[kRound]}) {
      Params p{};
      p[kTip] = tip;
      p[kRound] = round;
      p[kSigma] = kTipBlur;
      const double e = energy(p);
      if (e > best) {
        best = e;
        x = p;
      }
    }
  }
  Params first{}, least{};
  first[kTip] = 0.25;
  first[kRound] = 0.15;
  first[kSigma] = 0.1;
  first[kBend] = 0.1;
  least[kTip] = least[kRound] = least[kSigma] = least[kBend] = 0.005;
  CoordinateSearch(energy, bounds, {kTip, kRound, kSigma, kBend}, first, least, 400, &x);
  // Positive kTip moves the tip outwards (d is measured inwards from the old tip).
  const double u = corner.x + side * x[kTip];
  const double on_line = corner.y + (u - corner.x) * tilt;
  // The tip's v from the centroids of the columns inside it (a mouth whose lower lip
  // leaves the corner more steeply than its upper has its tip above the band's middle).
  // Both lips' extents grow alike from the tip, pointed or round, so a column's centroid
  // is off the tip by a fixed share of its thickness: fitted on the thickness, weighted
  // by it, the line's value at zero thickness is the tip's (at most 2 px off the line).
  // What skin scores leak into the band, row by row, is measured on the columns beyond
  // the tip; a column's own coverage c then shows as c + (1 − c)·leak.
  std::vector<double> leak(band_rows, 0.0);
  int leak_n = 0;
  for (size_t k = 0; k < n; ++k) {
    if (d0[k] + x[kTip] >= -1.5) continue;
    for (int t = 0; t < band_rows; ++t) leak[t] += coverage[k][t];
    ++leak_n;
  }
  for (double& l : leak) l = leak_n > 0 ? std::clamp(l / leak_n, 0.0, 0.8) : 0.0;
  double sw = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    if (mass[k] < 0.5) continue;
    double own = 0.0, moment = 0.0;
    for (int t = 0; t < band_rows; ++t) {
      const double c = std::max(0.0, (coverage[k][t] - leak[t]) / (1.0 - leak[t]));
      own += c;
      moment += c * (t - band_above) * patch.step;
    }
    if (own < 0.5 / patch.step) continue;
    const double thick = mass[k], w = mass[k];
    const double y = moment / own;
    sw += w;
    sx += w * thick;
    sy += w * y;
    sxx += w * thick * thick;
    sxy += w * thick * y;
  }
  double v = on_line;
  const double det = sw * sxx - sx * sx;
  if (sw > 0.0 && det > 1e-9 * sw * sw) {
    const double intercept = (sxx * sy - sx * sxy) / det;
    v = on_line + std::clamp(intercept, -2.0, 2.0);
  }
  return {u, v};
}

// The interior's dark (or bright) mass across the gap at the centre, in px: for a thin gap
// blur spreads the darkness but keeps its integral. Measured against the lip level just
// outside the window on each side, so lip shading near the gap does not count.
double OpeningFromMass(const Patch& patch, const Geometry& g) {
  const double upper_lip = g.upper - g.inner_upper, lower_lip = g.lower - g.inner_lower;
  const double guard = std::clamp(0.6 * std::min(upper_lip, lower_lip) - 1.0, 1.0, 3.0);
  const double opening = std::max(0.0, g.inner_upper + g.inner_lower);
  const double mid_v = 0.5 * (g.inner_lower - g.inner_upper);
  const double reach = std::max(1.0 * patch.step, 0.12 * g.half);
  const double band = 1.0;
  double total = 0.0;
  int count = 0;
  for (int i = 0; i < patch.cols; ++i) {
    const double u = patch.U(i);
    const double local_u = (u - g.du) / g.cos_a;
    if (std::abs(local_u) > reach) continue;
    const double centre_v = g.dv + local_u * g.sin_a + mid_v * g.cos_a;
    const double a = patch.Row(centre_v - 0.5 * opening - guard);
    const double b = patch.Row(centre_v + 0.5 * opening + guard);
    const double band_rows = band / patch.step;
    auto integral = [&](double r0, double r1) {  // ∫ (t + 1)/2 over rows r0..r1, in px
      return (0.5 * (Prefix(patch.t, patch.pt, patch.rows, i, r1) -
                     Prefix(patch.t, patch.pt, patch.rows, i, r0)) + 0.5 * (r1 - r0)) * patch.step;
    };
    const double baseline =
        (integral(a - band_rows, a) + integral(b, b + band_rows)) / (2.0 * band);
    const double mass = integral(a, b) - baseline * (b - a) * patch.step;
    total += mass / std::max(0.2, 1.0 - baseline);
    ++count;
  }
  return count > 0 ? total / count : 0.0;
}

double Confidence(const Patch& patch, const Geometry& g) {
  double inside = 0.0, outside = 0.0;
  int count = 0;
  const double depth = std::clamp(0.4 * std::min(g.upper, g.lower), 0.75, 2.0);
  for (int i = 0; i < patch.cols; ++i) {
    double local_u;
    const double v_top = ColumnV(g, Curve::kUpper, patch.U(i), &local_u);
    if (std::abs(local_u) > 0.7 * g.half) continue;
    const double v_bottom = ColumnV(g, Curve::kLower, patch.U(i), nullptr);
    outside += Sample(patch.s, patch.rows, i, patch.Row(v_top - depth)) +
               Sample(patch.s, patch.rows, i, patch.Row(v_bottom + depth));
    inside += Sample(patch.s, patch.rows, i, patch.Row(v_top + depth)) +
              Sample(patch.s, patch.rows, i, patch.Row(v_bottom - depth));
    count += 2;
  }
  if (count == 0) return 0.0;
  return std::clamp((inside - outside) / count / 2.0, 0.0, 1.0);
}

bool InsideFrame(const cv::Mat& bgr, const LipTemplate& lips) {
  const double reach = 1.5 * lips.half_width_px;
  return lips.centre_x_px - reach >= -1.0 && lips.centre_x_px + reach <= bgr.cols &&
         lips.centre_y_px - lips.outer_upper_px * 2.0 >= -1.0 &&
         lips.centre_y_px + lips.outer_lower_px * 2.0 <= bgr.rows;
}

}  // namespace

bool FitOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (!(edge_weight >= 0.0)) return fail("edge_weight must be >= 0");
  if (!(prior_weight >= 0.0)) return fail("prior_weight must be >= 0");
  if (max_passes < 1) return fail("max_passes must be >= 1");
  if (!(closure_threshold_px >= 0.0)) return fail("closure_threshold_px must be >= 0");
  return true;
}

TemplateFitter::TemplateFitter(FitOptions options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("fit options: " + why);
}

FitResult TemplateFitter::Fit(const cv::Mat& bgr, const LipColourModel& colours,
                              const LipTemplate& start, const LipTemplate* previous) const {
  FitResult result;
  LipTemplate current = start;
  Patch patch;
  Params x{};
  for (int pass = 0; pass < options_.max_passes; ++pass) {
    patch = BuildPatch(bgr, colours, current);
    x = ToParams(current, patch);
    Params prior{};
    if (previous != nullptr) prior = ToParams(*previous, patch);
    Energy energy(patch, options_, previous != nullptr ? &prior : nullptr, current.half_width_px);
    const Params first = Steps(current.half_width_px, 1.0);
    const Params least = Steps(current.half_width_px, 0.01);
    const std::vector<int> outer = {kTopV, kBottomV, kLeftU, kRightU, kLeftV, kRightV,
                                    kUpperQ, kLowerQ, kBow, kBlunt, kSkew};
    const std::vector<int> inner = {kOpening, kInnerMid, kInnerHalf, kInnerQ};
    auto outer_energy = [&energy](const Params& p) { return energy.Outer(p); };
    auto inner_energy = [&energy](const Params& p) { return energy.Inner(p); };
    const double hw = current.half_width_px;
    const double spacing = std::max(0.5, 0.02 * hw) * patch.step;
    const double reach = 0.3 * hw + 2.0;
    {
      const Geometry g = FromParams(x);
      result.energy_evaluations += Scan(
          outer_energy, [](double v, Params* p) { (*p)[kBottomV] = v; },
          std::max(g.dv + kMinHeightPx, x[kBottomV] - reach), x[kBottomV] + reach, spacing, &x);
      result.energy_evaluations += Scan(
          outer_energy, [](double v, Params* p) { (*p)[kTopV] = v; }, x[kTopV] - reach,
          std::min(g.dv - kMinHeightPx, x[kTopV] + reach), spacing, &x);
    }
    result.energy_evaluations +=
        CoordinateSearch(outer_energy, MakeBounds(x), outer, first, least, 400, &x);
    energy.FixOuter(x);
    {
      // Bring the inner midpoints inside the outer ones the outer search settled on.
      Geometry g = FromParams(x);
      const double inner_upper = std::min(g.inner_upper, g.upper - MinLip(g.upper) - 0.01);
      const double inner_lower = std::min(g.inner_lower, g.lower - MinLip(g.lower) - 0.01);
      x[kOpening] = std::max(0.0, inner_upper + inner_lower);
      x[kInnerMid] = 0.5 * (inner_lower - inner_upper);
      x[kInnerHalf] = std::clamp(x[kInnerHalf], 0.3 * g.half, g.half);
      g = FromParams(x);
      // Inner lower, then inner upper height, the other held (h_u + h_l = opening).
      auto set_lower = [upper = g.inner_upper](double h, Params* p) {
        (*p)[kOpening] = std::max(0.0, upper + h);
        (*p)[kInnerMid] = 0.5 * (h - upper);
      };
      result.energy_evaluations +=
          Scan(inner_energy, set_lower, -g.inner_upper, g.lower - MinLip(g.lower), spacing, &x);
      const Geometry h = FromParams(x);
      auto set_upper = [lower = h.inner_lower](double u, Params* p) {
        (*p)[kOpening] = std::max(0.0, u + lower);
        (*p)[kInnerMid] = 0.5 * (lower - u);
      };
      result.energy_evaluations +=
          Scan(inner_energy, set_upper, -h.inner_lower, h.upper - MinLip(h.upper), spacing, &x);
    }
    result.energy_evaluations +=
        CoordinateSearch(inner_energy, MakeBounds(x), inner, first, least, 160, &x);
    current = ToTemplate(x, patch);
    const Geometry g = FromParams(x);
    const double margin = std::max(6.0, 0.35 * start.half_width_px);
    const bool settled = std::abs(g.du) < 0.3 * margin && std::abs(g.dv) < 0.3 * margin &&
                         std::abs(g.sin_a) < 0.05 &&
                         std::abs(g.half - start.half_width_px) < 0.15 * start.half_width_px;
    if (settled || !InsideFrame(bgr, current)) break;
  }

  // Corners, then midpoint heights, each from the columns near it alone.
  {
    const Geometry before = FromParams(x);
    const cv::Point2d left = RefineCorner(patch, before, -1.0);
    const cv::Point2d right = RefineCorner(patch, before, 1.0);
    if (right.x - left.x > 4.0) {
      x[kLeftU] = left.x;
      x[kLeftV] = left.y;
      x[kRightU] = right.x;
      x[kRightV] = right.y;
      const Geometry after = FromParams(x);
      const double keep = after.half;
      x[kInnerHalf] = std::min(x[kInnerHalf], keep);
      current = ToTemplate(x, patch);
    }
  }
  Geometry g = FromParams(x);
  const double upper_shift = RefineCentre(patch, g, Curve::kUpper, options_) * patch.step;
  const double lower_shift = RefineCentre(patch, g, Curve::kLower, options_) * patch.step;
  current.outer_upper_px = std::max(kMinHeightPx, g.upper - upper_shift * g.cos_a);
  current.outer_lower_px = std::max(kMinHeightPx, g.lower + lower_shift * g.cos_a);
  double opening = std::max(0.0, g.inner_upper + g.inner_lower);
  if (opening >= kSmallOpeningPx) {
    const double inner_upper = g.inner_upper - RefineCentre(patch, g, Curve::kInnerUpper, options_) * patch.step * g.cos_a;
    const double inner_lower = g.inner_lower + RefineCentre(patch, g, Curve::kInnerLower, options_) * patch.step * g.cos_a;
    current.inner_upper_px = std::min(inner_upper, current.outer_upper_px - MinLip(current.outer_upper_px));
    current.inner_lower_px = std::min(inner_lower, current.outer_lower_px - MinLip(current.outer_lower_px));
  } else {
    const double mass = OpeningFromMass(patch, g);
    const double region_weight = std::clamp(opening - (kSmallOpeningPx - 1.0), 0.0, 1.0);
    double small = region_weight * opening + (1.0 - region_weight) * mass;
    if (small < options_.closure_threshold_px) small = 0.0;
    const double mid = 0.5 * (g.inner_lower - g.inner_upper);
    current.inner_upper_px = 0.5 * small - mid;
    current.inner_lower_px = 0.5 * small + mid;
  }
  result.lips = current;
  result.measures = Measure(current);
  result.confidence = InsideFrame(bgr, current) ? Confidence(patch, g) : 0.0;
  return result;
}

ColourSamples TemplateFitter::SampleColours(const cv::Mat& bgr, const LipTemplate& lips) {
  CV_Assert(bgr.type() == CV_8UC3);
  const double hw = lips.half_width_px;
  const double skin_band = std::max(3.0, 0.3 * std::max(lips.outer_upper_px, lips.outer_lower_px));
  const double reach = hw + 2.0;
  const double up = lips.outer_upper_px + 2.0 + skin_band, down = lips.outer_lower_px + 2.0 + skin_band;
  const double radius = std::hypot(reach, std::max(up, down));
  const int x0 = std::max(0, static_cast<int>(lips.centre_x_px - radius));
  const int x1 = std::min(bgr.cols - 1, static_cast<int>(lips.centre_x_px + radius) + 1);
  const int y0 = std::max(0, static_cast<int>(lips.centre_y_px - radius));
  const int y1 = std::min(bgr.rows - 1, static_cast<int>(lips.centre_y_px + radius) + 1);
  const int stride = hw > 60.0 ? 2 : 1;
  const double c = std::cos(lips.angle_rad), s = std::sin(lips.angle_rad);
  const double erosion = std::clamp(0.2 * std::min(lips.outer_upper_px - lips.inner_upper_px,
                                                   lips.outer_lower_px - lips.inner_lower_px),
                                    0.6, 1.5);
  // Only a clearly open mouth shows its interior's own colours: a narrow gap is all
  // blurred mixtures of lip, teeth and dark.
  const bool open = lips.opening_px() > std::max(6.0, 0.2 * hw);
  std::vector<cv::Vec3d> lip, lower_lip, skin, interior;
  for (int y = y0; y <= y1; y += stride) {
    const uint8_t* row = bgr.ptr<uint8_t>(y);
    for (int xx = x0; xx <= x1; xx += stride) {
      const double ex = xx - lips.centre_x_px, ey = y - lips.centre_y_px;
      const double u = ex * c + ey * s, v = -ex * s + ey * c;
      const double xi = u / hw;
      if (std::abs(xi) >= 0.9) continue;
      const cv::Vec3d colour(row[3 * xx], row[3 * xx + 1], row[3 * xx + 2]);
      const double top = ContourV(lips, Contour::kOuterUpper, u);
      const double bottom = ContourV(lips, Contour::kOuterLower, u);
      if ((v < top - 2.0 && v > top - 2.0 - skin_band) ||
          (v > bottom + 2.0 && v < bottom + 2.0 + skin_band)) {
        skin.push_back(colour);
        continue;
      }
      if (std::abs(xi) >= 0.75 || v <= top + erosion || v >= bottom - erosion) continue;
      const bool inner_span = std::abs(u) < lips.inner_half_width_px;
      const double inner_top = inner_span ? ContourV(lips, Contour::kInnerUpper, u) : 0.0;
      const double inner_bottom = inner_span ? ContourV(lips, Contour::kInnerLower, u) : 0.0;
      const bool gap = inner_span && inner_bottom > inner_top;
      if (!gap || v < inner_top - erosion || v > inner_bottom + erosion) {
        if (!gap && std::abs(v - inner_top) < erosion) continue;  // the closed lips' seam
        const double seam = 0.5 * (inner_top + inner_bottom);
        (v < seam ? lip : lower_lip).push_back(colour);
      } else if (open && v > inner_top + 2.0 * erosion && v < inner_bottom - 2.0 * erosion &&
                 std::abs(u) < 0.7 * lips.inner_half_width_px) {
        interior.push_back(colour);
      }
    }
  }
  // Lip-band pixels much darker than their lip's median are a gap the inner contour
  // missed, not lip: keep them out of the lip colours.
  for (std::vector<cv::Vec3d>* part : {&lip, &lower_lip}) {
    if (part->size() <= 8) continue;
    std::vector<double> luma;
    for (const cv::Vec3d& colour : *part) luma.push_back(Luma(colour));
    std::nth_element(luma.begin(), luma.begin() + static_cast<long>(luma.size() / 2), luma.end());
    const double floor = 0.65 * luma[luma.size() / 2];
    part->erase(std::remove_if(part->begin(), part->end(),
                               [floor](const cv::Vec3d& colour) { return Luma(colour) < floor; }),
                part->end());
  }
  const int upper_rows = static_cast<int>(lip.size());
  lip.insert(lip.end(), lower_lip.begin(), lower_lip.end());
  auto to_mat = [](const std::vector<cv::Vec3d>& colours) {
    cv::Mat rows(static_cast<int>(colours.size()), 3, CV_64F);
    for (size_t i = 0; i < colours.size(); ++i) {
      for (int k = 0; k < 3; ++k) rows.at<double>(static_cast<int>(i), k) = colours[i][k];
    }
    return rows;
  };
  ColourSamples samples;
  samples.lip = to_mat(lip);
  samples.upper_lip_rows = upper_rows;
  samples.skin = to_mat(skin);
  samples.interior = to_mat(interior);
  return samples;
}

}  // namespace dvm::tracking
