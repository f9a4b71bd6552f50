#include "plot/figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "io/atomic_file.h"

namespace dvm::plot {
namespace {

constexpr int kLeftPx = 70, kRightPx = 20, kTopPx = 52, kGapPx = 56, kBottomPx = 62;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar Bgr(Colour c) { return cv::Scalar(c.b, c.g, c.r); }

// Fixed-point coordinates (4 fractional bits) so anti-aliased lines fall between pixels.
constexpr int kShift = 4;
cv::Point Sub(double x, double y) {
  return cv::Point(static_cast<int>(std::lround(x * (1 << kShift))),
                   static_cast<int>(std::lround(y * (1 << kShift))));
}

double NiceStep(double span, int target_ticks) {
  const double raw = span / std::max(1, target_ticks);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10 * magnitude;
}

std::string TickText(double v, double step) {
  char buffer[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

void DrawText(cv::Mat& img, const std::string& text, cv::Point at, double scale, Colour c,
              bool centred = false) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &baseline);
  if (centred) at.x -= size.width / 2;
  cv::putText(img, text, at, kFont, scale, Bgr(c), 1, cv::LINE_AA);
}

}  // namespace

Colour Colour::ForIndex(int index) {
  static const Colour kPalette[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},
                                    {214, 39, 40},  {148, 103, 189}, {140, 86, 75},
                                    {227, 119, 194}, {127, 127, 127}, {188, 189, 34},
                                    {23, 190, 207}};
  const int n = static_cast<int>(sizeof(kPalette) / sizeof(kPalette[0]));
  return kPalette[((index % n) + n) % n];
}

void Panel::AddLine(std::vector<double> x, std::vector<double> y, Colour colour, Stroke stroke,
                    std::string label) {
  Line line;
  line.x = std::move(x);
  line.y = std::move(y);
  line.colour = colour;
  line.stroke = stroke;
  line.label = std::move(label);
  lines_.push_back(std::move(line));
}

void Panel::SetYRange(double lo, double hi) {
  fixed_y_ = true;
  y_lo_ = lo;
  y_hi_ = hi;
}

Figure::Figure(int width_px, int height_px, std::string title)
    : width_px_(width_px), height_px_(height_px), title_(std::move(title)) {
  if (width_px < 200 || height_px < 150 || width_px > 20000 || height_px > 20000) {
    throw std::invalid_argument("figure size must be between 200x150 and 20000x20000 px");
  }
}

Panel& Figure::AddPanel(std::string title, double height_share) {
  panels_.emplace_back(std::move(title), height_share);
  return panels_.back();
}

void Figure::SetTimeRange(double start_ms, double end_ms) {
  fixed_time_ = true;
  start_ms_ = start_ms;
  end_ms_ = end_ms > start_ms ? end_ms : start_ms + 1.0;
}

std::vector<uint8_t> Figure::EncodePng() const {
  cv::Mat img(height_px_, width_px_, CV_8UC3, cv::Scalar(255, 255, 255));
  const Colour ink{30, 30, 30}, grid{225, 225, 225}, faint{120, 120, 120};
  DrawText(img, title_, {kLeftPx, 24}, 0.6, ink);

  double t0 = start_ms_, t1 = end_ms_;
  if (!fixed_time_) {
    t0 = INFINITY;
    t1 = -INFINITY;
    for (const Panel& p : panels_) {
      for (const Line& l : p.lines_) {
        for (double x : l.x) {
          t0 = std::min(t0, x);
          t1 = std::max(t1, x);
        }
      }
    }
    if (!(t1 > t0)) {
      t0 = 0;
      t1 = 1;
    }
  }
  const double plot_w = width_px_ - kLeftPx - kRightPx;
  auto px_x = [&](double t) { return kLeftPx + (t - t0) / (t1 - t0) * plot_w; };

  double total_share = 0;
  for (const Panel& p : panels_) total_share += p.height_share_;
  const double usable = height_px_ - kTopPx - kBottomPx - kGapPx * std::max<int>(0, static_cast<int>(panels_.size()) - 1);
  double top = kTopPx;
  for (const Panel& p : panels_) {
    const double h = usable * p.height_share_ / std::max(total_share, 1e-9);
    double lo = p.y_lo_, hi = p.y_hi_;
    if (!p.fixed_y_) {
      lo = INFINITY;
      hi = -INFINITY;
      for (const Line& l : p.lines_) {
        for (double y : l.y) {
          if (std::isfinite(y)) {
            lo = std::min(lo, y);
            hi = std::max(hi, y);
          }
        }
      }
      if (!(hi > lo)) {
        lo = std::isfinite(lo) ? lo - 0.5 : 0;
        hi = lo + 1;
      }
      const double pad = 0.06 * (hi - lo);
      lo -= pad;
      hi += pad;
    }
    auto px_y = [&](double y) { return top + h - (y - lo) / (hi - lo) * h; };

    // grid and axes
    const double ystep = NiceStep(hi - lo, 5);
    for (double y = std::ceil(lo / ystep) * ystep; y <= hi + 1e-12; y += ystep) {
      cv::line(img, Sub(kLeftPx, px_y(y)), Sub(kLeftPx + plot_w, px_y(y)), Bgr(grid), 1, cv::LINE_AA, kShift);
      DrawText(img, TickText(y, ystep), {6, static_cast<int>(px_y(y)) + 4}, 0.4, faint);
    }
    const double tstep = NiceStep(t1 - t0, 10);
    for (double t = std::ceil(t0 / tstep) * tstep; t <= t1 + 1e-9; t += tstep) {
      cv::line(img, Sub(px_x(t), top), Sub(px_x(t), top + h), Bgr(grid), 1, cv::LINE_AA, kShift);
    }
    cv::rectangle(img, cv::Point(kLeftPx, static_cast<int>(top)),
                  cv::Point(static_cast<int>(kLeftPx + plot_w), static_cast<int>(top + h)), Bgr(faint), 1);
    DrawText(img, p.title_, {kLeftPx, static_cast<int>(top) - 6}, 0.45, ink);

    // marks: boundaries as ticks, labels centred between consecutive marks
    for (size_t m = 0; m < p.marks_.size(); ++m) {
      const double x = px_x(p.marks_[m].x);
      if (x < kLeftPx - 1 || x > kLeftPx + plot_w + 1) continue;
      cv::line(img, Sub(x, top + h), Sub(x, top + h + 6), Bgr(faint), 1, cv::LINE_AA, kShift);
      cv::line(img, Sub(x, top), Sub(x, top + h), Bgr({200, 200, 215}), 1, cv::LINE_AA, kShift);
      const double next = m + 1 < p.marks_.size() ? px_x(p.marks_[m + 1].x) : x;
      if (!p.marks_[m].label.empty()) {
        DrawText(img, p.marks_[m].label, {static_cast<int>((x + next) / 2), static_cast<int>(top + h + 18)}, 0.42, ink, true);
      }
    }

    cv::Mat clip = img(cv::Rect(kLeftPx, static_cast<int>(top), static_cast<int>(plot_w) + 1, static_cast<int>(h) + 1));
    for (const Line& l : p.lines_) {
      const cv::Scalar colour = Bgr(l.colour);
      const int thick = std::max(1, static_cast<int>(std::lround(l.thickness)));
      double best_y = INFINITY;
      cv::Point2d best;
      for (size_t i = 0; i < l.x.size(); ++i) {
        if (!std::isfinite(l.y[i])) continue;
        const double x = px_x(l.x[i]) - kLeftPx, y = px_y(l.y[i]) - top;
        if (y < best_y) {
          best_y = y;
          best = {x, y};
        }
        if (l.stroke == Stroke::kDots) {
          cv::circle(clip, Sub(x, y), 2 << kShift, colour, -1, cv::LINE_AA, kShift);
          continue;
        }
        if (i + 1 >= l.x.size() || !std::isfinite(l.y[i + 1])) continue;
        const double x2 = px_x(l.x[i + 1]) - kLeftPx, y2 = px_y(l.y[i + 1]) - top;
        bool draw = true;
        if (l.stroke != Stroke::kSolid) {
          const double period = l.stroke == Stroke::kDashed ? 14.0 : 6.0;
          draw = std::fmod(x, period) < period * 0.55;
        }
        if (draw) cv::line(clip, Sub(x, y), Sub(x2, y2), colour, thick, cv::LINE_AA, kShift);
      }
      if (!l.label.empty() && std::isfinite(best_y)) {
        DrawText(clip, l.label, {static_cast<int>(best.x) - 4, std::max(12, static_cast<int>(best.y) - 5)}, 0.42, l.colour, true);
      }
    }
    top += h + kGapPx;
  }
  DrawText(img, "time (ms)", {width_px_ / 2, height_px_ - 6}, 0.45, faint, true);
  for (double t = std::ceil(t0 / NiceStep(t1 - t0, 10)) * NiceStep(t1 - t0, 10); t <= t1 + 1e-9;
       t += NiceStep(t1 - t0, 10)) {
    DrawText(img, TickText(t, NiceStep(t1 - t0, 10)), {static_cast<int>(px_x(t)), height_px_ - 22}, 0.38, faint, true);
  }

  std::vector<uint8_t> png;
  if (!cv::imencode(".png", img, png)) throw std::runtime_error("cannot encode PNG");
  return png;
}

void Figure::WritePng(const std::string& path) const {
  const std::vector<uint8_t> png = EncodePng();
  io::WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

}  // namespace dvm::plot
