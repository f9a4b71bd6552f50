#include "render/face_scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "render/mouth_painter.h"

namespace dvm::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

// SplitMix64: a tiny generator whose output is the same on every platform and standard
// library (std::uniform_real_distribution is not), so a seed means the same render
// everywhere.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next() >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

// A slow wobble in [-1, 1]: two sinusoids with seeded frequencies and phases.
struct Wobble {
  double f1_hz = 0.0, f2_hz = 0.0, phase1 = 0.0, phase2 = 0.0;
  static Wobble Make(SeededRandom* random) {
    return {random->Uniform(0.12, 0.35), random->Uniform(0.4, 0.9), random->Uniform(0.0, 2.0 * kPi),
            random->Uniform(0.0, 2.0 * kPi)};
  }
  double At(double time_ms) const {
    const double t = time_ms / 1000.0;
    return 0.65 * std::sin(2.0 * kPi * f1_hz * t + phase1) + 0.35 * std::sin(2.0 * kPi * f2_hz * t + phase2);
  }
};

// The standard normal quantile (P. J. Acklam's rational approximation, relative error
// below 1.2e-9), for the noise table.
double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  if (p < 0.02425) return tail(std::sqrt(-2.0 * std::log(p)));
  if (p > 1.0 - 0.02425) return -tail(std::sqrt(-2.0 * std::log(1.0 - p)));
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Sensor noise and illumination gain in one pass. Noise values come from a table of the
// normal distribution's quantiles at 2^12 equally likely levels (in 1/16 grey level),
// indexed by 12 random bits: Gaussian up to ±3.5 σ, fresh every frame, and far cheaper
// than drawing normal variates one by one (the table stays in the L1 cache).
class SensorModel {
 public:
  void Configure(double sigma, std::uint64_t seed) {
    random_ = SeededRandom(seed);
    table_.clear();
    if (sigma <= 0.0) return;
    table_.resize(kLevels);
    for (int k = 0; k < kLevels; ++k) {
      table_[k] = static_cast<std::int16_t>(std::lround(16.0 * sigma * NormalQuantile((k + 0.5) / kLevels)));
    }
  }

  // gain_bgr: per-channel gain; unit gain and no noise leave the frame alone.
  void Apply(const double gain_bgr[3], std::vector<std::uint8_t>* pixels) {
    const bool unit_gain = gain_bgr[0] == 1.0 && gain_bgr[1] == 1.0 && gain_bgr[2] == 1.0;
    if (table_.empty() && unit_gain) return;
    // Gain in 1/4096 per byte of a 15-byte block (5 pixels, 5 noise values a draw x 3).
    int gain[15];
    for (int k = 0; k < 15; ++k) gain[k] = static_cast<int>(std::lround(gain_bgr[k % 3] * 4096.0));
    std::uint8_t* p = pixels->data();
    const size_t n = pixels->size();
    size_t i = 0;
    if (table_.empty()) {
      for (; i + 15 <= n; i += 15) {
        for (int k = 0; k < 15; ++k) p[i + k] = Level((p[i + k] * gain[k] + 128) >> 8);
      }
    } else {
      const std::int16_t* table = table_.data();
      for (; i + 15 <= n; i += 15) {
        const std::uint64_t draws[3] = {random_.Next(), random_.Next(), random_.Next()};
        for (int k = 0; k < 15; ++k) {
          const int noise = table[(draws[k / 5] >> (12 * (k % 5))) & (kLevels - 1)];
          p[i + k] = Level(((p[i + k] * gain[k] + 128) >> 8) + noise);
        }
      }
    }
    for (; i < n; ++i) {  // the last few bytes
      const int noise = table_.empty() ? 0 : table_[random_.Next() & (kLevels - 1)];
      p[i] = Level(((p[i] * gain[i % 15] + 128) >> 8) + noise);
    }
  }

 private:
  static constexpr int kLevels = 1 << 12;
  static std::uint8_t Level(int sixteenths) {
    return static_cast<std::uint8_t>(std::clamp((sixteenths + 8) >> 4, 0, 255));
  }
  SeededRandom random_{0};
  std::vector<std::int16_t> table_;
};

double Smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// The defaults of SceneOptions::face_mouth_*, as fractions of the photo's size.
constexpr double kDefaultMouthX = 0.523;
constexpr double kDefaultMouthY = 0.511;
constexpr double kDefaultMouthWidth = 0.15;

cv::Mat ReadPhoto(const std::string& path) {
  media::FrameSourceOptions options;
  options.format = media::PixelFormat::kBgr24;
  std::unique_ptr<media::FrameSource> source = media::OpenFrameSource(path, options);
  media::VideoFrame frame;
  if (!source->Next(&frame)) throw std::runtime_error("face image '" + path + "' has no picture");
  cv::Mat wrapped(frame.height, frame.width, CV_8UC3, frame.pixels.data());
  return wrapped.clone();
}

}  // namespace

bool SceneOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (width_px < 16 || height_px < 16 || width_px > 8192 || height_px > 8192) {
    return fail("frame size must lie between 16 and 8192 px");
  }
  if (!(mouth_width_px >= 8.0 && mouth_width_px * 1.5 <= width_px &&
        mouth_width_px <= height_px)) {
    return fail("mouth width must be at least 8 px and fit the frame (1.5 times it across, "
                "once down)");
  }
  if (!face_path.empty() && face_mouth_width_px >= 0.0 && face_mouth_width_px < 4.0) {
    return fail("the face photo's mouth width must be at least 4 px");
  }
  if (!(motion_shift_mw >= 0.0 && motion_shift_mw <= 1.0)) return fail("motion shift must lie in [0, 1] MW0");
  if (!(motion_turn_deg >= 0.0 && motion_turn_deg <= 45.0)) return fail("motion turn must lie in [0, 45] degrees");
  if (!(motion_scale >= 0.0 && motion_scale < 0.5)) return fail("motion scale must lie in [0, 0.5)");
  if (!(light_drift >= 0.0 && light_drift < 0.9)) return fail("light drift must lie in [0, 0.9)");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 20.0)) return fail("blur sigma must lie in [0, 20] px");
  if (!(noise_sigma >= 0.0 && noise_sigma <= 100.0)) return fail("noise sigma must lie in [0, 100] grey levels");
  return true;
}

struct FaceScene::Impl {
  SceneOptions options;
  MouthStyle style;
  MouthColours colours;
  double tilt_rad = 0.0;
  cv::Point2d anchor;  // the mouth centre at rest, frame px
  Wobble shift_x, shift_y, turn, scale, light, tint;
  // The face at rest. Plain: frame-sized. Photo: the scaled photo, placed by `placement`
  // (frame = photo + placement).
  cv::Mat face;
  cv::Point2d placement{0.0, 0.0};
  cv::Mat still;  // the face as placed in the frame, when nothing moves
  SensorModel sensor;
  MouthPainter painter;

  void MakeLook(SeededRandom* random) {
    style.bow_rise = random->Uniform(0.16, 0.28);
    style.upper_skew = random->Uniform(-0.05, 0.05);
    style.lower_skew = random->Uniform(-0.04, 0.04);
    style.upper_lip_share = random->Uniform(0.38, 0.46);
    tilt_rad = random->Uniform(-1.2, 1.2) * kPi / 180.0;
    const double lip_light = random->Uniform(0.9, 1.1);
    colours.lip = {static_cast<float>(88.0 * lip_light + random->Uniform(-6.0, 6.0)),
                   static_cast<float>(82.0 * lip_light + random->Uniform(-6.0, 6.0)),
                   static_cast<float>(168.0 * lip_light + random->Uniform(-8.0, 8.0))};
  }

  // A plain face: background, a shaded skin ellipse, a nose shadow and nostrils above the
  // mouth, and a faint static skin texture. Made once; motion moves it as a whole.
  void MakePlainFace(SeededRandom* random) {
    const int w = options.width_px, h = options.height_px;
    const double mw = options.mouth_width_px;
    const double tone = random->Uniform(0.9, 1.1);
    const cv::Vec3d skin(128.0 * tone + random->Uniform(-6, 6), 152.0 * tone + random->Uniform(-6, 6),
                         200.0 * tone + random->Uniform(-6, 6));
    cv::Mat texture(h, w, CV_32F);
    cv::RNG texture_rng(random->Next());
    texture_rng.fill(texture, cv::RNG::NORMAL, 0.0, 1.0);
    cv::GaussianBlur(texture, texture, cv::Size(0, 0), std::max(0.6, mw / 120.0));
    const cv::Point2d face_centre(anchor.x, anchor.y - 0.8 * mw);
    const double face_rx = 1.7 * mw, face_ry = 2.3 * mw;
    face.create(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y) {
      cv::Vec3b* row = face.ptr<cv::Vec3b>(y);
      const float* grain = texture.ptr<float>(y);
      for (int x = 0; x < w; ++x) {
        const double fx = (x - face_centre.x) / face_rx, fy = (y - face_centre.y) / face_ry;
        const double r = std::sqrt(fx * fx + fy * fy);
        const double inside = 1.0 - Smoothstep(1.0 - 1.0 / face_rx, 1.0 + 1.0 / face_rx, r);
        double shade = 1.06 - 0.22 * r * r;
        // Shadow under the nose, and the nostrils.
        const double nx = (x - anchor.x) / mw, ny = (y - anchor.y) / mw;
        shade *= 1.0 - 0.08 * std::exp(-(nx * nx + (ny + 0.55) * (ny + 0.55)) / 0.06);
        for (double side : {-0.16, 0.16}) {
          const double ex = (nx - side) / 0.075, ey = (ny + 0.62) / 0.035;
          shade *= 1.0 - 0.5 * (1.0 - Smoothstep(0.7, 1.0, std::sqrt(ex * ex + ey * ey)));
        }
        shade *= 1.0 + 0.025 * grain[x];
        const double background = 0.8 + 0.2 * (1.0 - static_cast<double>(y) / h);
        for (int c = 0; c < 3; ++c) {
          const double back = (c == 0 ? 115.0 : c == 1 ? 105.0 : 95.0) * background;
          row[x][c] = cv::saturate_cast<uint8_t>(inside * skin[c] * shade + (1.0 - inside) * back);
        }
      }
    }
  }

  // A photo: scaled so its mouth is MW0 wide, its own mouth painted out with the skin
  // around it (normalised convolution: a blur of the surroundings that ignores the mouth),
  // feathered, with a little grain so the patch is not flat.
  void MakePhotoFace(SeededRandom* random) {
    cv::Mat photo = ReadPhoto(options.face_path);
    const double mx = options.face_mouth_x_px >= 0 ? options.face_mouth_x_px : kDefaultMouthX * photo.cols;
    const double my = options.face_mouth_y_px >= 0 ? options.face_mouth_y_px : kDefaultMouthY * photo.rows;
    const double pw = options.face_mouth_width_px >= 0 ? options.face_mouth_width_px
                                                       : kDefaultMouthWidth * photo.cols;
    const double k = options.mouth_width_px / pw;
    cv::Mat scaled;
    cv::resize(photo, scaled, cv::Size(), k, k, k < 1.0 ? cv::INTER_AREA : cv::INTER_CUBIC);
    const cv::Point2d mouth(mx * k, my * k);
    const double mw = options.mouth_width_px;

    const cv::Point mouth_centre(cvRound(mouth.x), cvRound(mouth.y + 0.05 * mw));
    const cv::Size mouth_axes(cvRound(0.72 * mw), cvRound(0.42 * mw));
    cv::Mat keep(scaled.size(), CV_32F, cv::Scalar(1.0));
    cv::ellipse(keep, mouth_centre, mouth_axes, 0.0, 0.0, 360.0, cv::Scalar(0.0), cv::FILLED,
                cv::LINE_AA);
    cv::Mat photo_f;
    scaled.convertTo(photo_f, CV_32FC3);
    cv::Mat keep3;
    cv::merge(std::vector<cv::Mat>{keep, keep, keep}, keep3);
    cv::Mat kept = photo_f.mul(keep3);
    const double fill_sigma = 0.3 * mw;
    cv::Mat fill, weight;
    cv::GaussianBlur(kept, fill, cv::Size(0, 0), fill_sigma);
    cv::GaussianBlur(keep3, weight, cv::Size(0, 0), fill_sigma);
    cv::divide(fill, cv::max(weight, 1e-3), fill);
    // The grain and the lips take after the skin around the mouth.
    cv::Mat detail;
    cv::GaussianBlur(photo_f, detail, cv::Size(0, 0), std::max(1.0, mw / 60.0));
    detail = photo_f - detail;
    cv::Mat ring(scaled.size(), CV_8U, cv::Scalar(0));
    cv::ellipse(ring, mouth_centre, cv::Size(cvRound(1.1 * mw), cvRound(0.75 * mw)), 0.0, 0.0, 360.0,
                cv::Scalar(255), cv::FILLED);
    cv::ellipse(ring, mouth_centre, mouth_axes, 0.0, 0.0, 360.0, cv::Scalar(0), cv::FILLED);
    cv::Scalar skin_mean, skin_spread, detail_mean, detail_spread;
    cv::meanStdDev(photo_f, skin_mean, skin_spread, ring);
    cv::meanStdDev(detail, detail_mean, detail_spread, ring);
    const double grain_sigma = std::clamp((detail_spread[0] + detail_spread[1] + detail_spread[2]) / 3.0, 1.0, 8.0);
    colours.lip = {static_cast<float>(0.62 * skin_mean[0]), static_cast<float>(0.55 * skin_mean[1]),
                   static_cast<float>(std::min(255.0, 0.9 * skin_mean[2]))};
    cv::Mat grain(scaled.size(), CV_32FC3);
    cv::RNG grain_rng(random->Next());
    grain_rng.fill(grain, cv::RNG::NORMAL, 0.0, grain_sigma);
    cv::GaussianBlur(grain, grain, cv::Size(0, 0), std::max(0.6, mw / 120.0));
    fill += grain;
    cv::Mat feather;
    cv::GaussianBlur(keep3, feather, cv::Size(0, 0), 0.06 * mw);
    cv::Mat patched = photo_f.mul(feather) + fill.mul(cv::Scalar(1.0, 1.0, 1.0) - feather);
    patched.convertTo(face, CV_8UC3);
    placement = anchor - mouth;
  }

  // The head's similarity at time t, about the mouth's rest position: frame point =
  // anchor + shift + scale · R(turn) · (rest point − anchor).
  struct Head {
    cv::Point2d shift;
    double turn_rad = 0.0;
    double scale = 1.0;
  };
  Head HeadAt(double time_ms) const {
    Head head;
    if (!options.motion) return head;
    const double mw = options.mouth_width_px;
    head.shift = {options.motion_shift_mw * mw * shift_x.At(time_ms),
                  options.motion_shift_mw * mw * shift_y.At(time_ms)};
    head.turn_rad = options.motion_turn_deg * kPi / 180.0 * turn.At(time_ms);
    head.scale = 1.0 + options.motion_scale * scale.At(time_ms);
    return head;
  }

  void DrawFace(const Head& head, cv::Mat* frame) {
    const cv::Size size(options.width_px, options.height_px);
    if (!options.motion) {
      if (still.empty()) {
        const cv::Matx23d shift(1, 0, placement.x, 0, 1, placement.y);
        cv::warpAffine(face, still, shift, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      }
      still.copyTo(*frame);
      return;
    }
    const double a = head.scale * std::cos(head.turn_rad), b = head.scale * std::sin(head.turn_rad);
    // face point q sits at rest at q + placement; then the head moves it.
    const cv::Point2d rest_anchor = anchor - placement;
    const cv::Point2d to = anchor + head.shift;
    const cv::Matx23d m(a, -b, to.x - a * rest_anchor.x + b * rest_anchor.y,
                        b, a, to.y - b * rest_anchor.x - a * rest_anchor.y);
    cv::warpAffine(face, *frame, m, size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  }

  // Blur, then illumination and noise. (The gain is applied after the blur: both are
  // linear, so the order only matters where values clip.)
  void Perturb(double time_ms, cv::Mat* image, media::VideoFrame* frame) {
    if (options.blur_sigma_px > 0.0) {
      cv::GaussianBlur(*image, *image, cv::Size(0, 0), options.blur_sigma_px);
    }
    double gain[3] = {1.0, 1.0, 1.0};
    if (options.light_drift > 0.0) {
      const double level = 1.0 + options.light_drift * light.At(time_ms);
      const double shift = 0.25 * options.light_drift * tint.At(time_ms);
      gain[0] = level * (1.0 + shift);
      gain[1] = level;
      gain[2] = level * (1.0 - shift);
    }
    sensor.Apply(gain, &frame->pixels);
  }
};

FaceScene::FaceScene(const SceneOptions& options) : impl_(std::make_unique<Impl>()) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("scene options: " + why);
  Impl& m = *impl_;
  m.options = options;
  SeededRandom look(options.speaker_seed);
  m.MakeLook(&look);
  SeededRandom random(options.seed);
  m.shift_x = Wobble::Make(&random);
  m.shift_y = Wobble::Make(&random);
  m.turn = Wobble::Make(&random);
  m.scale = Wobble::Make(&random);
  m.light = Wobble::Make(&random);
  m.tint = Wobble::Make(&random);
  m.sensor.Configure(options.noise_sigma, random.Next());
  m.anchor = {options.width_px / 2.0, 0.6 * options.height_px};
  if (options.face_path.empty()) {
    m.MakePlainFace(&look);
  } else {
    m.MakePhotoFace(&look);
  }
}

FaceScene::~FaceScene() = default;

const MouthStyle& FaceScene::style() const { return impl_->style; }

FrameTruth FaceScene::Render(double time_ms, const MouthParametersMw& mouth,
                             media::VideoFrame* frame) {
  Impl& m = *impl_;
  frame->width = m.options.width_px;
  frame->height = m.options.height_px;
  frame->format = media::PixelFormat::kBgr24;
  frame->pixels.resize(static_cast<size_t>(frame->width) * frame->height * 3);
  cv::Mat image(frame->height, frame->width, CV_8UC3, frame->pixels.data());

  const Impl::Head head = m.HeadAt(time_ms);
  m.DrawFace(head, &image);

  FrameTruth truth;
  truth.mw0_px = m.options.mouth_width_px * head.scale;
  const MouthShape request{mouth.width * truth.mw0_px, mouth.opening * truth.mw0_px,
                           mouth.upper * truth.mw0_px, mouth.lower * truth.mw0_px};
  const MouthPose pose{m.anchor.x + head.shift.x, m.anchor.y + head.shift.y,
                       head.turn_rad + m.tilt_rad};
  const MouthOutline outline = BuildMouthOutline(request, pose, m.style);
  m.painter.Paint(outline, m.style, m.colours, frame);
  m.Perturb(time_ms, &image, frame);

  const MouthMeasurement measured = MeasureMouth(outline);
  truth.shape_px = measured.shape;
  truth.pose = measured.pose;
  truth.clamped = outline.clamped;
  truth.shape_mw = {measured.shape.width_px / truth.mw0_px, measured.shape.opening_px / truth.mw0_px,
                    measured.shape.upper_px / truth.mw0_px, measured.shape.lower_px / truth.mw0_px};
  return truth;
}

}  // namespace dvm::render
