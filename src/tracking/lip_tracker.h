#pragma once
// Frame-by-frame lip tracking: finds the mouth (face cascade, or a given region), fits the
// lip template to every frame starting from the last one, learns the colour model from
// the first fit and adapts it slowly, and declares the track lost when the fit stops
// looking like lips (then searches again).
//
//   LipTracker tracker(TrackerOptions{});
//   for each BGR frame:  MouthObservation seen = tracker.Track(frame);
//                        if (seen.ok) … seen.measures.opening_px …

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "tracking/lip_colour_model.h"
#include "tracking/lip_template.h"
#include "tracking/mouth_finder.h"
#include "tracking/template_fitter.h"

namespace dvm::tracking {

// A start whose closed lips (both outer heights less the gap) are between the first two
// shares of its width thick, and whose lower lip is at least kThinnestStartLowerLip of it
// at the middle, is shaped as a mouth is. One that is not is taken only when no plausible
// start is confident enough, and only after TrackerOptions::implausible_start_searches
// searches have passed over such starts (MouthObservation::implausible_start).
inline constexpr double kThinnestStartLips = 0.15;
inline constexpr double kThickestStartLips = 0.8;
inline constexpr double kThinnestStartLowerLip = 0.08;

// A template's closed lips (both outer heights less the gap) and its lower lip at the
// middle (outer less inner lower height), as shares of its width; and whether a start so
// shaped is a mouth (the bounds above).
double ClosedLipsShare(const LipTemplate& lips);
double LowerLipShare(const LipTemplate& lips);
bool PlausibleStart(const LipTemplate& lips);

struct TrackerOptions {
  std::optional<cv::Rect> roi;  // search the mouth here instead of below a detected face
  // The detected face box (or `roi`) moved by this before the mouth is searched in it: the
  // starts of an ensemble of tracks (TrackVideoOptions::starts).
  cv::Point start_offset_px{0, 0};
  std::string cascade_path = DefaultFaceCascadePath();
  FitOptions fit;
  double colour_adaptation = 0.03;  // share of a frame's colours blended into the model
  // Share of a confident frame's measured tip reach (FitHints::tip_reach_px) blended into
  // the reach the tips are put at, after a running mean over as many frames as that share
  // allows (0: a running mean over the whole track; 1: each frame's own). What blur and a
  // lip corner's shape hide beyond the lip colour belongs to the camera and the face;
  // measured frame by frame it follows the template's own state (on the photo corpus a
  // resting mouth read up to 1.9 px wider after an "a" than before it, 1.5 px narrower
  // after a "u"). Past mouths 130 px wide the share of each frame's own rises, to 1 from
  // 200 px, as the lips' shape there outweighs the blur (see lip_tracker.cpp).
  double tip_reach_adaptation = 0.05;
  // Share of each tracked frame's lower-lip chroma edge (FitResult::lower_edge_px) blended
  // into the one the reported lower is moved by (FitHints::lower_edge_px), after a running
  // mean over the first frames as above. The shadow under a lower lip belongs to the light
  // and the face; the chroma edge, read on half the rows (4:2:0), is too coarse to follow
  // frame by frame (on GRID's lwbsza the lower's correlation with the landmark net fell
  // from 0.92 to 0.86 when each frame took its own; at 0.05 or 0.3 instead of 0.02 the
  // GRID mean went 0.886 → 0.882 or 0.857).
  double lower_edge_adaptation = 0.02;
  double adapt_confidence = 0.6;    // only frames at least this confident teach colours
  double start_confidence = 0.2;    // a first fit needs this to start tracking
  double lost_confidence = 0.12;    // a fit below this loses its frame (the next is fitted
                                    // from the last good fit)
  int lost_after_frames = 8;        // consecutive such fits that lose the track (search again)
  int search_interval_frames = 5;   // frames between searches while lost
  // Searches (one every search_interval_frames) that pass over a start shaped as no mouth
  // is, before one is taken all the same: the frames stay lost, and TrackVideo tracks them
  // backwards once a start is taken. While the track follows such a start, the mouth is
  // searched for at the same interval, and the first start shaped as one takes over.
  int implausible_start_searches = 6;

  bool IsValid(std::string* why) const;
};

struct MouthObservation {
  bool ok = false;          // false: lost (values are the last fit, not to be trusted)
  LipTemplate lips;
  MouthMeasures measures;
  double confidence = 0.0;  // 0..1
  bool searched = false;    // this frame ran the search for the mouth (face cascade, start)
  // The search started tracking from a fit shaped as no mouth is (lips thinner than
  // kThinnestStartLips of the width or thicker than kThickestStartLips, or a lower lip
  // thinner than kThinnestStartLowerLip), for want of a plausible one: on pale lips, the
  // fit may hold the dark line between them for the lips.
  bool implausible_start = false;
};

class LipTracker {
 public:
  // Searches with this thread's finder for options.cascade_path (MouthFinder::ForThisThread:
  // the trackers made on a thread share the loaded cascade and find a frame's face once,
  // wherever they run).
  explicit LipTracker(TrackerOptions options);

  // Tracks the next frame (CV_8UC3 BGR, frames in order).
  MouthObservation Track(const cv::Mat& bgr);

  const LipColourModel& colours() const { return colours_; }

 private:
  // Whether tracking could start; *plausible: from a start shaped as a mouth is.
  bool Start(const cv::Mat& bgr, bool* plausible);

  TrackerOptions options_;
  MouthFinder finder_;
  TemplateFitter fitter_;
  LipColourModel colours_;
  bool tracking_ = false;
  LipTemplate last_;
  double reference_half_width_px_ = 0.0;
  // What the frames since the start say of the mouth: the widest confident template's
  // half-width (the mouth unrounded) and the tips' reach, adapted (tip_reach_adaptation).
  FitHints hints_;
  int reach_frames_ = 0;  // confident frames whose reach has been blended in
  int lower_edge_frames_ = 0;  // frames whose lower-lip chroma edge has been blended in
  int poor_fits_ = 0;
  bool implausible_track_ = false;  // tracking from a start shaped as no mouth is
  int implausible_searches_ = 0;  // searches since the track was lost that passed over one
  int frames_since_search_ = 0;
  bool searched_ = false;
  MouthObservation last_observation_;
};

}  // namespace dvm::tracking
