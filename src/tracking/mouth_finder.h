#pragma once
// Finds the mouth to start (or restart) the lip template: OpenCV's frontal-face Haar
// cascade (Debian's opencv-data) gives the face, the mouth is searched in its lower part,
// or in a region the user gives (`--roi`). Inside that region lip pixels stand out by
// their pseudo-hue R/(R+G) (Hulbert & Poggio); the largest such blob near the region's
// centre line gives the first template, and its pixels the first colour samples.
//
//   MouthFinder finder;                                   // loads the cascade
//   std::optional<cv::Rect> face = finder.FindFace(gray);
//   std::optional<MouthStart> start = finder.FindMouth(bgr, finder.MouthRegion(*face));

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "tracking/lip_colour_model.h"
#include "tracking/lip_template.h"

namespace dvm::tracking {

// Where Debian's opencv-data installs the cascade.
std::string DefaultFaceCascadePath();

struct MouthStart {
  LipTemplate lips;        // closed, unrotated, spanning the blob
  ColourSamples samples;   // blob pixels as lips, the region around it as skin
};

// Copies share the loaded cascade and the last face found (FindFace), so a copy is cheap
// and the trackers that hold copies (the starts of one video, TrackVideoOptions::starts)
// find a frame's face once between them; FindFace may be called from several threads at
// once (one cascade runs at a time).
class MouthFinder {
 public:
  // Throws std::runtime_error naming the file when the cascade cannot be loaded.
  explicit MouthFinder(const std::string& cascade_path = DefaultFaceCascadePath());
  // A copy of this thread's finder for the cascade, loaded on the thread's first call (the
  // cascade takes 20 ms to load, as long as tracking 40 GRID frames). Throws as above.
  static MouthFinder ForThisThread(const std::string& cascade_path = DefaultFaceCascadePath());

  // The largest frontal face in an 8-bit gray frame, if any. Asked again of the same
  // pixels (by this finder or a copy), it answers from the last call.
  std::optional<cv::Rect> FindFace(const cv::Mat& gray);
  // The part of a face box where the mouth lies.
  static cv::Rect MouthRegion(const cv::Rect& face, const cv::Size& frame);
  // The mouth inside `region` of a BGR frame, if a lip blob is found there. The blob is
  // seeded by the region's reddest pixels; with `grow`, less red lip pixels that touch it
  // join it (hysteresis), for an upper lip in shadow that the seed leaves out.
  static std::optional<MouthStart> FindMouth(const cv::Mat& bgr, const cv::Rect& region, bool grow = false);
  // Where a frontal face's mouth usually is, for lips too pale or dark to stand out by
  // hue: the template placed by the face's proportions, the pixels inside it as lips and
  // a ring around it as skin (the fit and colour learning take it from there).
  static MouthStart GuessFromFace(const cv::Mat& bgr, const cv::Rect& face);

 private:
  std::optional<cv::Rect> DetectFace(const cv::Mat& gray);

  struct LastFace {
    std::mutex mutex;  // the cascade's and this
    cv::Mat gray;
    std::optional<cv::Rect> face;
  };
  cv::CascadeClassifier cascade_;  // copies share the loaded cascade (cv::Ptr inside)
  std::shared_ptr<LastFace> last_ = std::make_shared<LastFace>();
};

}  // namespace dvm::tracking
