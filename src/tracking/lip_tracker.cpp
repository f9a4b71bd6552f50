#include "tracking/lip_tracker.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace dvm::tracking {
namespace {

// Fits from the blob's rough box: colours from the blob, then from each fit.
constexpr int kStartRounds = 3;
// A start below this confidence may have taken one lip for the mouth: the blob grown
// through less red lip pixels (MouthFinder::FindMouth's `grow`) is tried too, and the
// more confident start kept.
constexpr double kSureStartConfidence = 0.5;
// A start's closed lips are between kThinnestStartLips and kThickestStartLips of its width
// thick, and its lower lip at least kThinnestStartLowerLip (see lip_tracker.h). The
// landmark net's lips on GRID's 11 speakers and the two faces clips are 0.25–0.47 of the
// width (1st to 99th percentile of every frame), this tracker's fits on GRID 0.16–0.72. A
// start beyond has fitted something else: on GRID's lwbsza, cut 6 px smaller at two of
// compare.py's eight offsets, the blob grown for a shadowed upper lip (see
// kSureStartConfidence) fitted a template 1.26 times as tall as wide, more confident (0.63)
// than the lips' own start (0.50), and the whole clip was tracked so (0.9–1.4 of the width
// thick), its opening's r against the landmarks 0.47 and 0.24 (0.78–0.81 on the other
// crops, and 0.80 and 0.78 on these two now). Such a start is taken only when no candidate
// is both plausible and confident enough: on the faces clips every candidate may fit the
// dark gap between pale lips as the lips (0.03–0.10 of the width), and a start there still
// tracks the gap's opening. The lower lip: the landmark net's (points 57 to 66) is
// 0.15–0.31 of the width on every GRID and faces frame, and every GRID start's 0.20 or
// more, but pcavs_00015's wide-open first frame fitted the upper lip and the dark mouth
// with no lower lip at all (0.06, the closed lips 0.27 all the same). A threshold of 0.15
// passed over starts with thin but real lower lips there too: over compare.py's crops the
// faces' opening r was 0.45, against 0.51 at 0.08.
}  // namespace

double LowerLipShare(const LipTemplate& lips) {
  return (lips.outer_lower_px - lips.inner_lower_px) / (2.0 * lips.half_width_px);
}

double ClosedLipsShare(const LipTemplate& lips) {
  return (lips.outer_upper_px + lips.outer_lower_px - lips.opening_px()) / (2.0 * lips.half_width_px);
}

bool PlausibleStart(const LipTemplate& lips) {
  const double share = ClosedLipsShare(lips);
  return share >= kThinnestStartLips && share <= kThickestStartLips &&
         LowerLipShare(lips) >= kThinnestStartLowerLip;
}

namespace {

// Where every start fitted the dark gap between pale lips as the lips, a start is tried
// from lips drawn around that gap: the gap as the open mouth, an upper lip
// kGapUpperLipShare and a lower lip kGapLowerLipShare of the width thick outside it,
// thinner than the landmark net's median lips (0.12 and 0.19 of the width on GRID and
// the faces clips), so that the fit grows them out to their edges rather than shrinking
// them from the skin, whose colours a thicker start teaches as the lips' (upper 0.14,
// lower 0.18: on pcavs_741400104's first frame that start grew to 5000 px wide). Only a
// gap no taller than kMostGapHeightShare of its width: one taller is an open mouth whose
// lips the fit missed (pcavs_00015's, 0.42 of the width), and lips drawn around it make
// a mouth taller than any.
constexpr double kGapUpperLipShare = 0.06;
constexpr double kGapLowerLipShare = 0.16;
constexpr double kMostGapHeightShare = 0.3;

bool GapTakenForLips(const LipTemplate& lips) {
  const double height = lips.outer_upper_px + lips.outer_lower_px;
  return ClosedLipsShare(lips) < kThinnestStartLips && height < kMostGapHeightShare * 2.0 * lips.half_width_px;
}

MouthStart LipsAroundGap(const cv::Mat& bgr, const LipTemplate& gap) {
  MouthStart start;
  const double width = 2.0 * gap.half_width_px;
  start.lips = gap;
  start.lips.angle_rad = 0.0;
  start.lips.inner_upper_px = gap.outer_upper_px;
  start.lips.inner_lower_px = gap.outer_lower_px;
  start.lips.inner_half_width_px = 0.9 * gap.half_width_px;
  start.lips.outer_upper_px = gap.outer_upper_px + kGapUpperLipShare * width;
  start.lips.outer_lower_px = gap.outer_lower_px + kGapLowerLipShare * width;
  start.samples = TemplateFitter::SampleColours(bgr, start.lips);
  return start;
}

// A start's corner line lies within this of the image's horizontal. The frontal-face
// cascade finds faces within about 15° of upright, and a mouth that turns further turns
// while it is tracked, not at a start. A start turned past it has fitted something else:
// on pcavs_00015's frame 24 the blob's fit put one corner on the upper lip's middle and
// the other on the chin, 55° from the lips (confidence 0.60). Where a track was lost just
// before it (in a trial with the tips' reach measured frame by frame), the 127 frames
// tracked from that start were all reported turned by about a radian, as `ok`.
constexpr double kMostTurnedStartRad = 0.6;
// Mouths up to the first width have their tips' reach averaged over the frames
// (TrackerOptions::tip_reach_adaptation); from there to the second the share of each
// frame's own rises to 1. What blur hides of a tip is the same number of px at any size,
// what the lips' shape does to it grows with the mouth: at 240 and 300 px the averaged
// reach lagged 3–8 px behind a spread "i" after a rounded "u" (300 px renders: width MAE
// 1.8 px averaged, 0.97 frame by frame), while at 40–100 px frame by frame read 0.1–0.15 px
// worse.
constexpr double kReachAveragedWidthPx = 130.0;
constexpr double kReachPerFrameWidthPx = 200.0;

double ReachAdaptation(double adaptation, double half_width_px) {
  const double share = std::clamp((2.0 * half_width_px - kReachAveragedWidthPx) /
                                      (kReachPerFrameWidthPx - kReachAveragedWidthPx), 0.0, 1.0);
  return adaptation + (1.0 - adaptation) * share;
}

// The share of a frame's measure blended into a mean adapted at `adaptation` once `frames`
// frames are in it: a running mean over the first frames, then an exponential one.
double BlendRate(double adaptation, int frames) { return std::max(adaptation, 1.0 / (frames + 1)); }

}  // namespace

bool TrackerOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* reason) {
    if (why != nullptr) *why = reason;
    return false;
  };
  if (roi && (roi->width < 8 || roi->height < 6)) return fail("roi must be at least 8×6 px");
  if (!(colour_adaptation >= 0.0 && colour_adaptation <= 1.0)) {
    return fail("colour_adaptation must be in [0, 1]");
  }
  if (!(tip_reach_adaptation >= 0.0 && tip_reach_adaptation <= 1.0)) {
    return fail("tip_reach_adaptation must be in [0, 1]");
  }
  if (!(lower_edge_adaptation >= 0.0 && lower_edge_adaptation <= 1.0)) {
    return fail("lower_edge_adaptation must be in [0, 1]");
  }
  if (!(lost_confidence >= 0.0 && lost_confidence < 1.0)) return fail("lost_confidence must be in [0, 1)");
  if (!(start_confidence >= 0.0 && start_confidence < 1.0)) return fail("start_confidence must be in [0, 1)");
  if (lost_after_frames < 1) return fail("lost_after_frames must be >= 1");
  if (search_interval_frames < 1) return fail("search_interval_frames must be >= 1");
  if (implausible_start_searches < 0) return fail("implausible_start_searches must be >= 0");
  return fit.IsValid(why);
}

LipTracker::LipTracker(TrackerOptions options)
    : options_(std::move(options)),
      finder_(MouthFinder::ForThisThread(options_.cascade_path)),
      fitter_(options_.fit) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("tracker options: " + why);
}

bool LipTracker::Start(const cv::Mat& bgr, bool* plausible) {
  std::vector<MouthStart> candidates;
  std::optional<cv::Rect> face;
  cv::Rect region;
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  if (options_.roi) {
    region = (*options_.roi + options_.start_offset_px) & frame;
    if (region.width < 8 || region.height < 6) region = *options_.roi;
  } else {
    cv::Mat gray;
    cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
    face = finder_.FindFace(gray);
    if (!face) return false;
    if (const cv::Rect moved = (*face + options_.start_offset_px) & frame; !moved.empty()) face = moved;
    region = MouthFinder::MouthRegion(*face, bgr.size());
  }
  if (std::optional<MouthStart> blob = MouthFinder::FindMouth(bgr, region)) {
    candidates.push_back(std::move(*blob));
  }
  if (face) candidates.push_back(MouthFinder::GuessFromFace(bgr, *face));
  // Each candidate in turn (the lip-coloured blob first, the face's proportions as the
  // fallback): colours from its first guess, then fits that relearn colours from
  // themselves; the first that is confident enough and plausibly shaped (PlausibleStart)
  // is taken. (Not the most confident: a dark gap between the lips contrasts with skin
  // more than a pale lower lip does.) Failing that, lips drawn around a gap taken for the
  // lips (LipsAroundGap), and failing that too, the most confident.
  FitResult best;
  LipColourModel best_colours;
  bool best_sure = false;  // confident enough and plausible
  auto try_start = [&](const MouthStart& start) {
    LipColourModel colours;
    if (!colours.Learn(start.samples, 1.0)) return;
    LipTemplate lips = start.lips;
    FitResult fit;
    for (int round = 0; round < kStartRounds; ++round) {
      fit = fitter_.Fit(bgr, colours, lips, nullptr);
      lips = fit.next;
      colours.Learn(TemplateFitter::SampleColours(bgr, lips), 1.0);
    }
    fit = fitter_.Fit(bgr, colours, lips, nullptr);
    if (std::abs(fit.lips.angle_rad) > kMostTurnedStartRad) return;
    const bool sure = fit.confidence >= options_.start_confidence && PlausibleStart(fit.lips);
    if (sure > best_sure || (sure == best_sure && fit.confidence > best.confidence)) {
      best = fit;
      best_colours = colours;
      best_sure = sure;
    }
  };
  for (const MouthStart& start : candidates) {
    try_start(start);
    if (best_sure) break;
  }
  if (best.confidence < kSureStartConfidence || !best_sure) {
    if (std::optional<MouthStart> grown = MouthFinder::FindMouth(bgr, region, /*grow=*/true)) try_start(*grown);
  }
  if (!best_sure && best.confidence > 0.0 && GapTakenForLips(best.lips)) try_start(LipsAroundGap(bgr, best.lips));
  if (best.confidence < options_.start_confidence) return false;
  *plausible = best_sure;
  colours_ = best_colours;
  last_ = best.next;
  reference_half_width_px_ = best.lips.half_width_px;
  hints_ = {};
  hints_.rest_half_width_px = best.next.half_width_px;
  hints_.tip_reach_px = best.tip_reach_px;
  reach_frames_ = best.tip_reach_px ? 1 : 0;
  hints_.lower_edge_px = best.lower_edge_px;
  lower_edge_frames_ = best.lower_edge_px ? 1 : 0;
  last_observation_ = {true, best.lips, best.measures, best.confidence};
  return true;
}

MouthObservation LipTracker::Track(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (!tracking_) {
    if (searched_ && ++frames_since_search_ < options_.search_interval_frames) {
      MouthObservation lost = last_observation_;
      lost.ok = false;
      return lost;
    }
    searched_ = true;
    frames_since_search_ = 0;
    bool plausible = true;
    tracking_ = Start(bgr, &plausible);
    // A start shaped as no mouth is passed over for the first few searches: the frames stay
    // lost (TrackVideo tracks them backwards once a start is taken), and a later frame may
    // show the lips better. On pcavs_00015 the first frame's start, wide open, had no lower
    // lip; frame 10's has one, and the opening's r against the landmark net over
    // compare.py's eight crops went 0.39 → 0.60.
    if (tracking_ && !plausible && implausible_searches_ < options_.implausible_start_searches) {
      ++implausible_searches_;
      tracking_ = false;
    }
    if (tracking_) {
      implausible_searches_ = 0;
      implausible_track_ = !plausible;
    }
    poor_fits_ = 0;
    MouthObservation seen = last_observation_;
    seen.searched = true;
    seen.implausible_start = tracking_ && !plausible;
    if (!tracking_) {
      seen.ok = false;
      seen.confidence = 0.0;
    }
    return seen;
  }
  // Tracking from a start shaped as no mouth, the mouth is still searched for every
  // search_interval_frames, and the first start shaped as one takes over (on a copy, so that
  // a search that finds none leaves the track as it was).
  bool searched = false;
  if (implausible_track_ && ++frames_since_search_ >= options_.search_interval_frames) {
    frames_since_search_ = 0;
    searched = true;
    LipTracker probe = *this;
    bool plausible = false;
    if (probe.Start(bgr, &plausible) && plausible) {
      *this = std::move(probe);
      implausible_track_ = false;
      poor_fits_ = 0;
      MouthObservation seen = last_observation_;
      seen.searched = true;
      return seen;
    }
  }
  FitHints hints = hints_;
  const double reach_adaptation = ReachAdaptation(options_.tip_reach_adaptation, hints_.rest_half_width_px);
  if (reach_adaptation >= 1.0) hints.tip_reach_px.reset();
  const FitResult fit = fitter_.Fit(bgr, colours_, last_, &last_, hints);
  const double scale = fit.lips.half_width_px / reference_half_width_px_;
  const bool plausible = scale > 0.5 && scale < 2.0 && std::isfinite(fit.lips.centre_x_px);
  const bool poor = !plausible || fit.confidence < options_.lost_confidence;
  poor_fits_ = poor ? poor_fits_ + 1 : 0;
  MouthObservation seen{true, fit.lips, fit.measures, fit.confidence};
  seen.searched = searched;
  if (poor) {
    // The fit found no mouth here (a hand, a blur, a turn): this frame is lost, and the
    // next is fitted from the last good fit, not from this one. Carried on from, such fits
    // ran away: on pcavs_00015 (cut as compare.py's crop at 2, 0) a template fitted with
    // confidence 0 opened 2.5 px further on each of seven frames (28 to 57 px, where the
    // mouth opened 4), and those frames were reported as measured. After enough of them,
    // or one far from the mouth's size, the track is lost: search again on the next frame.
    if (poor_fits_ >= options_.lost_after_frames || !plausible) {
      tracking_ = false;
      frames_since_search_ = options_.search_interval_frames;
    }
    seen.ok = false;
    last_observation_ = seen;
    return seen;
  }
  last_ = fit.next;
  // Every frame tracked reads the lower lip's chroma edge afresh (the read checks itself):
  // on GRID's lwbsza no frame is confident enough to teach colours until frame 31.
  if (fit.lower_edge_px) {
    const double rate = BlendRate(options_.lower_edge_adaptation, lower_edge_frames_);
    if (!hints_.lower_edge_px) hints_.lower_edge_px = fit.lower_edge_px;
    *hints_.lower_edge_px += rate * (*fit.lower_edge_px - *hints_.lower_edge_px);
    ++lower_edge_frames_;
  }
  if (fit.confidence >= options_.adapt_confidence) {
    hints_.rest_half_width_px = std::max(hints_.rest_half_width_px, fit.next.half_width_px);
    if (fit.tip_reach_px) {
      const double rate = BlendRate(reach_adaptation, reach_frames_);
      if (!hints_.tip_reach_px) hints_.tip_reach_px = fit.tip_reach_px;
      for (int side = 0; side < 2; ++side) {
        (*hints_.tip_reach_px)[side] += rate * ((*fit.tip_reach_px)[side] - (*hints_.tip_reach_px)[side]);
      }
      ++reach_frames_;
    }
    colours_.Learn(TemplateFitter::SampleColours(bgr, fit.next), options_.colour_adaptation);
  }
  last_observation_ = seen;
  return seen;
}

}  // namespace dvm::tracking
