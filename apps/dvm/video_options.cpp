#include "video_options.h"

#include "tracking/track_video.h"

namespace dvm::app {

void AddDeinterlaceOption(CLI::App& app, std::string& mode) {
  app.add_option("--deinterlace", mode,
                 "interlaced video (DV, broadcast): 'frames' deinterlaced one frame per frame, "
                 "'fields' one per field (twice the frame rate), 'off' read as stored; "
                 "progressive video is never changed")
      ->check(CLI::IsMember({"frames", "fields", "off"}))
      ->capture_default_str();
}

media::Deinterlace DeinterlaceMode(const std::string& mode) {
  if (mode == "fields") return media::Deinterlace::kFields;
  if (mode == "off") return media::Deinterlace::kOff;
  return media::Deinterlace::kFrames;
}

void AddStartsOption(CLI::App& app, int& starts) {
  app.add_option("--starts", starts,
                 "track from this many starts side by side (the face box moved by 2 px each "
                 "way) and report their mean: steadier where the lips hardly stand out from "
                 "the skin, at as many times the work")
      ->check(CLI::Range(1, tracking::kMaxStarts))
      ->capture_default_str();
}

}  // namespace dvm::app
