#include "video_options.h"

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

}  // namespace dvm::app
