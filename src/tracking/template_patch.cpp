#include "tracking/template_patch.h"

#include <opencv2/imgproc.hpp>

namespace dvm::tracking::detail {
namespace {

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

// A curve's shape as one formula (OuterShape and InnerShape are its special cases): height
// × base(1 − ξ²) × (1 − 4q·ξ² + bow·ξ²/(ξ² + σ²)) × (1 + skew·ξ), with base mixing the
// parabola and its square root by the bluntness; 0 beyond the corners.
struct ShapeTerms {
  double height, inv_half, quartic4, bow, blunt, skew;
};

ShapeTerms TermsOf(const Geometry& g, Curve curve) {
  switch (curve) {
    case Curve::kUpper: return {-g.upper, 1.0 / g.half, 4.0 * g.upper_q, g.bow, g.blunt, g.skew};
    case Curve::kLower: return {g.lower, 1.0 / g.half, 4.0 * g.lower_q, 0.0, g.blunt, g.skew};
    case Curve::kInnerUpper: return {-g.inner_upper, 1.0 / g.inner_half, 4.0 * g.inner_q, 0.0, 0.0, g.skew};
    case Curve::kInnerLower: return {g.inner_lower, 1.0 / g.inner_half, 4.0 * g.inner_q, 0.0, 0.0, g.skew};
  }
  return {};
}

// kBlunt and kBow say whether the bluntness and the bow are used: the inner curves have
// neither and the lower lip no bow, and leaving out a term that is 0 (its square root, its
// division) gives the same value, bit for bit, in fewer cycles.
template <bool kBlunt, bool kBow>
inline double ShapeV(const ShapeTerms& k, double u) {
  constexpr double kBowSigma2 = 0.3 * 0.3;  // as OuterShape's
  const double xi = u * k.inv_half;
  const double xi2 = xi * xi;
  const double plain = std::max(0.0, 1.0 - xi2);
  const double base = kBlunt ? (1.0 - k.blunt) * plain + k.blunt * std::sqrt(plain) : plain;
  const double shape = kBow ? 1.0 - k.quartic4 * xi2 + k.bow * xi2 / (xi2 + kBowSigma2) : 1.0 - k.quartic4 * xi2;
  return k.height * base * shape * (1.0 + k.skew * xi);
}

// ColumnRows' loop, for one choice of the terms ShapeV leaves out. Everything it reads is
// copied out first: `rows` might alias it otherwise, and the compiler would reload it on
// every column instead of vectorising.
template <bool kBlunt, bool kBow>
void CurveRows(const ShapeTerms& k, const Geometry& g, const Patch& patch, int first, int n, double* rows) {
  const double inv_cos = 1.0 / g.cos_a, inv_step = 1.0 / patch.step;
  const double sin_a = g.sin_a, cos_a = g.cos_a, dv = g.dv, cj = patch.cj;
  const double step = patch.step, ci = patch.ci, du = g.du;
  for (int c = 0; c < n; ++c) {
    const double u = (first + c - ci) * step - du;  // patch.U(first + c) - g.du
    const double u0 = u * inv_cos;
    const double u1 = (u + ShapeV<kBlunt, kBow>(k, u0) * sin_a) * inv_cos;
    rows[c] = (dv + u1 * sin_a + ShapeV<kBlunt, kBow>(k, u1) * cos_a) * inv_step + cj;
  }
}

}  // namespace

void ColumnRows(const Geometry& g, Curve curve, const Patch& patch, int first, int last,
                double* rows, double* local_u) {
  const ShapeTerms k = TermsOf(g, curve);
  const int n = last - first + 1;
  const bool blunt = k.blunt != 0.0, bow = k.bow != 0.0;
  if (blunt && bow) {
    CurveRows<true, true>(k, g, patch, first, n, rows);
  } else if (blunt) {
    CurveRows<true, false>(k, g, patch, first, n, rows);
  } else if (bow) {
    CurveRows<false, true>(k, g, patch, first, n, rows);
  } else {
    CurveRows<false, false>(k, g, patch, first, n, rows);
  }
  if (local_u != nullptr) {
    const double inv_cos = 1.0 / g.cos_a, step = patch.step, ci = patch.ci, du = g.du;
    for (int c = 0; c < n; ++c) local_u[c] = ((first + c - ci) * step - du) * inv_cos;
  }
}

Patch BuildPatch(const cv::Mat& bgr, const LipColourModel& colours, const LipTemplate& lips,
                 bool full_resolution) {
  Patch patch;
  const double hw = lips.half_width_px;
  patch.step = full_resolution ? 1.0 : std::max(1.0, hw / 60.0);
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
  cv::Mat& aligned = patch.bgr;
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

}  // namespace dvm::tracking::detail
