#include "render/mouth_painter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dvm::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kProfileBins = 256;
// The shadow band between the lower lip's inner edge and the tongue: a share of the gap
// (the tongue drops further behind the teeth as the jaw opens) plus a share of the width.
constexpr double kTongueSetback = 0.15;
constexpr double kTongueSetbackWidth = 0.01;

struct Bounds {
  int x0, y0, width, height;
};

Bounds GridAround(const std::vector<Point2>& polygon) {
  double min_x = polygon[0].x, max_x = polygon[0].x, min_y = polygon[0].y, max_y = polygon[0].y;
  for (const Point2& p : polygon) {
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
  const int x0 = static_cast<int>(std::floor(min_x)) - 1;
  const int y0 = static_cast<int>(std::floor(min_y)) - 1;
  return {x0, y0, static_cast<int>(std::ceil(max_x)) - x0 + 2,
          static_cast<int>(std::ceil(max_y)) - y0 + 2};
}

// The share of the lips' colour at relative depth v (0 at the seam, 1 at the outer edge):
// the seam is shadowed, the upper lip faces down and is darker, the lower lip catches the
// light in its middle.
double UpperLipShade(double v) { return 0.72 + 0.22 * std::min(1.0, v / 0.35); }
double LowerLipShade(double v) {
  const double h = (v - 0.5) / 0.2;
  const double bump = std::max(0.0, 1.0 - h * h / 3.0);  // ≈ exp(−h²), cheaper
  return 0.74 + 0.26 * std::min(1.0, v / 0.3) + 0.12 * bump * bump * bump;
}

// Dark lines between the incisors, about 0.085 of the width apart, the first at the middle.
double ToothGaps(double x_over_width) {
  const double c = 0.5 + 0.5 * std::cos(2.0 * kPi * x_over_width / 0.085);
  const double c2 = c * c;
  return 1.0 - 0.18 * c2 * c2 * c2 * c2;
}

float Channel(double value) { return static_cast<float>(std::clamp(value, 0.0, 255.0)); }

}  // namespace

void MouthPainter::Paint(const MouthOutline& outline, const MouthStyle& style,
                         const MouthColours& colours, media::VideoFrame* frame) {
  if (frame->format != media::PixelFormat::kBgr24) {
    throw std::invalid_argument("mouth painter: the frame must be BGR");
  }
  const std::vector<Point2> outer = OuterPolygon(outline);
  const Bounds grid = GridAround(outer);
  // Nothing of the mouth inside the frame: nothing to do.
  if (grid.x0 >= frame->width || grid.y0 >= frame->height || grid.x0 + grid.width <= 0 ||
      grid.y0 + grid.height <= 0) {
    return;
  }
  outer_.Reset(grid.x0, grid.y0, grid.width, grid.height);
  inner_.Reset(grid.x0, grid.y0, grid.width, grid.height);
  teeth_.Reset(grid.x0, grid.y0, grid.width, grid.height);
  outer_.AddPolygon(outer);
  inner_.AddPolygon(InnerPolygon(outline));
  teeth_.AddPolygon(outline.teeth);
  outer_.Resolve();
  inner_.Resolve();
  teeth_.Resolve();

  const Point2 left = outline.outer_upper.front();
  const Point2 right = outline.outer_upper.back();
  const double width = std::hypot(right.x - left.x, right.y - left.y);
  const Point2 axis{(right.x - left.x) / width, (right.y - left.y) / width};
  const Point2 up{axis.y, -axis.x};
  const Point2 centre{(left.x + right.x) / 2.0, (left.y + right.y) / 2.0};
  const double half = outline.half_width_px;
  const double teeth_depth = std::max(1e-6, outline.teeth_depth_px);

  // Shading only needs the profile approximately: sample it once per frame.
  profile_.resize(kProfileBins + 1);
  for (int k = 0; k <= kProfileBins; ++k) {
    profile_[k] = ProfileAt(outline, style, -1.0 + 2.0 * k / kProfileBins);
  }
  auto profile_at = [&](double u) {
    const double f = (u + 1.0) * 0.5 * kProfileBins;
    const int k = std::min(kProfileBins - 1, static_cast<int>(f));
    const double w = f - k;
    const MouthProfile& a = profile_[k];
    const MouthProfile& b = profile_[k + 1];
    return MouthProfile{a.outer_upper + w * (b.outer_upper - a.outer_upper),
                        a.outer_lower + w * (b.outer_lower - a.outer_lower),
                        a.inner_upper + w * (b.inner_upper - a.inner_upper),
                        a.inner_lower + w * (b.inner_lower - a.inner_lower)};
  };

  const int i_begin = std::max(0, -grid.x0);
  const int i_end = std::min(grid.width, frame->width - grid.x0);
  const int j_begin = std::max(0, -grid.y0);
  const int j_end = std::min(grid.height, frame->height - grid.y0);
  for (int j = j_begin; j < j_end; ++j) {
    const float* c_outer = outer_.Row(j);
    const float* c_inner = inner_.Row(j);
    const float* c_teeth = teeth_.Row(j);
    uint8_t* row = frame->pixels.data() + (static_cast<size_t>(grid.y0 + j) * frame->width) * 3;
    const double dy = grid.y0 + j - centre.y;
    for (int i = i_begin; i < i_end; ++i) {
      const double co = c_outer[i];
      if (co <= 0.0) continue;
      const double ci = std::min<double>(c_inner[i], co);
      const double ct = std::min<double>(c_teeth[i], ci);
      const double dx = grid.x0 + i - centre.x;
      const double x = dx * axis.x + dy * axis.y;
      const double y = dx * up.x + dy * up.y;
      const double u = std::clamp(x / half, -1.0, 1.0);
      const MouthProfile p = profile_at(u);
      const double u2 = u * u;

      uint8_t* px = row + static_cast<size_t>(grid.x0 + i) * 3;
      const double w_skin = 1.0 - co;
      double b = w_skin * px[0], g = w_skin * px[1], r = w_skin * px[2];
      const double w_lip = co - ci;
      if (w_lip > 0.0) {
        double shade;
        if (y >= 0.5 * (p.inner_upper + p.inner_lower)) {
          const double span = std::max(1e-6, p.outer_upper - p.inner_upper);
          shade = UpperLipShade(std::clamp((y - p.inner_upper) / span, 0.0, 1.0));
        } else {
          const double span = std::max(1e-6, p.inner_lower - p.outer_lower);
          shade = LowerLipShade(std::clamp((p.inner_lower - y) / span, 0.0, 1.0));
        }
        shade *= 1.0 - 0.2 * u2 * u2 * u2;  // the corners recede into shadow
        b += w_lip * Channel(colours.lip.b * shade);
        g += w_lip * Channel(colours.lip.g * shade);
        r += w_lip * Channel(colours.lip.r * shade);
      }
      const double w_interior = ci - ct;
      if (w_interior > 0.0) {
        // From the tongue near the lower lip to darkness under the upper lip. The tongue
        // lies behind the lower incisors, so a band of the cavity's shadow separates it
        // from the lip: without it the tongue met the lip's shaded inner edge in the same
        // colour, and that edge could not be seen.
        const double gap = std::max(1e-6, p.inner_upper - p.inner_lower);
        const double rise = std::clamp((y - p.inner_lower) / gap, 0.0, 1.0);
        const double band = kTongueSetback * gap + kTongueSetbackWidth * outline.drawn.width_px;
        const double behind = std::clamp((y - p.inner_lower) / band, 0.0, 1.0);
        const double tongue = std::max(0.0, 1.0 - rise / 0.45) * (1.0 - u2) * behind;
        const double dark = w_interior * (0.75 + 0.25 * (1.0 - rise));
        const Bgr& I = colours.interior;
        const Bgr& T = colours.tongue;
        b += dark * (I.b + tongue * (T.b - I.b));
        g += dark * (I.g + tongue * (T.g - I.g));
        r += dark * (I.r + tongue * (T.r - I.r));
      }
      if (ct > 0.0) {
        const double below_lip = std::clamp((p.inner_upper - y) / (0.25 * teeth_depth), 0.0, 1.0);
        const double shade = (1.0 - 0.45 * u2) * (0.7 + 0.3 * below_lip) *
                             ToothGaps(x / outline.drawn.width_px);
        b += ct * Channel(colours.teeth.b * shade);
        g += ct * Channel(colours.teeth.g * shade);
        r += ct * Channel(colours.teeth.r * shade);
      }
      px[0] = static_cast<uint8_t>(std::clamp(b + 0.5, 0.0, 255.0));
      px[1] = static_cast<uint8_t>(std::clamp(g + 0.5, 0.0, 255.0));
      px[2] = static_cast<uint8_t>(std::clamp(r + 0.5, 0.0, 255.0));
    }
  }
}

}  // namespace dvm::render
