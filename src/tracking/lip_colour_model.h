#pragma once
// The colour model the lip template's energy reads: learned from the video itself and
// adapted slowly.
//
// Lip vs skin: Fisher's linear discriminant in BGR between lip and skin samples, scaled so
// the lip mean scores +1 and the skin mean −1. Being affine in colour, a pixel that is
// half lip and half skin (anti-aliasing, blur, chroma subsampling) scores 0, so the
// template's boundaries land on the sub-pixel edge instead of being pulled to one side.
// Beyond the skin (scores below −1.25: teeth, a dark interior) the score folds back up,
// so such pixels count as mouth, not as more skin than skin. And once an open mouth has
// shown the interior's dark level, pixels far darker than the lips count as lip too,
// rising to +1 at that level from 0.3 of the way up to the lip's: being affine, the
// discriminant scores black by its offset alone, which may be anywhere (a cavity's
// (23, 17, 61) scored −0.45 to −1.1 on the photo render's 40 px "a", so its outer contour
// stopped at the teeth and 15 px open read as 3–4). Before, the dark level is a guess, and
// so would this be: a start on a wide-open mouth then took the cavity for lips.
// Interior vs lip: the largest of three affine scores, each −1 at the lip and +1 at an
// interior level: darker than the lip (the mouth cavity), brighter (teeth), and less red
// (R − G; where teeth meet the dark the mixture has the lip's brightness but not its
// colour); the last two capped at 1 − s so that nothing lip-coloured counts as teeth.
// And whatever the lips taught, a pixel darker than half the skin's luma counts as
// interior, fully from 0.3 of it: lips are lit as the skin around them is, and no lip of
// GRID's eleven speakers or the faces clips is darker than 0.54 of its skin, while a
// parted mouth's gap is (0.38 on pcavs_741400104). Where the start took the gap for lip
// (pale lips, which a tracker that learns from its own fits then keeps as they are: that
// model's gap is not darker than its "lip"), the gap still opens the inner contour.
//
//   LipColourModel colours;
//   colours.Learn(samples, 1.0);               // first frame: replace
//   colours.Learn(samples, 0.03);              // later frames: adapt slowly
//   colours.Score(bgr_patch, &lip, &upper, &lower);  // CV_32F maps
//
// Upper and lower lips are often not equally bright or red (a dark upper lip over a pink
// lower one), so the interior score is made twice, against each lip's own levels: the
// template reads the upper one above the gap and the lower one below it.

#include <vector>

#include <opencv2/core.hpp>

namespace dvm::tracking {

// Colour samples of one frame, by class (BGR, one row a pixel, CV_64F, 3 columns).
struct ColourSamples {
  cv::Mat lip;            // upper-lip rows first
  int upper_lip_rows = 0;  // how many of `lip`'s rows are the upper lip
  cv::Mat skin;
  cv::Mat interior;  // may be empty (closed mouth)
};

class LipColourModel {
 public:
  bool ready() const { return ready_; }

  // Blends this frame's statistics in with weight `rate` (1 replaces, 0 ignores). Needs
  // at least a few lip and skin samples; returns false (model unchanged) otherwise.
  bool Learn(const ColourSamples& samples, double rate);

  // Per-pixel scores of a CV_8UC3 BGR patch into CV_32F maps of the same size: lip vs
  // skin, and interior vs the upper and vs the lower lip.
  void Score(const cv::Mat& bgr, cv::Mat* lip_score, cv::Mat* interior_upper,
             cv::Mat* interior_lower) const;

  enum class Side { kUpper, kLower };
  double LipScore(const cv::Vec3d& bgr) const;
  double InteriorScore(const cv::Vec3d& bgr, Side side) const;

  // Contrast between the classes along the discriminant, in pooled standard deviations.
  double separation() const { return separation_; }
  double lip_luma() const { return lip_luma_; }
  double dark_luma() const { return dark_luma_; }
  double teeth_luma() const { return teeth_luma_; }
  double skin_luma() const { return skin_luma_; }

 private:
  void Update();

  bool ready_ = false;
  cv::Vec3d lip_mean_, skin_mean_;
  cv::Matx33d lip_cov_, skin_cov_;
  double lip_luma_ = 0.0, skin_luma_ = 0.0;
  double dark_luma_ = 0.0, teeth_luma_ = 0.0;
  double lip_redness_ = 0.0, interior_redness_ = 0.0;  // R − G
  double side_luma_[2] = {0.0, 0.0}, side_redness_[2] = {0.0, 0.0};  // upper, lower lip
  bool interior_seen_ = false;
  // s(c) = axis_·c + offset_
  cv::Vec3d axis_;
  double offset_ = 0.0;
  // The dark floor of s: min(1, dark_gain_·Y + dark_offset_).
  double dark_gain_ = 0.0, dark_offset_ = 0.0;
  double separation_ = 0.0;
  // The skin-relative floor of the interior scores: shadow_gain_·Y + shadow_offset_.
  double shadow_gain_ = 0.0, shadow_offset_ = -2.0;
};

double Luma(const cv::Vec3d& bgr);

// Takes out of one lip's colour samples the pixels much darker than their median (below
// 0.65 of its luma): a gap between the lips that the sampled region took in, not lip.
void DropGapPixels(std::vector<cv::Vec3d>* lip);

}  // namespace dvm::tracking
