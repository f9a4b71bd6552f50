#include "tracking/template_fitter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "tracking/contour_refinement.h"
#include "tracking/template_patch.h"

namespace dvm::tracking {

using namespace detail;

namespace {

// No mouth is taller above its corner line than this share of its half-width, or below
// it than the other (a wide-open "a" reaches about 1.2): beyond, the outer contour has
// climbed into something dark it folded into "mouth" (a moustache, nostrils).
constexpr double kMaxUpperShare = 1.0;
constexpr double kMaxLowerShare = 1.6;

// An upper lip thinner than this share of the lower may have left teeth out (see
// RaiseTopOverTeeth), which are taken in only when brighter than the skin by this much.
constexpr double kThinUpperShare = 0.35;
constexpr double kTeethOverSkin = 15.0;

// Searched on patch pixels at least this many px apart (mouths from 180 px), the outer
// contours are searched again at the frame's resolution (see Fit). Below, the first search
// is already about as fine, and a second one only moved the 160 px drawn mouths' corners
// by its noise (width MAE 0.85 → 0.99 px on one seed).
constexpr double kResearchedOuterStep = 1.5;

// A gap at least this tall has edges whose colour can be read on both sides of each...
constexpr double kClearGapPx = 5.0;
// ...but below this share of the width (the unrounded mouth's: see Fit) its edges come
// from a model of the whole gap.
constexpr double kNarrowGapShare = 0.12;
// Below kSmallOpeningPx, lips are open only where the gap's middle is at least this far
// from lip to interior (kKeptHuePeak where it has kept the lips' redness within
// kKeptHueDrop), or has lost at least kOpenGapHueDrop of that redness (see the
// closed-lips test in Fit).
constexpr double kOpenGapPeak = 0.62;
constexpr double kKeptHuePeak = 0.70;
constexpr double kKeptHueDrop = 0.1;
constexpr double kOpenGapHueDrop = 0.2;

// The closed-lips test of Fit reads the gap up to this share of the half-width from the
// template's seam (and at most half of either lip's thickness), where the lips' redness
// falls most. On the 400 px mouth of a 3840×2160 photo render (99 frames) 1.2–1.8 px gaps
// with teeth in them read closed, the opening's MAE 0.514 px; 0.464 now, with the hue's
// mass below. (At 0.03 a 40 px mouth is searched 0.5 px either way.)
constexpr double kSeamSearchShare = 0.03;
// The lower lip's chroma edge (see LowerLipChromaEdge) is taken where it lies above the
// scores' edge by more than chroma's own resolution: none of it within the first distance,
// all of it from the second, in between a share rising linearly. Chroma has half the rows of
// luma (4:2:0), and on drawn and rendered lips, which have no shadow under them, the two
// edges lie within 1 px. (Taken whole, the chroma crossing alone read dvm render's 400 px
// lips at 3840×2160 1.3 px high, the lower's MAE 0.37 → 1.33 px; found again from luma
// and taken beyond this slack, 0.45.)
constexpr double kChromaEdgeFromPx = 1.0, kChromaEdgeFullPx = 2.0;

// The closed-lips test of Fit on what the central columns show of a thin gap.
bool ThinGapIsOpen(const ThinGap& gap) {
  const double needed = gap.hue_known && gap.hue_drop < kKeptHueDrop ? kKeptHuePeak : kOpenGapPeak;
  return gap.peak >= needed || gap.hue_drop >= kOpenGapHueDrop;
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

// Puts the gap's top `upper` px above the corner line and its bottom `lower` px below.
void SetGapEdges(double upper, double lower, Params* p) {
  (*p)[kOpening] = std::max(0.0, upper + lower);
  (*p)[kInnerMid] = 0.5 * (lower - upper);
}

// The mean brightness of the gap's middle half (patch pixels between the inner contours).
double MeanGapLuma(const Patch& patch, const Geometry& g) {
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < patch.cols; ++i) {
    double local_u;
    const double top = patch.Row(ColumnV(g, Curve::kInnerUpper, patch.U(i), &local_u));
    if (std::abs(local_u) > 0.5 * g.inner_half) continue;
    const double bottom = patch.Row(ColumnV(g, Curve::kInnerLower, patch.U(i), nullptr));
    const int last = std::min(patch.rows - 1, static_cast<int>(bottom));
    for (int j = std::max(0, static_cast<int>(std::ceil(top))); j <= last; ++j) {
      const cv::Vec3b p = patch.bgr.at<cv::Vec3b>(j, i);
      sum += Luma(cv::Vec3d(p[0], p[1], p[2]));
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

// One outer contour over the patch columns, kept from the last call: its rows, and at each
// the lip score's prefix integral and slope that Outer's bands take. The coordinate search
// moves one coordinate at a time, and 5 of the 11 outer ones move one lip only (its
// midpoint and shape terms), so Outer often asks for a curve it has just had.
class OuterCurve {
 public:
  OuterCurve(Curve curve, size_t cols) : curve_(curve), local_u_(cols), prefix_(cols), slope_(cols), rows_(cols) {}

  // The curve over columns first..last, and for the upper one the local u' of each (which
  // Outer reads the columns' cover from).
  void Update(const Geometry& g, const Patch& patch, int first, int last) {
    const bool upper = curve_ == Curve::kUpper;
    const Key key = {static_cast<double>(first), static_cast<double>(last), g.du, g.dv, g.cos_a, g.sin_a, g.half,
                     upper ? g.upper : g.lower, upper ? g.upper_q : g.lower_q, upper ? g.bow : 0.0, g.blunt, g.skew};
    if (filled_ && key == key_) return;
    ColumnRows(g, curve_, patch, first, last, rows_.data(), upper ? local_u_.data() : nullptr);
    for (int i = first; i <= last; ++i) {
      const size_t c = static_cast<size_t>(i - first);
      prefix_[c] = detail::Prefix(patch.s, patch.ps, patch.rows, i, rows_[c]);
      slope_[c] = detail::Sample(patch.ds, patch.rows, i, rows_[c]);
    }
    key_ = key;
    filled_ = true;
  }
  double LocalU(size_t c) const { return local_u_[c]; }  // the upper curve's
  double Prefix(size_t c) const { return prefix_[c]; }  // of patch.s at the curve
  double Slope(size_t c) const { return slope_[c]; }    // patch.ds at the curve

 private:
  // Everything ColumnRows reads of the geometry for this curve (TermsOf), and the columns.
  using Key = std::array<double, 12>;
  Curve curve_;
  Key key_{};
  bool filled_ = false;
  std::vector<double> local_u_, prefix_, slope_, rows_;
};

class Energy {
 public:
  Energy(const Patch& patch, const FitOptions& options, const Params* prior, double half_width)
      : patch_(patch), options_(options), prior_(prior),
        rows_a_(static_cast<size_t>(patch.cols)), rows_b_(static_cast<size_t>(patch.cols)),
        local_u_(static_cast<size_t>(patch.cols)), upper_(Curve::kUpper, static_cast<size_t>(patch.cols)),
        lower_(Curve::kLower, static_cast<size_t>(patch.cols)) {
    const double position = 1.0 + 0.1 * half_width;
    sigma_ = {position, position, position, position, position, position,
              0.2, 0.2, 0.3, 0.2, 0.1,
              position, 1.0 + 0.3 * half_width, 0.15 * half_width + 1.0, 0.2};
  }

  double Outer(const Params& x) const {
    const Geometry g = FromParams(x);
    if (!(g.half > 2.0) || g.upper < kMinHeightPx || g.lower < kMinHeightPx || g.cos_a < 0.5 ||
        g.upper > kMaxUpperShare * g.half || g.lower > kMaxLowerShare * g.half) {
      return kNegInf;
    }
    double total = 0.0;
    const double step = patch_.step;
    const double edge = options_.edge_weight / step;
    const int first = std::max(0, static_cast<int>(std::floor(std::min(x[kLeftU], x[kRightU]) / step + patch_.ci)) - 1);
    const int last = std::min(patch_.cols - 1, static_cast<int>(std::ceil(std::max(x[kLeftU], x[kRightU]) / step + patch_.ci)) + 1);
    if (last < first) return total - Prior(x, 0, kInnerMid);
    upper_.Update(g, patch_, first, last);
    lower_.Update(g, patch_, first, last);
    for (int i = first; i <= last; ++i) {
      const size_t c = static_cast<size_t>(i - first);
      const double coverage = std::clamp((g.half - std::abs(upper_.LocalU(c))) / step + 0.5, 0.0, 1.0);
      if (coverage <= 0.0) continue;
      total += coverage * BandOf(upper_.Prefix(c), lower_.Prefix(c), upper_.Slope(c), lower_.Slope(c), edge);
    }
    return total - Prior(x, 0, kInnerMid);
  }

  // Caches the outer contours for Inner(); call after the outer search.
  void FixOuter(const Params& x) {
    const Geometry g = FromParams(x);
    top_.assign(static_cast<size_t>(patch_.cols), 0.0);
    bottom_.assign(static_cast<size_t>(patch_.cols), 0.0);
    ColumnRows(g, Curve::kUpper, patch_, 0, patch_.cols - 1, top_.data(), nullptr);
    ColumnRows(g, Curve::kLower, patch_, 0, patch_.cols - 1, bottom_.data(), nullptr);
  }

  double Inner(const Params& x) const {
    const Geometry g = FromParams(x);
    if (g.inner_half > g.half || g.inner_half < 1.0) return kNegInf;
    // The inner midpoints stay inside the outer ones (lips at least kMinLipPx thick).
    if (g.inner_upper > g.upper - MinLip(g.upper, g.half) || g.inner_lower > g.lower - MinLip(g.lower, g.half)) {
      return kNegInf;
    }
    double total = 0.0;
    const double step = patch_.step;
    const double edge = options_.edge_weight / step;
    const double lip = kMinLipPx / step;
    const double centre = g.du / step + patch_.ci;
    const double span = g.inner_half * g.cos_a / step + 1.0;
    const int first = std::max(0, static_cast<int>(std::floor(centre - span)));
    const int last = std::min(patch_.cols - 1, static_cast<int>(std::ceil(centre + span)));
    if (last < first) return total - Prior(x, kInnerMid, kParamCount);
    ColumnRows(g, Curve::kInnerUpper, patch_, first, last, rows_a_.data(), local_u_.data());
    ColumnRows(g, Curve::kInnerLower, patch_, first, last, rows_b_.data(), nullptr);
    for (int i = first; i <= last; ++i) {
      const size_t c = static_cast<size_t>(i - first);
      const double coverage = std::clamp((g.inner_half - std::abs(local_u_[c])) / step + 0.5, 0.0, 1.0);
      if (coverage <= 0.0) continue;
      const double r_top = std::max(rows_a_[c], top_[static_cast<size_t>(i)] + lip);
      const double r_bottom = std::min(rows_b_[c], bottom_[static_cast<size_t>(i)] - lip);
      if (r_bottom <= r_top) continue;
      total += coverage * Band(patch_.t, patch_.pt, patch_.dt, i, r_top, r_bottom, edge);
    }
    return total - Prior(x, kInnerMid, kParamCount);
  }

 private:
  // One column's share of an energy: a score map's integral between two rows (px²) plus
  // `edge` times its slope at the top minus that at the bottom, times the column's width.
  double Band(const std::vector<float>& values, const std::vector<double>& prefix,
              const std::vector<float>& slope, int column, double r_top, double r_bottom,
              double edge) const {
    return BandOf(Prefix(values, prefix, patch_.rows, column, r_top),
                  Prefix(values, prefix, patch_.rows, column, r_bottom),
                  Sample(slope, patch_.rows, column, r_top), Sample(slope, patch_.rows, column, r_bottom), edge);
  }

  // Band() from the prefix integrals and slopes at its two rows.
  double BandOf(double prefix_top, double prefix_bottom, double slope_top, double slope_bottom, double edge) const {
    const double step = patch_.step;
    const double region = prefix_bottom - prefix_top;
    const double edges = slope_top - slope_bottom;
    return step * (region * step + edge * edges);
  }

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
  // Scratch for the curves' crossings with the columns (the energies are const, and hot).
  mutable std::vector<double> rows_a_, rows_b_, local_u_;
  mutable OuterCurve upper_, lower_;  // Outer's
};

// The brightest row's mean brightness over the central columns between `top` and `reach`
// px above it (patch v, up negative).
double BrightestRowAbove(const Patch& patch, const Geometry& g, double top, double reach) {
  double brightest = 0.0;
  const int first = std::max(0, static_cast<int>(std::floor(patch.Row(top - reach))));
  const int last = std::min(patch.rows - 1, static_cast<int>(std::ceil(patch.Row(top))));
  const double centre = g.du / patch.step + patch.ci, span = 0.3 * g.half / patch.step;
  const int from = std::max(0, static_cast<int>(std::floor(centre - span)));
  const int to = std::min(patch.cols - 1, static_cast<int>(std::ceil(centre + span)));
  if (to < from) return 0.0;
  for (int j = first; j <= last; ++j) {
    double sum = 0.0;
    for (int i = from; i <= to; ++i) {
      const cv::Vec3b p = patch.bgr.at<cv::Vec3b>(j, i);
      sum += Luma(cv::Vec3d(p[0], p[1], p[2]));
    }
    brightest = std::max(brightest, sum / (to - from + 1));
  }
  return brightest;
}

// Teeth under the upper lip can score as skin, neither being red (GRID's swiz3n: teeth of
// (62, 145, 196) under a dark upper lip and moustache), and the outer search then leaves
// them and the upper lip out, the upper lip at its thinnest over the lower. So tops raised
// up to `reach` are tried, the gap's top scanned under each, and the joint energy (the lip
// score over the mouth, the interior score over the gap) decides. The raised fit is kept
// only if its gap is brighter than the skin: the interior score's bright branch rewards
// the skin above a really thin upper lip as well (on GRID's lbbc2a and sbia1a such gaps
// were 16–35 grey levels darker than the skin, swiz3n's teeth 48–62 brighter).
// `energy` must hold x's outer contour fixed (as Fit's outer search leaves it); so it does
// again on return.
bool RaiseTopOverTeeth(Energy* energy, const Patch& patch, const LipColourModel& colours,
                       double spacing, double reach, Params* x, int* evaluations_out) {
  // Cheaply first: teeth brighter than the skin must show somewhere above the top.
  const double brightest = BrightestRowAbove(patch, FromParams(*x), (*x)[kTopV], reach);
  if (brightest <= colours.skin_luma() + kTeethOverSkin) return false;
  auto inner_energy = [energy](const Params& p) { return energy->Inner(p); };
  double best = energy->Outer(*x) + energy->Inner(*x);
  Params best_x = *x;
  int evaluations = 2;
  for (double top = (*x)[kTopV] - spacing; top >= (*x)[kTopV] - reach; top -= spacing) {
    Params y = *x;
    y[kTopV] = top;
    const double outer = energy->Outer(y);
    ++evaluations;
    if (!std::isfinite(outer)) break;  // taller than any mouth
    energy->FixOuter(y);
    const Geometry g = FromParams(y);
    auto set_upper = [lower = g.inner_lower](double u, Params* p) { SetGapEdges(u, lower, p); };
    evaluations +=
        Scan(inner_energy, set_upper, -g.inner_lower, g.upper - MinLip(g.upper, g.half), spacing, &y);
    const double e = outer + energy->Inner(y);
    if (e > best) {
      best = e;
      best_x = y;
    }
  }
  *evaluations_out += evaluations;
  const bool raised = best_x[kTopV] != (*x)[kTopV] &&
                      MeanGapLuma(patch, FromParams(best_x)) > colours.skin_luma() + kTeethOverSkin;
  if (raised) *x = best_x;
  energy->FixOuter(*x);
  return raised;
}

// The outer contours' and the gap's search coordinates.
const std::vector<int> kOuterParams = {kTopV, kBottomV, kLeftU, kRightU, kLeftV, kRightV,
                                       kUpperQ, kLowerQ, kBow, kBlunt, kSkew};
const std::vector<int> kInnerParams = {kOpening, kInnerMid, kInnerHalf, kInnerQ};

// The gap's edges scanned between the outer contours `energy` holds (FixOuter): brought
// inside them first, then the inner lower and the inner upper height in turn, the other
// held (h_u + h_l = opening).
int ScanInner(const Energy& energy, double spacing, Params* x) {
  auto inner_energy = [&energy](const Params& p) { return energy.Inner(p); };
  Geometry g = FromParams(*x);
  const double inner_upper = std::min(g.inner_upper, g.upper - MinLip(g.upper, g.half) - 0.01);
  const double inner_lower = std::min(g.inner_lower, g.lower - MinLip(g.lower, g.half) - 0.01);
  (*x)[kOpening] = std::max(0.0, inner_upper + inner_lower);
  (*x)[kInnerMid] = 0.5 * (inner_lower - inner_upper);
  (*x)[kInnerHalf] = std::clamp((*x)[kInnerHalf], 0.3 * g.half, g.half);
  g = FromParams(*x);
  auto set_lower = [upper = g.inner_upper](double h, Params* p) { SetGapEdges(upper, h, p); };
  int evaluations = Scan(inner_energy, set_lower, -g.inner_upper, g.lower - MinLip(g.lower, g.half), spacing, x);
  const Geometry h = FromParams(*x);
  auto set_upper = [lower = h.inner_lower](double u, Params* p) { SetGapEdges(u, lower, p); };
  evaluations += Scan(inner_energy, set_upper, -h.inner_lower, h.upper - MinLip(h.upper, h.half), spacing, x);
  return evaluations;
}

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

bool InsideFrame(const cv::Mat& bgr, const LipTemplate& lips) {
  const double reach = 1.5 * lips.half_width_px;
  return lips.centre_x_px - reach >= -1.0 && lips.centre_x_px + reach <= bgr.cols &&
         lips.centre_y_px - lips.outer_upper_px * 2.0 >= -1.0 &&
         lips.centre_y_px + lips.outer_lower_px * 2.0 <= bgr.rows;
}

// Whether the outer contours, and the px either side of them that Confidence compares, lie
// in the frame. Looser than InsideFrame, whose margins are the patch's: a mouth opened
// wide near the frame's bottom (a close-up's chin, 2 × its lower height below the corner
// line) is still measured and scored there. With InsideFrame's margins such fits, right
// to 0.1 px, scored 0, and counted as finding no mouth.
bool ContoursInFrame(const cv::Mat& bgr, const LipTemplate& lips) {
  constexpr double kMarginPx = 3.0;
  const double c = std::abs(std::cos(lips.angle_rad)), s = std::abs(std::sin(lips.angle_rad));
  const double tall = std::max(lips.outer_upper_px, lips.outer_lower_px);
  const double across = c * lips.half_width_px + s * tall + kMarginPx;
  const double up = s * lips.half_width_px + c * lips.outer_upper_px + kMarginPx;
  const double down = s * lips.half_width_px + c * lips.outer_lower_px + kMarginPx;
  return lips.centre_x_px - across >= 0.0 && lips.centre_x_px + across <= bgr.cols - 1.0 &&
         lips.centre_y_px - up >= 0.0 && lips.centre_y_px + down <= bgr.rows - 1.0;
}

// Whether InsideFrame could hold at some centre: the template is small enough for the frame.
bool FitsInFrame(const cv::Mat& bgr, const LipTemplate& lips) {
  return 3.0 * lips.half_width_px <= bgr.cols + 1.0 &&
         2.0 * (lips.outer_upper_px + lips.outer_lower_px) <= bgr.rows + 1.0;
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
                              const LipTemplate& start, const LipTemplate* previous,
                              const FitHints& hints) const {
  FitResult result;
  LipTemplate current = start;
  Patch patch;
  Params x{};
  bool raised = false;  // the upper lip raised over teeth (see RaiseTopOverTeeth)
  for (int pass = 0; pass < options_.max_passes; ++pass) {
    patch = BuildPatch(bgr, colours, current);
    x = ToParams(current, patch);
    Params prior{};
    if (previous != nullptr) prior = ToParams(*previous, patch);
    Energy energy(patch, options_, previous != nullptr ? &prior : nullptr, current.half_width_px);
    const Params first = Steps(current.half_width_px, 1.0);
    const Params least = Steps(current.half_width_px, 0.06);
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
        CoordinateSearch(outer_energy, MakeBounds(x), kOuterParams, first, least, 400, &x);
    energy.FixOuter(x);
    result.energy_evaluations += ScanInner(energy, spacing, &x);
    const Geometry searched = FromParams(x);
    // The lips' own thicknesses, not their heights about the corner line: with teeth left
    // out, the corners can sit as low as the lower lip's middle (GRID's swiz3n, frames
    // 41–44: 5.7 px above the line and 10.1 below, but a 1.4 px upper lip over a 14.4 px
    // lower one), and the teeth read as closed lips.
    const double upper_lip = searched.upper - searched.inner_upper;
    const double lower_lip = searched.lower - searched.inner_lower;
    raised = upper_lip < kThinUpperShare * lower_lip &&
             RaiseTopOverTeeth(&energy, patch, colours, spacing, 2.0 * reach, &x, &result.energy_evaluations);
    result.energy_evaluations +=
        CoordinateSearch(inner_energy, MakeBounds(x), kInnerParams, first, least, 160, &x);
    current = ToTemplate(x, patch);
    const Geometry g = FromParams(x);
    // A new patch only when the mouth moved or grew enough to crowd the patch's margins, or
    // turned by more than ~9° (the columns' one fixed-point step for the rotation stays
    // well under 0.1 px below that; a speaking mouth's jitter of 3–5° a frame needs none).
    const double margin = std::max(6.0, 0.35 * start.half_width_px);
    const bool settled = std::abs(g.du) < 0.3 * margin && std::abs(g.dv) < 0.3 * margin &&
                         std::abs(g.sin_a) < 0.15 &&
                         std::abs(g.half - start.half_width_px) < 0.15 * start.half_width_px;
    if (settled || !InsideFrame(bgr, current)) break;
  }

  // Only for a template that could lie inside the frame somewhere: one that grew from a bad
  // start to 5000 px across asked for a full-resolution patch of 10⁸ pixels, and could never
  // score any confidence. One only partly out of the frame is still measured: this stage
  // can bring it back in.
  if (patch.step > 1.0 && FitsInFrame(bgr, current)) {
    // The search ran on a patch coarser than the frame (a mouth over 120 px wide): the
    // contours are searched again, and the gap and the corners measured, at the frame's own
    // resolution. Coarse, a 5 px gap is two rows, and the corners' tip model had too few
    // columns to run at all (a 300 px render read 1.9 px narrow and its gaps 0.5 px small).
    const double coarse_step = patch.step;
    patch = BuildPatch(bgr, colours, current, /*full_resolution=*/true);
    x = ToParams(current, patch);
    Params prior{};
    if (previous != nullptr) prior = ToParams(*previous, patch);
    Energy energy(patch, options_, previous != nullptr ? &prior : nullptr, current.half_width_px);
    const double hw = current.half_width_px;
    if (coarse_step >= kResearchedOuterStep) {
      // A top raised over teeth stays where it was raised, and keeps its gap.
      std::vector<int> outer = kOuterParams;
      if (raised) outer.erase(std::find(outer.begin(), outer.end(), kTopV));
      auto outer_energy = [&energy](const Params& p) { return energy.Outer(p); };
      result.energy_evaluations +=
          CoordinateSearch(outer_energy, MakeBounds(x), outer, Steps(hw, 0.25), Steps(hw, 0.03), 400, &x);
    }
    energy.FixOuter(x);
    auto inner_energy = [&energy](const Params& p) { return energy.Inner(p); };
    if (!raised) result.energy_evaluations += ScanInner(energy, std::max(0.5, 0.02 * hw), &x);
    result.energy_evaluations +=
        CoordinateSearch(inner_energy, MakeBounds(x), kInnerParams, Steps(hw, 1.0), Steps(hw, 0.06), 160, &x);
    current = ToTemplate(x, patch);
  }
  // Corners, then midpoint heights, each from the columns near it alone.
  const LipTemplate untipped = current;
  double unmixed_extra_px = 0.0;  // see below
  if (options_.corner_tips) {
    const Geometry before = FromParams(x);
    const CornerTip left_tip = RefineCorner(patch, before, -1.0), right_tip = RefineCorner(patch, before, 1.0);
    cv::Point2d left = left_tip.tip, right = right_tip.tip;
    const double left_corner = before.du - before.half * before.cos_a;
    const double right_corner = before.du + before.half * before.cos_a;
    result.tip_reach_px = std::array<double, 2>{left_corner - left.x, right.x - right_corner};
    if (hints.tip_reach_px) {
      left.x = left_corner - (*hints.tip_reach_px)[0];
      right.x = right_corner + (*hints.tip_reach_px)[1];
    }
    if (right.x - left.x > 4.0) {
      unmixed_extra_px = left_tip.unmixed_extra_px + right_tip.unmixed_extra_px;
      x[kLeftU] = left.x;
      x[kLeftV] = left.y;
      x[kRightU] = right.x;
      x[kRightV] = right.y;
      const Geometry after = FromParams(x);
      // The inner contours stay where the search put them in the image (the outer ones do
      // by construction: kTopV and kBottomV are not relative to the corner line).
      const double seam = before.dv + x[kInnerMid] * before.cos_a;
      x[kInnerMid] = (seam - after.dv) / after.cos_a;
      x[kInnerHalf] = std::min(x[kInnerHalf], after.half);
      current = ToTemplate(x, patch);
    }
  }
  Geometry g = FromParams(x);
  // Not over teeth: that upper lip scores as skin, and the lip score would pull it in.
  const double upper_shift = raised ? 0.0 : RefineCentre(patch, g, Curve::kUpper, options_) * patch.step;
  const double lower_shift = RefineCentre(patch, g, Curve::kLower, options_) * patch.step;
  current.outer_upper_px = std::max(kMinHeightPx, g.upper - upper_shift * g.cos_a);
  current.outer_lower_px = std::max(kMinHeightPx, g.lower + lower_shift * g.cos_a);
  double opening = std::max(0.0, g.inner_upper + g.inner_lower);
  if (opening >= kSmallOpeningPx) {
    // A narrow gap's edges from a model of its colours (see FitNarrowGap); a clear gap's
    // from the colour edges (see RefineGapEdge); else from the scores.
    double inner_upper, inner_lower, upper_px = 0.0, lower_px = 0.0;
    const double narrow = kNarrowGapShare * 2.0 * std::max(g.half, hints.rest_half_width_px);
    if (opening < narrow && FitNarrowGap(patch, g, &upper_px, &lower_px)) {
      inner_upper = g.inner_upper - upper_px * g.cos_a;
      inner_lower = g.inner_lower + lower_px * g.cos_a;
      // Fitted thinner than kSmallOpeningPx, it takes the closed-lips test below: a closed
      // mouth's dark seam (GRID's lbbc2a at rest) otherwise read 2–3.6 px open.
      if (inner_upper + inner_lower < kSmallOpeningPx && !ThinGapIsOpen(ReadThinGap(patch, g))) {
        const double mid = 0.5 * (inner_lower - inner_upper);
        inner_upper = -mid;
        inner_lower = mid;
      }
    } else {
      auto shift = [&](Curve curve) {
        double rows = 0.0;
        if (opening >= kClearGapPx && RefineGapEdge(patch, g, curve, &rows)) return rows;
        return RefineCentre(patch, g, curve, options_);
      };
      inner_upper = g.inner_upper - shift(Curve::kInnerUpper) * patch.step * g.cos_a;
      inner_lower = g.inner_lower + shift(Curve::kInnerLower) * patch.step * g.cos_a;
    }
    const double half = current.half_width_px;
    current.inner_upper_px = std::min(inner_upper, current.outer_upper_px - MinLip(current.outer_upper_px, half));
    current.inner_lower_px = std::min(inner_lower, current.outer_lower_px - MinLip(current.outer_lower_px, half));
  } else {
    // The seam the template holds between closed lips is where the last open gap left it:
    // on 400 px mouths at 3840×2160 it lay 1.5–4.5 px from the line of teeth a 1–2 px gap
    // shows, and a window centred on it missed the line (see kSeamSearchShare).
    const double seam_reach = std::min({kSeamSearchShare * g.half, 0.5 * (g.upper - g.inner_upper),
                                        0.5 * (g.lower - g.inner_lower)});
    const ThinGap gap = ReadThinGap(patch, g, seam_reach);
    const double region_weight = std::clamp(opening - (kSmallOpeningPx - 1.0), 0.0, 1.0);
    // Teeth in a 1–2 px gap scarcely move the interior score (blurred with the lips' dark
    // rims they are about as bright as lip), but their redness falls, and by as much as the
    // gap is wide: where the interior score sees too little to open the lips and the hue
    // says they are open, the redness lost across the window stands for the gap.
    double mass = gap.mass_px;
    if (mass < options_.closure_threshold_px && gap.hue_drop >= kOpenGapHueDrop) mass = gap.hue_mass_px;
    double small = region_weight * opening + (1.0 - region_weight) * mass;
    // Closed lips are shadowed towards their seam: darkness as broad and, by mass, as large
    // as a 1–2 px gap's on a wide mouth, but never as deep. Under a blur of σ a gap of w
    // px darkens its middle by erf(w / (2√2 σ)) of the interior's contrast (≈ 0.5 at
    // w = 1.3 σ); the shadow of lips stays near 0.4. So a gap must reach half the contrast,
    // or show a colour that is not the lips': shading dims a lip but keeps its hue (the
    // seams of closed rendered and drawn lips lose at most 0.13 of their redness), while
    // teeth under the upper lip's shadow, about as bright as lip and so far short of half
    // the contrast in a 2.5 px gap, lose 0.35–0.7 of it, and GRID's lwbsza's grey teeth
    // in a 4–6 px gap between its 30 px lips 0.28 (kOpenGapHueDrop was 0.3, and those
    // frames read closed; at 0.2 compare.py's GRID opening r over its crops went 0.857 →
    // 0.865, lwbsza 0.790 → 0.812, brbk7n 0.824 → 0.859). A seam that keeps the lips' hue
    // may still reach 0.69 (the photo render's, under its light), so a gap that keeps it
    // must be deeper: a dark gap without teeth reaches 0.7 once about 2σ wide.
    if (small < options_.closure_threshold_px || !ThinGapIsOpen(gap)) small = 0.0;
    const double mid = 0.5 * (g.inner_lower - g.inner_upper);
    current.inner_upper_px = 0.5 * small - mid;
    current.inner_lower_px = 0.5 * small + mid;
  }
  result.lips = current;
  result.next = current;
  result.next.centre_x_px = untipped.centre_x_px;
  result.next.centre_y_px = untipped.centre_y_px;
  result.next.angle_rad = untipped.angle_rad;
  result.next.half_width_px = untipped.half_width_px;
  result.next.inner_half_width_px = std::min(current.inner_half_width_px, untipped.half_width_px);
  {
    // The heights were measured from the tipped corner line; re-expressed about the
    // untipped centre, so the next frame's template puts every edge where it was found.
    const double nx = -std::sin(untipped.angle_rad), ny = std::cos(untipped.angle_rad);
    const double drop = (current.centre_x_px - untipped.centre_x_px) * nx +
                        (current.centre_y_px - untipped.centre_y_px) * ny;
    result.next.outer_upper_px = std::max(kMinHeightPx, current.outer_upper_px - drop);
    result.next.outer_lower_px = std::max(kMinHeightPx, current.outer_lower_px + drop);
    result.next.inner_upper_px = current.inner_upper_px - drop;
    result.next.inner_lower_px = current.inner_lower_px + drop;
  }
  result.measures = Measure(current);
  // The width reported reaches the tips that unmixing colours finds (see RefineCorner); the
  // template, the heights measured about its corner line and the next frame's start keep
  // the scores' tips. Fed back into the fit too, they read the photo face's 40 px mouths
  // no worse, but a 40 px mouth's thin upper lip over teeth at noise 5 then collapsed onto
  // the teeth (bench_tracking's case: opening MAE 0.44 → 0.53 px, over its target).
  result.measures.width_px += unmixed_extra_px;
  // And the lower reported reaches only to the lower lip's chroma edge where the scores'
  // edge lies in the shadow below it (see LowerLipChromaEdge; FitHints::lower_edge_px).
  // The template keeps the scores' edge, as it keeps their tips: fed back, the fit and the
  // colours it teaches moved too, and pcavs_741400104's opening r over compare.py's crops
  // fell from 0.43 to 0.23.
  {
    const Geometry measured = FromParams(ToParams(current, patch));
    double rows = 0.0;
    if (LowerLipChromaEdge(patch, measured, &rows)) {
      const double above = -rows * patch.step * measured.cos_a;
      const double share = std::clamp((above - kChromaEdgeFromPx) / (kChromaEdgeFullPx - kChromaEdgeFromPx), 0.0, 1.0);
      result.lower_edge_px = -above * share;
    }
    const std::optional<double> lower_edge = hints.lower_edge_px ? hints.lower_edge_px : result.lower_edge_px;
    if (lower_edge) result.measures.lower_px = std::max(kMinHeightPx, result.measures.lower_px + *lower_edge);
  }
  result.confidence = ContoursInFrame(bgr, current) ? Confidence(patch, g) : 0.0;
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
  DropGapPixels(&lip);
  DropGapPixels(&lower_lip);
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
