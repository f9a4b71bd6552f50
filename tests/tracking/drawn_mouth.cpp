#include "tracking/drawn_mouth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "io/atomic_file.h"
#include "media/video_writer.h"

namespace dvm::testing {
namespace {

constexpr int kSuper = 8;
constexpr int kShift = 8;
constexpr double kPi = 3.14159265358979323846;

using Curve = std::vector<cv::Point2d>;  // local (u, v), v down

Curve CatmullRom(const std::vector<cv::Point2d>& points, int per_segment) {
  Curve curve;
  const size_t n = points.size();
  for (size_t i = 0; i + 1 < n; ++i) {
    const cv::Point2d p0 = points[i], p1 = points[i + 1];
    const cv::Point2d m0 = i == 0 ? (p1 - p0) : 0.5 * (p1 - points[i - 1]);
    const cv::Point2d m1 = i + 2 >= n ? (p1 - p0) : 0.5 * (points[i + 2] - p0);
    for (int k = 0; k < per_segment; ++k) {
      const double t = static_cast<double>(k) / per_segment, t2 = t * t, t3 = t2 * t;
      curve.push_back((2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 +
                      (-2 * t3 + 3 * t2) * p1 + (t3 - t2) * m1);
    }
  }
  curve.push_back(points.back());
  return curve;
}

Curve Scaled(const std::vector<cv::Point2d>& unit, double half_width, double height) {
  std::vector<cv::Point2d> points;
  for (const cv::Point2d& p : unit) points.emplace_back(p.x * half_width, p.y * height);
  return CatmullRom(points, 24);
}

Curve Arc(double half_width, double height, int points) {  // left → right, v = height·sin
  Curve curve;
  for (int k = 0; k <= points; ++k) {
    const double t = kPi - kPi * k / points;
    curve.emplace_back(half_width * std::cos(t), height * std::sin(t));
  }
  return curve;
}

struct Contours {
  Curve upper, lower, inner_upper, inner_lower;  // each left → right
};

Contours Build(const DrawnMouth& m, DrawStyle style) {
  const double w = 0.5 * m.width_px, wi = 0.5 * m.inner_width_px;
  const double inner_lower = m.opening_px - m.inner_upper_px;
  Contours c;
  if (style == DrawStyle::kEllipses) {
    c.upper = Arc(w, -m.upper_px, 64);
    c.lower = Arc(w, m.lower_px, 64);
    c.inner_upper = Arc(wi, -m.inner_upper_px, 48);
    c.inner_lower = Arc(wi, inner_lower, 48);
  } else {
    c.upper = Scaled({{-1, 0}, {-0.72, -0.6}, {-0.3, -1.12}, {0, -1}, {0.3, -1.1}, {0.74, -0.63}, {1, 0}},
                     w, m.upper_px);
    c.lower = Scaled({{-1, 0}, {-0.65, 0.75}, {0, 1}, {0.62, 0.78}, {1, 0}}, w, m.lower_px);
    c.inner_upper = Scaled({{-1, 0}, {-0.55, -0.75}, {0, -1}, {0.55, -0.75}, {1, 0}}, wi, m.inner_upper_px);
    c.inner_lower = Scaled({{-1, 0}, {-0.55, 0.8}, {0, 1}, {0.55, 0.8}, {1, 0}}, wi, inner_lower);
  }
  return c;
}

// Local (u, v) → fixed-point coordinates on the supersampled canvas whose pixel (0, 0)
// starts at image point origin − (0.5, 0.5).
std::vector<cv::Point> ToCanvas(const Curve& curve, bool reverse, const DrawnMouth& m,
                                cv::Point2d origin) {
  const double c = std::cos(m.angle_rad), s = std::sin(m.angle_rad);
  std::vector<cv::Point> out;
  for (size_t k = 0; k < curve.size(); ++k) {
    const cv::Point2d& p = reverse ? curve[curve.size() - 1 - k] : curve[k];
    const double x = m.centre_x_px + p.x * c - p.y * s, y = m.centre_y_px + p.x * s + p.y * c;
    // image x covers canvas [(x − origin + 0.5)·S − 0.5 …]: canvas centre coordinates
    const double cx = (x - origin.x + 0.5) * kSuper - 0.5, cy = (y - origin.y + 0.5) * kSuper - 0.5;
    out.emplace_back(static_cast<int>(std::lround(cx * (1 << kShift))),
                     static_cast<int>(std::lround(cy * (1 << kShift))));
  }
  return out;
}

std::vector<cv::Point> Closed(const Curve& top, const Curve& bottom, const DrawnMouth& m,
                              cv::Point2d origin) {
  std::vector<cv::Point> polygon = ToCanvas(top, false, m, origin);
  const std::vector<cv::Point> back = ToCanvas(bottom, true, m, origin);
  polygon.insert(polygon.end(), back.begin(), back.end());
  return polygon;
}

}  // namespace

cv::Mat DrawMouthFrame(const DrawnMouth& m, const DrawOptions& options, cv::Size size, cv::RNG* rng) {
  cv::Mat frame(size, CV_32FC3);
  for (int y = 0; y < size.height; ++y) {
    cv::Vec3f* row = frame.ptr<cv::Vec3f>(y);
    for (int x = 0; x < size.width; ++x) {
      const double shade = 1.0 + 0.10 * (static_cast<double>(y) / size.height - 0.5) +
                           0.04 * std::sin(x * 0.05);
      row[x] = cv::Vec3f(options.skin * shade);
    }
  }
  const Contours c = Build(m, options.style);
  // The canvas covers the outer contours with 4 px to spare (the pixels beyond keep the
  // skin): its cost is the box's area times kSuper² (a square box around a 240 px mouth
  // took 0.4 s a frame).
  double left = m.centre_x_px, right = left, top_y = m.centre_y_px, bottom_y = top_y;
  const double c_tilt = std::cos(m.angle_rad), s_tilt = std::sin(m.angle_rad);
  for (const Curve* curve : {&c.upper, &c.lower}) {
    for (const cv::Point2d& p : *curve) {
      const double x = m.centre_x_px + p.x * c_tilt - p.y * s_tilt, y = m.centre_y_px + p.x * s_tilt + p.y * c_tilt;
      left = std::min(left, x);
      right = std::max(right, x);
      top_y = std::min(top_y, y);
      bottom_y = std::max(bottom_y, y);
    }
  }
  const cv::Rect box = cv::Rect(static_cast<int>(std::floor(left - 4.0)), static_cast<int>(std::floor(top_y - 4.0)),
                                static_cast<int>(std::ceil(right - left)) + 10,
                                static_cast<int>(std::ceil(bottom_y - top_y)) + 10) &
                       cv::Rect(0, 0, size.width, size.height);
  const cv::Point2d origin(box.x, box.y);
  const cv::Size canvas_size(box.width * kSuper, box.height * kSuper);
  cv::Mat lips = cv::Mat::zeros(canvas_size, CV_8U), interior = cv::Mat::zeros(canvas_size, CV_8U);
  cv::Mat teeth = cv::Mat::zeros(canvas_size, CV_8U), seam = cv::Mat::zeros(canvas_size, CV_8U);
  cv::fillPoly(lips, std::vector<std::vector<cv::Point>>{Closed(c.upper, c.lower, m, origin)}, 255, cv::LINE_8, kShift);
  if (m.opening_px > 0.0) {
    cv::fillPoly(interior, std::vector<std::vector<cv::Point>>{Closed(c.inner_upper, c.inner_lower, m, origin)}, 255,
                 cv::LINE_8, kShift);
    if (options.teeth_visible && options.style == DrawStyle::kSplines) {
      Curve lower_edge = c.inner_upper;
      for (cv::Point2d& p : lower_edge) p.y += std::min(0.4 * m.opening_px, 0.08 * m.width_px);
      cv::fillPoly(teeth, std::vector<std::vector<cv::Point>>{Closed(c.inner_upper, lower_edge, m, origin)}, 255,
                   cv::LINE_8, kShift);
      cv::bitwise_and(teeth, interior, teeth);
    }
  } else if (options.style == DrawStyle::kSplines) {
    // Closed lips meet along a faint darker seam (0.5 px, 30 % darker): still closed.
    Curve above = c.inner_upper, below = c.inner_upper;
    for (cv::Point2d& p : above) p.y -= 0.25;
    for (cv::Point2d& p : below) p.y += 0.25;
    cv::fillPoly(seam, std::vector<std::vector<cv::Point>>{Closed(above, below, m, origin)}, 255, cv::LINE_8, kShift);
  }
  cv::Mat canvas(canvas_size, CV_32FC3);
  cv::Mat region;
  cv::resize(frame(box), region, canvas_size, 0, 0, cv::INTER_NEAREST);
  const double top = -std::max(1.0, m.upper_px), bottom = std::max(1.0, m.lower_px);
  const double c_angle = std::cos(m.angle_rad), s_angle = std::sin(m.angle_rad);
  for (int y = 0; y < canvas_size.height; ++y) {
    const cv::Vec3f* from = region.ptr<cv::Vec3f>(y);
    cv::Vec3f* to = canvas.ptr<cv::Vec3f>(y);
    for (int x = 0; x < canvas_size.width; ++x) {
      cv::Vec3d colour = from[x];
      if (lips.at<uint8_t>(y, x) != 0) {
        const double ix = origin.x + (x + 0.5) / kSuper - 0.5 - m.centre_x_px;
        const double iy = origin.y + (y + 0.5) / kSuper - 0.5 - m.centre_y_px;
        const double v = -ix * s_angle + iy * c_angle;
        const double shade = v < 0 ? 0.94 + 0.08 * v / top : 0.96 + 0.06 * v / bottom;
        colour = (v < 0 && options.upper_lip ? *options.upper_lip : options.lip) * shade;
        if (seam.at<uint8_t>(y, x) != 0) colour *= 0.7;
      }
      if (interior.at<uint8_t>(y, x) != 0) colour = teeth.at<uint8_t>(y, x) != 0 ? options.teeth : options.interior;
      to[x] = cv::Vec3f(colour);
    }
  }
  cv::resize(canvas, region, box.size(), 0, 0, cv::INTER_AREA);
  region.copyTo(frame(box));
  if (options.blur_sigma_px > 0.0) cv::GaussianBlur(frame, frame, cv::Size(0, 0), options.blur_sigma_px);
  if (options.noise_sigma > 0.0) {
    cv::Mat noise(size, CV_32FC3);
    rng->fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
    frame += noise;
  }
  cv::Mat out;
  frame.convertTo(out, CV_8UC3);
  return out;
}

std::vector<DrawnMouth> MouthSequence(int frames, double mean_width_px, cv::Point2d centre, unsigned seed) {
  cv::RNG rng(seed);
  std::vector<DrawnMouth> sequence;
  const double scale = mean_width_px / 100.0;
  const double phase_w = rng.uniform(0.0, 2 * kPi), phase_x = rng.uniform(0.0, 2 * kPi);
  double amplitude = rng.uniform(0.15, 0.45) * mean_width_px;
  const int period = 26;
  for (int k = 0; k < frames; ++k) {
    if (k % period == 0) amplitude = rng.uniform(0.12, 0.45) * mean_width_px;
    DrawnMouth m;
    const double phase = 2 * kPi * ((k - 10) % period) / period;
    const double open = k < 10 ? 0.0 : std::max(0.0, amplitude * std::sin(phase) * 1.2 - 0.1 * amplitude);
    const double offset = 0.015 * mean_width_px * std::sin(2 * kPi * k / 57.0);
    m.width_px = mean_width_px * (1.0 + 0.07 * std::sin(2 * kPi * k / 41.0 + phase_w)) - 0.12 * open;
    m.opening_px = open;
    m.upper_px = 0.09 * mean_width_px + offset + 0.35 * open;
    m.lower_px = 0.12 * mean_width_px - offset + 0.65 * open;
    m.inner_upper_px = offset + 0.35 * open;
    m.inner_width_px = m.width_px * (0.74 + 0.12 * open / (0.45 * mean_width_px));
    m.centre_x_px = centre.x + 3.0 * scale * std::sin(2 * kPi * k / 53.0 + phase_x);
    m.centre_y_px = centre.y + 2.0 * scale * std::sin(2 * kPi * k / 37.0);
    m.angle_rad = 0.06 * std::sin(2 * kPi * k / 47.0);
    sequence.push_back(m);
  }
  return sequence;
}

cv::Rect MouthRoi(cv::Point2d centre, double width_px) {
  return {static_cast<int>(centre.x - 0.85 * width_px), static_cast<int>(centre.y - 0.6 * width_px),
          static_cast<int>(1.7 * width_px), static_cast<int>(1.2 * width_px)};
}

void WriteVideo(const std::string& path, const std::vector<cv::Mat>& frames, int crf) {
  media::VideoWriterOptions options;
  options.width = frames.front().cols;
  options.height = frames.front().rows;
  options.crf = crf;
  io::AtomicFile file(path);
  media::VideoWriter writer(file.stream(), options, nullptr, path);
  media::VideoFrame frame;
  frame.width = options.width;
  frame.height = options.height;
  frame.format = media::PixelFormat::kBgr24;
  for (const cv::Mat& image : frames) {
    frame.pixels.assign(image.data, image.data + image.total() * 3);
    writer.Write(frame);
  }
  writer.Finish();
  file.Commit();
}

ErrorStats CompareWithTruth(const std::vector<DrawnMouth>& truth, const std::vector<TrackedMouth>& tracked,
                            int skip_first) {
  ErrorStats stats;
  std::vector<double> opening_errors;
  int closed_ok = 0;
  const size_t n = std::min(truth.size(), tracked.size());
  for (size_t k = static_cast<size_t>(skip_first); k < n; ++k) {
    ++stats.frames;
    if (!tracked[k].ok) {
      ++stats.lost;
      continue;
    }
    const DrawnMouth& t = truth[k];
    const TrackedMouth& m = tracked[k];
    stats.mae_width += std::abs(m.width_px - t.width_px);
    stats.mean_signed_width += m.width_px - t.width_px;
    stats.mae_upper += std::abs(m.upper_px - t.upper_px);
    stats.mae_lower += std::abs(m.lower_px - t.lower_px);
    opening_errors.push_back(std::abs(m.opening_px - t.opening_px));
    stats.mean_signed_opening += m.opening_px - t.opening_px;
    if (t.opening_px == 0.0) {
      ++stats.closed_frames;
      if (m.opening_px <= 0.5) ++closed_ok;
    }
  }
  const double count = std::max<size_t>(1, opening_errors.size());
  for (double e : opening_errors) stats.mae_opening += e;
  stats.mae_opening /= count;
  stats.mae_width /= count;
  stats.mae_upper /= count;
  stats.mae_lower /= count;
  stats.mean_signed_width /= count;
  stats.mean_signed_opening /= count;
  if (!opening_errors.empty()) {
    std::sort(opening_errors.begin(), opening_errors.end());
    stats.p99_opening = opening_errors[static_cast<size_t>(0.99 * (opening_errors.size() - 1))];
  }
  stats.closed_ok_fraction = stats.closed_frames > 0 ? static_cast<double>(closed_ok) / stats.closed_frames : 1.0;
  return stats;
}

std::string ErrorStats::Describe() const {
  char text[400];
  std::snprintf(text, sizeof(text),
                "MAE width %.3f (bias %+.3f) opening %.3f (bias %+.3f) upper %.3f lower %.3f px; "
                "p99 opening %.3f px; closed ok %.1f %% of %d; lost %d of %d",
                mae_width, mean_signed_width, mae_opening, mean_signed_opening, mae_upper, mae_lower,
                p99_opening, 100.0 * closed_ok_fraction, closed_frames, lost, frames);
  return text;
}

}  // namespace dvm::testing
