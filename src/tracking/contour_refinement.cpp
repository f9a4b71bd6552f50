#include "tracking/contour_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace dvm::tracking::detail {
namespace {

// The columns within 12 % of the half-width of the middle, and the rows where `curve`
// crosses them: a midpoint measured there is not bent by the curve's shape terms.
void CentralColumns(const Patch& patch, const Geometry& g, Curve curve, std::vector<int>* columns,
                    std::vector<double>* rows) {
  const double reach = std::max(1.0 * patch.step, 0.12 * g.half);
  for (int i = 0; i < patch.cols; ++i) {
    double local_u;
    const double v = ColumnV(g, curve, patch.U(i), &local_u);
    if (std::abs(local_u) <= reach) {
      columns->push_back(i);
      rows->push_back(patch.Row(v));
    }
  }
}

// The patch's colour in `column` at fractional row r (clamped to the patch), linearly
// interpolated down the column.
cv::Vec3d ColourAt(const Patch& patch, int column, double r) {
  r = std::clamp(r, 0.0, patch.rows - 1.001);
  const int j = static_cast<int>(r);
  const double tau = r - j;
  const cv::Vec3b a = patch.bgr.at<cv::Vec3b>(j, column);
  const cv::Vec3b b = patch.bgr.at<cv::Vec3b>(std::min(j + 1, patch.rows - 1), column);
  cv::Vec3d colour;
  for (int k = 0; k < 3; ++k) colour[k] = (1.0 - tau) * a[k] + tau * b[k];
  return colour;
}

// The mean colour of the central columns at v offset `t` (px) from curve + shift.
cv::Vec3d ProfileColour(const Patch& patch, const std::vector<int>& columns,
                        const std::vector<double>& rows, double t) {
  cv::Vec3d sum(0, 0, 0);
  for (size_t c = 0; c < columns.size(); ++c) sum += ColourAt(patch, columns[c], rows[c] + t / patch.step);
  return sum * (1.0 / static_cast<double>(columns.size()));
}

// Where `share(t)` (0 at `from`, rising towards 1 across an edge) first reaches 1/2, read
// every `spacing` px up to `to` and interpolated linearly from the sample before: the
// half-way crossing of a colour profile projected onto the axis between its two sides.
// False when it never gets there.
template <typename Share>
bool HalfCrossing(double from, double to, double spacing, const Share& share, double* at) {
  double previous = 0.0;
  for (double t = from + spacing; t <= to + 1e-9; t += spacing) {
    const double p = share(t);
    if (p >= 0.5) {
      *at = t - spacing + spacing * (0.5 - previous) / std::max(1e-9, p - previous);
      return true;
    }
    previous = p;
  }
  return false;
}

// Φ(z) and φ(z) of the standard normal, tabulated over |z| ≤ 8 and interpolated:
// FitNarrowGap needs tens of thousands of each per frame.
class NormalTable {
 public:
  NormalTable() {
    for (int k = 0; k < kSize; ++k) {
      const double z = -kReach + static_cast<double>(k) / kPerUnit;
      cdf_[k] = 0.5 * std::erfc(-z / std::sqrt(2.0));
      pdf_[k] = std::exp(-0.5 * z * z) / std::sqrt(2.0 * 3.14159265358979323846);
    }
  }
  void At(double z, double* cdf, double* pdf) const {
    const double f = (std::clamp(z, -kReach, kReach) + kReach) * kPerUnit;
    const int k = std::min(kSize - 2, static_cast<int>(f));
    const double w = f - k;
    *cdf = cdf_[k] + w * (cdf_[k + 1] - cdf_[k]);
    *pdf = pdf_[k] + w * (pdf_[k + 1] - pdf_[k]);
  }

 private:
  static constexpr double kReach = 8.0;
  static constexpr int kPerUnit = 128;
  static constexpr int kSize = static_cast<int>(2 * kReach) * kPerUnit + 1;
  std::array<double, kSize> cdf_{}, pdf_{};
};

const NormalTable& Normal() {
  static const NormalTable table;
  return table;
}

}  // namespace

// Sub-pixel v offset (rows) that best places one contour over the central columns alone.
double RefineCentre(const Patch& patch, const Geometry& g, Curve curve, const FitOptions& options) {
  const bool outer = curve == Curve::kUpper || curve == Curve::kLower;
  const std::vector<float>& values = outer ? patch.s : patch.t;
  const std::vector<double>& prefix = outer ? patch.ps : patch.pt;
  const std::vector<float>& slope = outer ? patch.ds : patch.dt;
  // Moving the upper boundary down loses score above it: the sign says which side is inside.
  const double sign = (curve == Curve::kUpper || curve == Curve::kInnerUpper) ? -1.0 : 1.0;
  std::vector<int> columns;
  std::vector<double> rows;
  CentralColumns(patch, g, curve, &columns, &rows);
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


// The scores the energies read are not affine where teeth meet a lip (the interior score
// is the largest of a brightness and a redness term), so their zero crossing sits on the
// lip side of the true edge and a gap with teeth measured ~1 px too tall. Colour itself
// is affine under blur and chroma subsampling: across a blurred step from lip colour L to
// interior colour I, the projection p = (c − L)·(I − L)/|I − L|² rises from 0 to 1 and
// passes 1/2 at the edge whatever the blur, as long as L and I are read beyond it. So L
// and I are read d px either side of the current edge on the central columns' mean
// profile, the 1/2 crossing found, and the read repeated about it until it settles.
bool RefineGapEdge(const Patch& patch, const Geometry& g, Curve curve, double* rows_shift) {
  const double inward = curve == Curve::kInnerUpper ? 1.0 : -1.0;  // towards the interior
  const double opening = g.inner_upper + g.inner_lower;
  const double d = std::clamp(0.3 * opening, 1.5, 2.5);
  std::vector<int> columns;
  std::vector<double> rows;
  CentralColumns(patch, g, curve, &columns, &rows);
  if (columns.empty()) return false;
  constexpr double kMinContrast = 24.0;  // grey levels between lip and interior
  constexpr double kSpacing = 0.125;     // px between profile samples
  // Start from the first step met coming from the lip's own side: the scores may have
  // put the contour on a later one (a tongue as red as the lower lip but darker, then the
  // dark behind it, reads as lip up to the dark). A step, not the lips' own shading, which
  // darkens them towards the gap as a broad ramp: above the gap, where the upper teeth or
  // the dark meet the lip, the step must also be at least 0.4 of the strongest one there;
  // below it a tongue may meet the lip with far less contrast than the dark behind it.
  const double lip_px = curve == Curve::kInnerUpper ? g.upper - g.inner_upper : g.lower - g.inner_lower;
  // The scan starts this far inside the lip's outer edge: beyond the blur of that edge
  // (and the ~1.5 px the search's outer contour may lie past it), else that edge is the
  // first step met and the whole lip reads as gap (GRID's brbk7n, 40 px: 22.7 px for 10).
  const double margin = std::max(1.0, 0.25 * lip_px) + 1.5;
  double shift = 0.0;
  {
    constexpr double kHalfWindowPx = 1.25;  // a blurred step's width, not a ramp's
    constexpr double kUpperStepShare = 0.4;
    constexpr double kLipSideScore = 0.8;  // see below
    constexpr double kScanPx = 0.25;
    constexpr double kOwnStepDip = 0.3;
    auto contrast = [&](double e) {
      const cv::Vec3d step = ProfileColour(patch, columns, rows, e + inward * kHalfWindowPx) -
                             ProfileColour(patch, columns, rows, e - inward * kHalfWindowPx);
      return std::sqrt(step.dot(step));
    };
    std::vector<double> ks, cs;  // k px from the contour towards the lip, and the contrast there
    for (double k = lip_px - margin - kHalfWindowPx; k >= -d; k -= kScanPx) {
      ks.push_back(k);
      cs.push_back(contrast(-inward * k));
    }
    const double strongest = cs.empty() ? 0.0 : *std::max_element(cs.begin(), cs.end());
    const double least = std::max(kMinContrast, curve == Curve::kInnerUpper ? kUpperStepShare * strongest : 0.0);
    // A local maximum within the scan: rising to it and falling after (a step just beyond
    // the scan's lip-side end, the blurred outer edge, only falls). And a step of its own:
    // before the contrast climbs above it again it must fall by kOwnStepDip of itself
    // (noise makes local maxima on a lip's shading ramp that runs into the real edge).
    auto own_step = [&](size_t peak) {
      for (size_t m = peak + 1; m < cs.size(); ++m) {
        if (cs[m] <= (1.0 - kOwnStepDip) * cs[peak]) return true;
        if (cs[m] > cs[peak]) return false;
      }
      return true;
    };
    // Below the gap a step counts only where it darkens towards the gap (the dark, or a
    // tongue), or where what lies on its gap side is not clearly lip (teeth: their lip
    // score is under kLipSideScore). A step that brightens towards the gap into more lip
    // is the lower lip's own: where its lit upper part meets the darker rest (GRID's
    // lbax4n, frame 39: a third of the gap's contrast, 6 px inside the lip), or its outer
    // edge over the shadow below it, when the search's outer contour lies in that shadow
    // (pcavs_741400104, frame 249: the scan began 4 px inside it, and the gap read 12.7 px
    // for the landmark net's 2.7).
    auto darker_inward = [&](double k) {
      const double e = -inward * k;
      return Luma(ProfileColour(patch, columns, rows, e + inward * kHalfWindowPx)) <
             Luma(ProfileColour(patch, columns, rows, e - inward * kHalfWindowPx));
    };
    auto lip_inward = [&](double k) {
      const double e = -inward * k + inward * kHalfWindowPx;
      double sum = 0.0;
      for (size_t c = 0; c < columns.size(); ++c) {
        sum += Sample(patch.s, patch.rows, columns[c], rows[c] + e / patch.step);
      }
      return sum / static_cast<double>(columns.size()) >= kLipSideScore;
    };
    for (size_t n = 2; n < cs.size(); ++n) {
      if (cs[n - 1] >= least && cs[n] < cs[n - 1] && cs[n - 1] > cs[n - 2] && own_step(n - 1) &&
          (curve == Curve::kInnerUpper || darker_inward(ks[n - 1]) || !lip_inward(ks[n - 1]))) {
        shift = -inward * ks[n - 1];
        break;
      }
    }
  }
  for (int round = 0; round < 4; ++round) {
    const cv::Vec3d lip = ProfileColour(patch, columns, rows, shift - inward * d);
    const cv::Vec3d interior = ProfileColour(patch, columns, rows, shift + inward * d);
    const cv::Vec3d axis = interior - lip;
    const double norm2 = axis.dot(axis);
    if (norm2 < kMinContrast * kMinContrast) return false;
    auto share = [&](double t) {
      return (ProfileColour(patch, columns, rows, shift + inward * t) - lip).dot(axis) / norm2;
    };
    double crossing = 0.0;
    if (!HalfCrossing(-d, d, kSpacing, share, &crossing)) return false;
    shift += inward * crossing;
    if (std::abs(crossing) < 0.02) break;
  }
  const double limit = std::max(2.5, lip_px);
  *rows_shift = std::clamp(shift, -limit, limit) / patch.step;
  return true;
}

namespace {

// Chroma has half the rows of luma (4:2:0), so a chroma edge is good to a px: where luma
// steps by kMinLumaStep or more within kLumaReachPx of it, the edge is the steepest such
// step's half-way crossing (else the chroma edge as it is).
double LumaEdgeNear(const Patch& patch, const std::vector<int>& columns, const std::vector<double>& rows,
                    double edge) {
  constexpr double kLumaReachPx = 1.5, kHalfStepPx = 1.25, kSpacing = 0.125;
  constexpr double kMinLumaStep = 8.0;  // grey levels across the step
  auto luma = [&](double t) { return Luma(ProfileColour(patch, columns, rows, t)); };
  double steepest = 0.0, at = edge;
  for (double t = edge - kLumaReachPx; t <= edge + kLumaReachPx + 1e-9; t += kSpacing) {
    const double step = std::abs(luma(t + 0.5) - luma(t - 0.5));
    if (step > steepest) {
      steepest = step;
      at = t;
    }
  }
  const double above = luma(at - kHalfStepPx), below = luma(at + kHalfStepPx);
  if (std::abs(below - above) < kMinLumaStep) return edge;
  auto share = [&](double t) { return (luma(t) - above) / (below - above); };
  double crossing = edge;
  HalfCrossing(at - kHalfStepPx, at + kHalfStepPx, kSpacing, share, &crossing);
  return crossing;
}

}  // namespace

// The lower lip's outer edge is read by the scores where lip-vs-skin crosses 0, and that
// discriminant weighs brightness: the shadow under a lower lip (darker than the lit skin,
// and so more like the lip) passes for lip, and on GRID the edge read 1–4 px into it (by
// eye on brbk7n and lbax4n, every 15th frame). Chroma tells them apart: the shadow keeps
// the skin's chroma, while the lip is redder (on lbax4n's frame 60 the central column's
// R − Y is 82–89 on the lip, 70–72 over 4 px of shadow as dark as the lip, 74 on the skin
// beyond). Chroma (R − Y, B − Y) is affine under blur, so along the central columns' mean
// profile the projection onto the lip→skin chroma axis passes 1/2 at the lip's edge
// whatever the blur: the first such crossing below the lower lip's middle, found again
// from luma near it (LumaEdgeNear).
bool LowerLipChromaEdge(const Patch& patch, const Geometry& g, double* rows_shift) {
  std::vector<int> columns;
  std::vector<double> rows;
  CentralColumns(patch, g, Curve::kLower, &columns, &rows);
  if (columns.empty()) return false;
  constexpr double kMinChroma = 3.0;  // grey levels between the lip's and the skin's chroma
  constexpr double kSpacing = 0.125;  // px between profile samples
  auto chroma = [&](double t) {
    const cv::Vec3d c = ProfileColour(patch, columns, rows, t);
    const double y = Luma(c);
    return cv::Vec2d(c[2] - y, c[0] - y);
  };
  const double lip_px = g.lower - g.inner_lower;
  if (lip_px < 2.0) return false;
  const double lip_mid = -0.5 * lip_px;
  const double skin_at = std::max(4.0, 0.4 * g.half);
  const cv::Vec2d lip = chroma(lip_mid), skin = chroma(skin_at);
  const cv::Vec2d axis = skin - lip;
  const double norm2 = axis.dot(axis);
  if (norm2 < kMinChroma * kMinChroma) return false;
  auto share = [&](double t) { return (chroma(t) - lip).dot(axis) / norm2; };
  double edge = 0.0;
  if (!HalfCrossing(lip_mid, skin_at, kSpacing, share, &edge)) return false;
  *rows_shift = LumaEdgeNear(patch, columns, rows, edge) / patch.step;
  return true;
}

// A gap a few px tall is too narrow for RefineGapEdge: what lies 1.5 px inside an edge
// is already the blur of the teeth under the upper lip with the dark below them, and the
// lips darken towards the gap. Both that read and the scores put the lower edge 1–2 px
// into the lower lip (at 4.8 px of a 160 px render, +2.2 px of opening). So the central
// columns' pixels across the whole gap are fitted at once by a model of what is there:
// the upper lip (a colour and a linear shading ramp), an interior of two parts (the
// first with a ramp from the upper edge to the second's: teeth shaded by the lip above
// them), the lower lip (a colour and a ramp), every step blurred by one Gaussian of σ.
// Given the three edges and σ the colours are linear, so a trial is a 7×7 least-squares
// solve for the three channels; edges and σ come from scans. The scores err only outward
// (their zero crossing sits on the lip side of the edge), so the lip edges move only
// inward, by at most kMovePx, and the interior's own edge keeps kPartPx from both so a
// uniform interior cannot fold it into a lip edge.
bool FitNarrowGap(const Patch& patch, const Geometry& g, double* upper_shift_px, double* lower_shift_px) {
  constexpr double kMovePx = 1.5, kPartPx = 1.0, kLipReachPx = 3.0;
  const double reach_u = std::min(kLipReachPx, 0.6 * (g.upper - g.inner_upper));
  const double reach_l = std::min(kLipReachPx, 0.6 * (g.lower - g.inner_lower));
  const double opening = g.inner_upper + g.inner_lower;
  if (opening < 2.0 * kPartPx) return false;
  struct Column {
    int i;
    double top, bottom, middle;  // v (px) of the inner contours and halfway between them
  };
  std::vector<int> central;
  std::vector<double> rows;  // patch rows of the upper contour; the fit below works in v
  CentralColumns(patch, g, Curve::kInnerUpper, &central, &rows);
  std::vector<Column> columns;
  for (const int i : central) {
    const double top = ColumnV(g, Curve::kInnerUpper, patch.U(i), nullptr);
    const double bottom = ColumnV(g, Curve::kInnerLower, patch.U(i), nullptr);
    columns.push_back({i, top, bottom, 0.5 * (top + bottom)});
  }
  struct Sample {
    double v;
    const Column* column;
    cv::Vec3d colour;
  };
  std::vector<Sample> samples;
  for (const Column& column : columns) {
    const int j0 = std::max(0, static_cast<int>(std::ceil(patch.Row(column.top - reach_u))));
    const int j1 = std::min(patch.rows - 1, static_cast<int>(std::floor(patch.Row(column.bottom + reach_l))));
    for (int j = j0; j <= j1; ++j) {
      const cv::Vec3b c = patch.bgr.at<cv::Vec3b>(j, column.i);
      samples.push_back({(j - patch.cj) * patch.step, &column, cv::Vec3d(c[0], c[1], c[2])});
    }
  }
  constexpr int kBasis = 7;
  if (samples.size() < 4 * kBasis) return false;
  double colour_energy = 0.0;
  for (const Sample& sample : samples) colour_energy += sample.colour.dot(sample.colour);

  // upper, lower: the lip edges' shifts (px, down positive); part: the interior's own
  // edge from the gap's middle (px); sigma: the blur (px).
  struct Model {
    double upper = 0.0, lower = 0.0, part = 0.0, sigma = 1.0;
  };
  // The squared residual of the best colours for `m`.
  auto residual = [&](const Model& m) {
    cv::Matx<double, kBasis, kBasis> normal = cv::Matx<double, kBasis, kBasis>::zeros();
    cv::Matx<double, kBasis, 3> moments = cv::Matx<double, kBasis, 3>::zeros();
    const NormalTable& normal_table = Normal();
    const double inv = 1.0 / m.sigma;
    for (const Sample& sample : samples) {
      const double top = sample.column->top + m.upper, bottom = sample.column->bottom + m.lower;
      const double part = sample.column->middle + m.part;
      const double d1 = sample.v - top, d2 = sample.v - part, d3 = sample.v - bottom;
      double c1, p1, c2, p2, c3, p3;
      normal_table.At(d1 * inv, &c1, &p1);
      normal_table.At(d2 * inv, &c2, &p2);
      normal_table.At(d3 * inv, &c3, &p3);
      // Blurred max(d, 0) is d·Φ + σ·φ; blurred min(d, 0) is that minus d.
      const double ramp1 = d1 * c1 + m.sigma * p1, ramp2 = d2 * c2 + m.sigma * p2;
      const double basis[kBasis] = {1.0, ramp1 - d1, c1, ramp1 - ramp2, c2, c3, d3 * c3 + m.sigma * p3};
      for (int r = 0; r < kBasis; ++r) {
        for (int k = r; k < kBasis; ++k) normal(r, k) += basis[r] * basis[k];
        for (int ch = 0; ch < 3; ++ch) moments(r, ch) += basis[r] * sample.colour[ch];
      }
    }
    for (int r = 0; r < kBasis; ++r) {
      normal(r, r) += 1e-3;
      for (int k = 0; k < r; ++k) normal(r, k) = normal(k, r);
    }
    const cv::Matx<double, kBasis, 3> colours = normal.solve(moments, cv::DECOMP_CHOLESKY);
    double explained = 0.0;
    for (int r = 0; r < kBasis; ++r) {
      for (int ch = 0; ch < 3; ++ch) explained += colours(r, ch) * moments(r, ch);
    }
    return colour_energy - explained;
  };
  auto allowed = [&](const Model& m) {
    const double part = 0.5 * opening + m.part;  // from the template's upper edge
    return m.upper >= 0.0 && m.upper <= kMovePx && m.lower <= 0.0 && m.lower >= -kMovePx &&
           part >= m.upper + kPartPx && part <= opening + m.lower - kPartPx;
  };
  Model best;
  double least = residual(best);
  auto scan = [&](double Model::*field, double from, double to, double step) {
    for (double value = from; value <= to + 1e-9; value += step) {
      Model trial = best;
      trial.*field = value;
      if (!allowed(trial)) continue;
      const double r = residual(trial);
      if (r < least) {
        least = r;
        best = trial;
      }
    }
  };
  // Coarse, then fine: the edges trade against each other and against σ, so each is
  // scanned again once the others have moved.
  scan(&Model::sigma, 0.5, 2.0, 0.25);
  for (int sweep = 0; sweep < 2; ++sweep) {
    scan(&Model::upper, 0.0, kMovePx, 0.125);
    scan(&Model::lower, -kMovePx, 0.0, 0.125);
    scan(&Model::part, -0.5 * opening, 0.5 * opening, 0.25);
    scan(&Model::sigma, std::max(0.4, best.sigma - 0.3), best.sigma + 0.3, 0.1);
  }
  for (int sweep = 0; sweep < 2; ++sweep) {
    scan(&Model::upper, best.upper - 0.125, best.upper + 0.125, 0.025);
    scan(&Model::lower, best.lower - 0.125, best.lower + 0.125, 0.025);
    scan(&Model::part, best.part - 0.2, best.part + 0.2, 0.05);
  }
  *upper_shift_px = best.upper;
  *lower_shift_px = best.lower;
  return true;
}

// The integral over fractional rows r0 to r1 of a column's lip-vs-skin scores clamped to
// [from, 1] and mapped onto [−1, 1], linearly interpolated between rows as Prefix
// integrates patch.m (which is this with from = −1).
double ScoreIntegral(const Patch& patch, int column, double r0, double r1, double from) {
  const size_t base = static_cast<size_t>(column) * patch.rows;
  auto value = [&](int j) {
    const double s = std::clamp<double>(patch.s[base + std::clamp(j, 0, patch.rows - 1)], from, 1.0);
    return 2.0 * (s - from) / (1.0 - from) - 1.0;
  };
  auto at = [&](double r) {
    if (r <= 0.0) return value(0);
    if (r >= patch.rows - 1) return value(patch.rows - 1);
    const int j = static_cast<int>(r);
    const double tau = r - j;
    return value(j) * (1.0 - tau) + value(j + 1) * tau;
  };
  double sum = 0.0, last_r = r0, last_v = at(r0);
  for (int j = static_cast<int>(std::floor(r0)) + 1; j < r1; ++j) {
    const double v = value(j);
    sum += 0.5 * (last_v + v) * (j - last_r);
    last_r = j;
    last_v = v;
  }
  return sum + 0.5 * (last_v + at(r1)) * (r1 - last_r);
}

// One column of a corner's window (RefineCorner): its index, its distance inside the corner
// (negative beyond it), and in its rows the corner line, the band about it (and the whole
// rows within it, first to last, inside the patch) and the fitted interior (clamped to the
// band).
struct TipColumn {
  int i = 0;
  double d = 0.0, line = 0.0, r0 = 0.0, r1 = 0.0, r_iu = 0.0, r_il = 0.0;
  int first = 0, last = -1;
};

// The columns from 6 px beyond `corner` to `reach` inside it, the band `above` and `below`
// the corner line.
std::vector<TipColumn> TipWindow(const Patch& patch, const Geometry& g, cv::Point2d corner, double side,
                                 double reach, double above, double below) {
  const double tilt = g.sin_a / g.cos_a;
  std::vector<TipColumn> window;
  for (int i = 0; i < patch.cols; ++i) {
    const double u = patch.U(i);
    TipColumn c;
    c.i = i;
    c.d = side * (corner.x - u);
    if (c.d < -6.0 || c.d > reach) continue;
    const double line = corner.y + (u - corner.x) * tilt;
    c.line = patch.Row(line);
    c.r0 = patch.Row(line - above);
    c.r1 = patch.Row(line + below);
    c.first = std::max(0, static_cast<int>(std::ceil(c.r0)));
    c.last = std::min(patch.rows - 1, static_cast<int>(std::floor(c.r1)));
    c.r_iu = std::clamp(patch.Row(ColumnV(g, Curve::kInnerUpper, u, nullptr)), c.r0, c.r1);
    c.r_il = std::clamp(patch.Row(ColumnV(g, Curve::kInnerLower, u, nullptr)), c.r0, c.r1);
    window.push_back(c);
  }
  return window;
}

// The window's columns' mouth mass read by unmixing colours (see RefineCorner): the sum over
// each band's whole rows of p clamped to [0, 1.25], the fitted interior counting 1. Empty
// when the tip's lip colour or the skin beyond cannot be read, or differ by less than 10
// grey levels.
std::vector<double> UnmixedMass(const Patch& patch, const std::vector<TipColumn>& window, double reach) {
  auto colour = [&](int i, int j) {
    const cv::Vec3b c = patch.bgr.at<cv::Vec3b>(j, i);
    return cv::Vec3d(c[0], c[1], c[2]);
  };
  constexpr double kLipScore = 0.8, kLipColumnsPx = 2.0, kSkinFromPx = 3.5;
  cv::Vec3d skin(0, 0, 0), lip(0, 0, 0);
  int skin_n = 0, lip_n = 0;
  for (const TipColumn& c : window) {
    if (c.d <= -kSkinFromPx) {
      for (int j = c.first; j <= c.last; ++j, ++skin_n) skin += colour(c.i, j);
    } else if (c.d >= reach - kLipColumnsPx) {
      for (int j = c.first; j <= c.last; ++j) {
        if (patch.s[static_cast<size_t>(c.i) * patch.rows + j] < kLipScore) continue;
        lip += colour(c.i, j);
        ++lip_n;
      }
    }
  }
  if (skin_n < 4 || lip_n < 3) return {};
  skin /= skin_n;
  lip /= lip_n;
  const cv::Vec3d axis = lip - skin;
  const double length2 = axis.dot(axis);
  if (length2 < 100.0) return {};
  std::vector<double> mass;
  for (const TipColumn& c : window) {
    double sum = 0.0;
    for (int j = c.first; j <= c.last; ++j) {
      const bool interior = c.r_il > c.r_iu && j >= c.r_iu && j <= c.r_il;
      sum += interior ? 1.0 : std::clamp((colour(c.i, j) - skin).dot(axis) / length2, 0.0, 1.25);
    }
    mass.push_back(sum * patch.step);
  }
  return mass;
}

// A corner re-measured from the columns near it alone. Each column's "mouth mass" (the
// integral of (s + 1)/2, s clamped to [−1, 1], over a fixed band about the corner line:
// the mouth's thickness in px there, lips and interior alike) is preserved by blur and by
// chroma subsampling, which both eat the thin tip of the lip contour itself. Near the
// corner the thickness grows as k·((1−a)·d·(1 − c·d/R) + a·√(d·R)) with the distance d
// from the tip (a = 0 a pointed corner, a = 1 an ellipse's round end; c lets the sides bow
// over the window R); blurred by a Gaussian of σ across the tip, plus a baseline, it is
// fitted by least squares to the columns from 6 px beyond the tip to R inside (R = 4 to
// 6 px). side = +1 for the right corner, −1 for the left; returns the tip in the patch
// frame (u, v), v from the columns' centroids (see the end).
//
// Where the skin beyond a pointed tip scores below −1 (skin lighter than the colour
// model's mean: −1.19 beyond the drawn splines' tips, −1.0 beyond `dvm render`'s), the
// clamp at −1 drops the paler part of the tip's blurred pixels, and more of it the thinner
// the tip: 240 px splines read 1.06 px narrow. So for a pointed tip the mass is counted
// from just above that skin's own level (measured 4.5 to 6 px beyond the corner). Not for a
// round end: around a thick end H.264's halved chroma leaves the skin 1–3 px out above
// that level, and counted, it read as more round end (ellipses 0.15–0.65 px wider); nor for
// mouths under 60 px, where the tips' reach is averaged over the track and the fragile
// thin upper lips of 40 px mouths moved with it.
//
// The tip is also fitted a second time with each column's mass read by unmixing colours:
// each pixel as a mixture of the tip's own lip colour (the band's pixels scoring at least
// 0.8 in the innermost 2 px of the window) and the skin beyond the corner (3.5 to 6 px out),
// p = (c − S)·(L − S)/|L − S|². Colour stays a mixture under blur and chroma subsampling
// (as RefineGapEdge uses), and luma carries the mixture where H.264's halved chroma has
// lost it: the last 1.5–2 px of small lips (40 px on the photo face), which the scores,
// weighted towards hue, call skin. How much further out that tip lies is returned apart
// (see TemplateFitter::Fit, which adds it to the reported width only).
CornerTip RefineCorner(const Patch& patch, const Geometry& g, double side) {
  constexpr double kTipReachPx = 0.5, kTipReachShare = 0.02;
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
  const std::vector<TipColumn> window = TipWindow(patch, g, corner, side, reach, above, below);
  // The score from which mass is counted (see above): −1, or for a pointed tip of a mouth
  // from 60 px (fully from 100 px) kSkinMargin above the skin's level beyond it, not below
  // the fold (what lies within the margin is noise and the codec's halo: counted from the
  // level itself, `dvm render`'s 100–320 px mouths read 0.05–0.1 px wider).
  constexpr double kSkinFromPx = 4.5, kSkinMargin = 0.05;
  constexpr double kLowestSkin = -1.25;  // the fold: lip_colour_model.cpp
  const double pointed = (1.0 - std::clamp((3.0 * g.blunt - 0.3) / 0.4, 0.0, 1.0)) *
                         std::clamp((g.half - 30.0) / 20.0, 0.0, 1.0);
  double score_floor = -1.0;
  if (pointed > 0.0) {
    double sum = 0.0;
    int count = 0;
    for (const TipColumn& c : window) {
      if (c.d > -kSkinFromPx) continue;
      const size_t base = static_cast<size_t>(c.i) * patch.rows;
      for (int j = c.first; j <= c.last; ++j, ++count) sum += patch.s[base + j];
    }
    if (count > 0) {
      const double skin = std::clamp(sum / count + kSkinMargin, kLowestSkin, -1.0);
      score_floor = -1.0 + pointed * (skin + 1.0);
    }
  }
  auto plain_integral = [&](int i, double r0, double r1) {
    return Prefix(patch.m, patch.pm, patch.rows, i, r1) - Prefix(patch.m, patch.pm, patch.rows, i, r0);
  };
  // `mass` feeds the tip model; `plain_mass`, counted from −1, the tip's v below (a floor
  // under the skin's score would add a baseline there that reads as thickness).
  std::vector<double> d0, mass, plain_mass;
  std::vector<std::vector<double>> coverage;  // per column: mouth cover (0 to 1) per row
  const int band_above = static_cast<int>(std::ceil(above / patch.step));
  const int band_rows = band_above + static_cast<int>(std::ceil(below / patch.step)) + 1;
  for (const TipColumn& c : window) {
    // The fitted interior counts as mouth whatever its colour (teeth, dark, and the grey
    // where they meet).
    const bool interior = c.r_il > c.r_iu;
    double plain = plain_integral(c.i, c.r0, c.r1);
    if (interior) plain += (c.r_il - c.r_iu) - plain_integral(c.i, c.r_iu, c.r_il);
    double integral = plain;
    if (score_floor < -1.0) {
      integral = ScoreIntegral(patch, c.i, c.r0, c.r1, score_floor);
      if (interior) integral += (c.r_il - c.r_iu) - ScoreIntegral(patch, c.i, c.r_iu, c.r_il, score_floor);
    }
    d0.push_back(c.d);
    mass.push_back(0.5 * (integral + (c.r1 - c.r0)) * patch.step);
    plain_mass.push_back(0.5 * (plain + (c.r1 - c.r0)) * patch.step);
    // The column's mouth cover, row by row from the corner line (for the tip's v).
    std::vector<double> cover(band_rows);
    for (int t = 0; t < band_rows; ++t) {
      const double r = c.line + (t - band_above);
      cover[t] = (r >= c.r_iu && r <= c.r_il) ? 1.0 : 0.5 * (Sample(patch.m, patch.rows, c.i, r) + 1.0);
    }
    coverage.push_back(std::move(cover));
  }
  if (d0.size() < 6) return {corner};
  const std::vector<double> unmixed = UnmixedMass(patch, window, reach);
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
  Bounds bounds;
  bounds.lo.fill(0.0);
  bounds.hi.fill(0.0);
  bounds.lo[kTip] = -0.15 * g.half - 1.0;
  // Outwards, no further than blur and chroma subsampling can hide a pointed tip beyond
  // where the template's lip colour ends: on renders the tip lies on average 0.3 px beyond
  // it at 40 px, 0.5 at 100 and 1.1 at 160. A real mouth's lips end bluntly where they
  // meet, and the shading of the skin fold beyond looks like more tip: unbounded, the fit
  // went 2–3 px out at each GRID corner.
  bounds.hi[kTip] = kTipReachPx + kTipReachShare * g.half;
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
  Params first{}, least{};
  first[kTip] = 0.25;
  first[kRound] = 0.15;
  first[kSigma] = 0.1;
  first[kBend] = 0.1;
  least[kTip] = least[kRound] = least[kSigma] = least[kBend] = 0.005;
  // The tip model fitted to one profile of column masses (mass or unmixed).
  auto fit_tip = [&](const std::vector<double>& profile) {
    double mass_mean = 0.0;
    for (double m : profile) mass_mean += m;
    mass_mean /= static_cast<double>(n);
    std::vector<double> model(n);
    auto energy = [&](const Params& p) {
      // Tap by tap over all columns (each column's sum in the same order as column by
      // column), so that the compiler vectorises the columns.
      const double tip = p[kTip], sigma = p[kSigma], round = p[kRound], bend = p[kBend];
      std::fill(model.begin(), model.end(), 0.0);
      double* m = model.data();
      const double* d_in = d0.data();
      for (int t = 0; t < kTaps; ++t) {
        const double spread = tap_z[t] * sigma, w = tap_w[t];
        for (size_t k = 0; k < n; ++k) {
          const double d = std::max(0.0, d_in[k] + tip + spread);
          m[k] += w * ((1.0 - round) * d * (1.0 - bend * d / reach) + round * std::sqrt(d * reach));
        }
      }
      double model_mean = 0.0;
      for (size_t k = 0; k < n; ++k) {
        model[k] /= tap_sum;
        model_mean += model[k];
      }
      model_mean /= static_cast<double>(n);
      double sxy = 0.0, sxx = 0.0;
      for (size_t k = 0; k < n; ++k) {
        sxy += (model[k] - model_mean) * (profile[k] - mass_mean);
        sxx += (model[k] - model_mean) * (model[k] - model_mean);
      }
      const double slope = std::max(0.02, sxx > 1e-12 ? sxy / sxx : 0.02);
      const double base = std::clamp(mass_mean - slope * model_mean, -2.0, 2.0);
      double error = 0.0;
      for (size_t k = 0; k < n; ++k) {
        const double residual = profile[k] - base - slope * model[k];
        error += residual * residual;
      }
      return -error;
    };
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
    CoordinateSearch(energy, bounds, {kTip, kRound, kSigma, kBend}, first, least, 400, &x);
    return x;
  };
  const Params x = fit_tip(mass);
  const double unmixed_extra = unmixed.empty() ? 0.0 : fit_tip(unmixed)[kTip] - x[kTip];
  // Positive kTip moves the tip outwards (d is measured inwards from the old tip).
  const double u = corner.x + side * x[kTip];
  const double on_line = corner.y + (u - corner.x) * tilt;
  // The tip's v from the middles of the columns inside it (a mouth whose lower lip leaves
  // the corner more steeply than its upper has its tip above the band's middle). A
  // column's middle is halfway between where its cover first and last crosses ½, not its
  // cover-weighted centroid: a shaded upper lip scores less lip-like than the lower one,
  // which pulled the centroid down (the photo render's corner line 0.2–0.6 px low, its
  // rounded "u" reading 0.6–1.6 px too much upper lip). Both lips' extents grow alike
  // from the tip, pointed or round, so a column's middle is off the tip by a fixed share
  // of its thickness: fitted on the thickness, weighted by it, the line's value at zero
  // thickness is the tip's (at most 2 px off the line).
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
  std::vector<double> c(band_rows);
  for (size_t k = 0; k < n; ++k) {
    if (plain_mass[k] < 0.5) continue;
    double own = 0.0;
    int top = -1, bottom = -1;  // the first and last rows covered at least ½
    for (int t = 0; t < band_rows; ++t) {
      c[t] = std::max(0.0, (coverage[k][t] - leak[t]) / (1.0 - leak[t]));
      own += c[t];
      if (c[t] >= 0.5) {
        if (top < 0) top = t;
        bottom = t;
      }
    }
    if (own < 0.5 / patch.step || top < 0) continue;
    double top_v = top, bottom_v = bottom;  // the ½ crossings, interpolated
    if (top > 0) top_v -= (c[top] - 0.5) / std::max(1e-9, c[top] - c[top - 1]);
    if (bottom + 1 < band_rows) bottom_v += (c[bottom] - 0.5) / std::max(1e-9, c[bottom] - c[bottom + 1]);
    const double thick = plain_mass[k], w = plain_mass[k];
    const double y = (0.5 * (top_v + bottom_v) - band_above) * patch.step;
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
  return {{u, v}, unmixed_extra};
}

// The interior's dark (or bright) mass across the gap at the centre, in px: for a thin gap
// blur spreads the darkness but keeps its integral. Measured against the lip level just
// outside the window on each side, so lip shading near the gap does not count. `peak` is
// the most interior-like level (0 lip, 1 interior) of the central columns' mean profile in
// the window, `hue_drop` the largest fall of that profile's redness (R − G)/(R + G + B)
// below the lips' just outside it, as a share of the lips' (0 when the lips are not red
// enough to tell): see Fit for why these, not the mass, say whether lips are closed;
// `hue_mass_px` that fall integrated across the window. The window is centred `shift` px
// below the template's seam.
namespace {

// A window off the seam is kept only where the lips' redness falls this much more.
constexpr double kSeamHueMargin = 0.05;

ThinGap ReadThinGapAt(const Patch& patch, const Geometry& g, double shift) {
  const double upper_lip = g.upper - g.inner_upper, lower_lip = g.lower - g.inner_lower;
  const double guard = std::clamp(0.6 * std::min(upper_lip, lower_lip) - 1.0, 1.0, 3.0);
  const double opening = std::max(0.0, g.inner_upper + g.inner_lower);
  const double mid_v = 0.5 * (g.inner_lower - g.inner_upper) + shift;
  const double reach = std::max(1.0 * patch.step, 0.12 * g.half);
  const double band = 1.0;
  constexpr int kProfileSteps = 32;
  std::vector<double> profile(kProfileSteps, 0.0), level(kProfileSteps, 0.0), redness(kProfileSteps, 0.0);
  // Redness is a ratio of the colour's own channels, so shading, which scales them all,
  // leaves it; lips are near 0.25, skin 0.17, teeth and the cavity's shadow lower.
  auto redness_at = [&patch](int i, double r) {
    const cv::Vec3d c = ColourAt(patch, i, r);
    return (c[2] - c[1]) / (c[0] + c[1] + c[2] + 3.0);
  };
  double lip_redness = 0.0;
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
    for (int k = 0; k < kProfileSteps; ++k) {
      const double r = a + (b - a) * (k + 0.5) / kProfileSteps;
      profile[k] += 0.5 * (Sample(patch.t, patch.rows, i, r) + 1.0);
      level[k] += baseline;
      redness[k] += redness_at(i, r);
    }
    lip_redness += 0.25 * (redness_at(i, a - band_rows) + redness_at(i, a - 0.5 * band_rows) +
                           redness_at(i, b + 0.5 * band_rows) + redness_at(i, b + band_rows));
    ++count;
  }
  ThinGap gap;
  if (count == 0) return gap;
  gap.mass_px = total / count;
  for (int k = 0; k < kProfileSteps; ++k) {
    const double base = level[k] / count;
    gap.peak = std::max(gap.peak, (profile[k] / count - base) / std::max(0.2, 1.0 - base));
  }
  // Grey or nearly grey lips (a monochrome camera, a desaturated stream) have no hue to lose.
  constexpr double kMinLipRedness = 0.05;
  lip_redness /= count;
  gap.hue_known = lip_redness >= kMinLipRedness;
  if (gap.hue_known) {
    const double dv = (opening + 2.0 * guard) / kProfileSteps;
    for (int k = 0; k < kProfileSteps; ++k) {
      const double drop = (lip_redness - redness[k] / count) / lip_redness;
      gap.hue_drop = std::max(gap.hue_drop, drop);
      gap.hue_mass_px += std::max(0.0, drop) * dv;
    }
  }
  return gap;
}

}  // namespace

ThinGap ReadThinGap(const Patch& patch, const Geometry& g, double reach_px) {
  ThinGap gap = ReadThinGapAt(patch, g, 0.0);
  for (double shift = 0.5; shift <= reach_px + 1e-9; shift += 0.5) {
    for (double signed_shift : {-shift, shift}) {
      const ThinGap at = ReadThinGapAt(patch, g, signed_shift);
      if (at.hue_drop > gap.hue_drop + kSeamHueMargin) gap = at;
    }
  }
  return gap;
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

}  // namespace dvm::tracking::detail
