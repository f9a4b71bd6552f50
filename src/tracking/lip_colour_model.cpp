#include "tracking/lip_colour_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dvm::tracking {
namespace {

constexpr int kMinSamples = 12;
constexpr double kScoreClip = 2.0;
// Colours further from the lip than the skin is, on the lip/skin axis (teeth, a dark
// mouth): folded back, so they read as part of the mouth rather than as super-skin.
constexpr double kFold = -1.25;
// Share of a colour's brightness left out of the lip/skin discriminant (see Update()).
constexpr double kBrightnessRemoved = 0.0;
// Interior luminance needs this many grey levels of contrast to the lip to count.
constexpr double kMinLumaContrast = 12.0;
// Pixels darker than this share of the way from the dark level up to the lip's start to
// count as lip, whatever the discriminant says (see the header).
constexpr double kDarkLipShare = 0.3;
// Pixels darker than the first share of the skin's luma are interior, whatever the lips
// taught, from −1 at the second share (see the header).
constexpr double kShadowFullShare = 0.3, kShadowNoneShare = 0.5;

void MeanAndCovariance(const cv::Mat& rows, cv::Vec3d* mean, cv::Matx33d* covariance) {
  *mean = cv::Vec3d(0, 0, 0);
  for (int r = 0; r < rows.rows; ++r) {
    const double* p = rows.ptr<double>(r);
    for (int k = 0; k < 3; ++k) (*mean)[k] += p[k];
  }
  *mean *= 1.0 / rows.rows;
  *covariance = cv::Matx33d::zeros();
  for (int r = 0; r < rows.rows; ++r) {
    const double* p = rows.ptr<double>(r);
    const cv::Vec3d d(p[0] - (*mean)[0], p[1] - (*mean)[1], p[2] - (*mean)[2]);
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) (*covariance)(a, b) += d[a] * d[b];
    }
  }
  *covariance *= 1.0 / std::max(1, rows.rows - 1);
}

double Percentile(std::vector<double> values, double fraction) {
  const size_t k = static_cast<size_t>(fraction * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace

double Luma(const cv::Vec3d& bgr) { return 0.114 * bgr[0] + 0.587 * bgr[1] + 0.299 * bgr[2]; }

void DropGapPixels(std::vector<cv::Vec3d>* lip) {
  if (lip->size() <= 8) return;
  std::vector<double> luma;
  luma.reserve(lip->size());
  for (const cv::Vec3d& colour : *lip) luma.push_back(Luma(colour));
  std::nth_element(luma.begin(), luma.begin() + static_cast<long>(luma.size() / 2), luma.end());
  const double floor = 0.65 * luma[luma.size() / 2];
  const auto dark = [floor](const cv::Vec3d& colour) { return Luma(colour) < floor; };
  lip->erase(std::remove_if(lip->begin(), lip->end(), dark), lip->end());
}

bool LipColourModel::Learn(const ColourSamples& samples, double rate) {
  if (samples.lip.rows < kMinSamples || samples.skin.rows < kMinSamples) return false;
  rate = std::clamp(rate, 0.0, 1.0);
  if (!ready_) rate = 1.0;
  cv::Vec3d lip_mean, skin_mean;
  cv::Matx33d lip_cov, skin_cov;
  MeanAndCovariance(samples.lip, &lip_mean, &lip_cov);
  MeanAndCovariance(samples.skin, &skin_mean, &skin_cov);
  lip_mean_ = (1.0 - rate) * lip_mean_ + rate * lip_mean;
  skin_mean_ = (1.0 - rate) * skin_mean_ + rate * skin_mean;
  lip_cov_ = (1.0 - rate) * lip_cov_ + rate * lip_cov;
  skin_cov_ = (1.0 - rate) * skin_cov_ + rate * skin_cov;
  lip_luma_ = Luma(lip_mean_);
  skin_luma_ = Luma(skin_mean_);
  lip_redness_ = lip_mean_[2] - lip_mean_[1];
  {
    const int upper = std::clamp(samples.upper_lip_rows, 0, samples.lip.rows);
    const bool split = upper >= kMinSamples / 2 && samples.lip.rows - upper >= kMinSamples / 2;
    for (int side = 0; side < 2; ++side) {
      const int from = split && side == 1 ? upper : 0;
      const int to = split && side == 0 ? upper : samples.lip.rows;
      double luma = 0.0, redness = 0.0;
      for (int r = from; r < to; ++r) {
        const double* p = samples.lip.ptr<double>(r);
        luma += Luma(cv::Vec3d(p[0], p[1], p[2]));
        redness += p[2] - p[1];
      }
      luma /= (to - from);
      redness /= (to - from);
      side_luma_[side] = (1.0 - rate) * side_luma_[side] + rate * luma;
      side_redness_[side] = (1.0 - rate) * side_redness_[side] + rate * redness;
    }
  }

  if (samples.interior.rows >= kMinSamples) {
    std::vector<double> luma(static_cast<size_t>(samples.interior.rows));
    for (int r = 0; r < samples.interior.rows; ++r) {
      const double* p = samples.interior.ptr<double>(r);
      luma[static_cast<size_t>(r)] = Luma(cv::Vec3d(p[0], p[1], p[2]));
    }
    std::vector<double> redness(luma.size());
    for (int r = 0; r < samples.interior.rows; ++r) {
      const double* p = samples.interior.ptr<double>(r);
      redness[static_cast<size_t>(r)] = p[2] - p[1];
    }
    const double grey = Percentile(redness, 0.5);
    if (grey < lip_redness_ - kMinLumaContrast) {
      interior_redness_ = (1.0 - rate) * interior_redness_ + rate * grey;
    }
    const double dark = Percentile(luma, 0.2);
    const double bright = Percentile(luma, 0.97);
    const double interior_rate = interior_seen_ ? rate : 1.0;
    if (dark < lip_luma_ - std::max(kMinLumaContrast, 0.25 * lip_luma_)) {
      dark_luma_ = (1.0 - interior_rate) * dark_luma_ + interior_rate * dark;
      interior_seen_ = true;
    }
    if (bright > lip_luma_ + std::max(2.0 * kMinLumaContrast, 0.3 * (255.0 - lip_luma_))) {
      teeth_luma_ = std::max(teeth_luma_ * (1.0 - rate) + rate * bright,
                             lip_luma_ + 2.0 * kMinLumaContrast);
    }
  }
  if (!interior_seen_) {
    dark_luma_ = 0.45 * lip_luma_;
    interior_redness_ = 0.0;  // neutral grey: "less red" means towards it
  }
  interior_redness_ = std::min({interior_redness_, lip_redness_ - kMinLumaContrast,
                                side_redness_[0] - kMinLumaContrast, side_redness_[1] - kMinLumaContrast});
  dark_luma_ = std::min({dark_luma_, lip_luma_ - kMinLumaContrast, side_luma_[0] - kMinLumaContrast,
                         side_luma_[1] - kMinLumaContrast});
  const double brightest_lip = std::max({lip_luma_, side_luma_[0], side_luma_[1]});
  teeth_luma_ = std::max(teeth_luma_, brightest_lip + 2.0 * kMinLumaContrast);
  if (teeth_luma_ < lip_luma_ + 2.0 * kMinLumaContrast) {
    teeth_luma_ = std::max(skin_luma_, lip_luma_) + 0.5 * (255.0 - std::max(skin_luma_, lip_luma_));
    teeth_luma_ = std::max(teeth_luma_, lip_luma_ + 2.0 * kMinLumaContrast);
  }
  ready_ = true;
  Update();
  return true;
}

void LipColourModel::Update() {
  // The discriminant may be found on colours with a share of their brightness taken out
  // (c − kBrightnessRemoved·Y(c)·(1,1,1)), still a linear map, so the score stays affine in
  // colour. Lips differ from skin above all in hue, and brightness lets the shadow under a
  // lower lip pass for lip (on GRID's lbax4n the lower edge reads ~3 px into it). But taking
  // it out costs more than it gains: over the 11 GRID clips the opening's correlation with
  // 68-point landmarks fell from 0.850 to 0.839 at 0.75 and to 0.704 at 1, where the
  // faces clips also lost 142 frames. So brightness stays in.
  const cv::Matx33d keep_hue = cv::Matx33d::eye() - kBrightnessRemoved * cv::Matx33d(0.114, 0.587, 0.299,
                                                                        0.114, 0.587, 0.299,
                                                                        0.114, 0.587, 0.299);
  const cv::Matx33d pooled =
      keep_hue * (lip_cov_ + skin_cov_) * keep_hue.t() + cv::Matx33d::eye() * 4.0;
  const cv::Vec3d difference = keep_hue * (lip_mean_ - skin_mean_);
  cv::Vec3d axis = keep_hue.t() * pooled.solve(difference, cv::DECOMP_CHOLESKY);
  const double span = axis.dot(lip_mean_ - skin_mean_);
  if (!(span > 1e-9)) {
    axis = lip_mean_ - skin_mean_;
  }
  const double lip_projection = axis.dot(lip_mean_);
  const double skin_projection = axis.dot(skin_mean_);
  const double half = 0.5 * (lip_projection - skin_projection);
  axis_ = axis * (1.0 / half);
  offset_ = -0.5 * (lip_projection + skin_projection) / half;
  const double spread = std::sqrt(std::max(1e-12, axis.dot((lip_cov_ + skin_cov_) * axis) * 0.5));
  separation_ = 2.0 * half / spread;
  const double shadow_span = (kShadowNoneShare - kShadowFullShare) * std::max(1.0, skin_luma_);
  shadow_gain_ = -2.0 / shadow_span;
  shadow_offset_ = 1.0 + 2.0 * kShadowFullShare * std::max(1.0, skin_luma_) / shadow_span;
  const double from = dark_luma_ + kDarkLipShare * (lip_luma_ - dark_luma_);
  const double ramp = std::max(1.0, from - dark_luma_);
  dark_gain_ = -2.0 / ramp;
  dark_offset_ = -1.0 + 2.0 * from / ramp;
}

double LipColourModel::LipScore(const cv::Vec3d& bgr) const {
  const double s = axis_.dot(bgr) + offset_;
  const double folded = std::clamp(s >= kFold ? s : 2.0 * kFold - s, -kScoreClip, kScoreClip);
  return interior_seen_ ? std::max(folded, std::min(1.0, dark_gain_ * Luma(bgr) + dark_offset_)) : folded;
}

double LipColourModel::InteriorScore(const cv::Vec3d& bgr, Side side) const {
  const int k = side == Side::kUpper ? 0 : 1;
  const double y = Luma(bgr);
  const double dark = 1.0 - 2.0 * (y - dark_luma_) / (side_luma_[k] - dark_luma_);
  const double bright = -1.0 + 2.0 * (y - side_luma_[k]) / (teeth_luma_ - side_luma_[k]);
  const double grey = 1.0 - 2.0 * (bgr[2] - bgr[1] - interior_redness_) / (side_redness_[k] - interior_redness_);
  const double lip = axis_.dot(bgr) + offset_;
  const double shadow = shadow_gain_ * y + shadow_offset_;
  return std::clamp(std::max({dark, shadow, std::min(std::max(bright, grey), 1.0 - lip)}), -kScoreClip,
                    kScoreClip);
}

void LipColourModel::Score(const cv::Mat& bgr, cv::Mat* lip_score, cv::Mat* interior_upper,
                           cv::Mat* interior_lower) const {
  CV_Assert(bgr.type() == CV_8UC3);
  lip_score->create(bgr.size(), CV_32F);
  interior_upper->create(bgr.size(), CV_32F);
  interior_lower->create(bgr.size(), CV_32F);
  const float a0 = static_cast<float>(axis_[0]), a1 = static_cast<float>(axis_[1]),
              a2 = static_cast<float>(axis_[2]), b = static_cast<float>(offset_);
  // Each branch is affine: gain · value + offset, −1 at the lip's level, +1 at the other's.
  struct Branch {
    float gain, offset;
  };
  auto branch = [](double at_lip, double at_other) {
    const double gain = 2.0 / (at_other - at_lip);
    return Branch{static_cast<float>(gain), static_cast<float>(-1.0 - gain * at_lip)};
  };
  const Branch dark[2] = {branch(side_luma_[0], dark_luma_), branch(side_luma_[1], dark_luma_)};
  const Branch bright[2] = {branch(side_luma_[0], teeth_luma_), branch(side_luma_[1], teeth_luma_)};
  const Branch grey[2] = {branch(side_redness_[0], interior_redness_),
                          branch(side_redness_[1], interior_redness_)};
  const float clip = static_cast<float>(kScoreClip);
  const float fold = static_cast<float>(kFold);
  const float dark_gain = static_cast<float>(dark_gain_), dark_offset = static_cast<float>(dark_offset_);
  const float shadow_gain = static_cast<float>(shadow_gain_), shadow_offset = static_cast<float>(shadow_offset_);
  const bool dark_floor = interior_seen_;
  for (int r = 0; r < bgr.rows; ++r) {
    const uint8_t* p = bgr.ptr<uint8_t>(r);
    float* s = lip_score->ptr<float>(r);
    float* t[2] = {interior_upper->ptr<float>(r), interior_lower->ptr<float>(r)};
    for (int c = 0; c < bgr.cols; ++c, p += 3) {
      const float blue = p[0], green = p[1], red = p[2];
      const float lip = a0 * blue + a1 * green + a2 * red + b;
      const float y = 0.114f * blue + 0.587f * green + 0.299f * red;
      s[c] = std::clamp(lip >= fold ? lip : 2.0f * fold - lip, -clip, clip);
      if (dark_floor) s[c] = std::max(s[c], std::min(1.0f, dark_gain * y + dark_offset));
      for (int k = 0; k < 2; ++k) {
        // Lip-coloured pixels are never teeth, however bright or pale: the bright and
        // grey scores are capped at 1 − s, which keeps the lip/interior crossing. The
        // dark cavity may be as red as the lips.
        const float pale = std::min(std::max(bright[k].gain * y + bright[k].offset,
                                             grey[k].gain * (red - green) + grey[k].offset),
                                    1.0f - lip);
        t[k][c] = std::clamp(std::max({dark[k].gain * y + dark[k].offset, shadow_gain * y + shadow_offset, pale}),
                             -clip, clip);
      }
    }
  }
}

}  // namespace dvm::tracking
