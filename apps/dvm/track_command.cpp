// dvm track INPUT -o track.csv [--overlay overlay.mp4] [--roi x,y,w,h] [--starts N] [--threads N]
//           [--deinterlace M] [--live] [--size WxH] [--fps N]

#include <cstdio>
#include <iostream>
#include <string>

#include "command_main.h"
#include "tracking/lip_tracker.h"
#include "tracking/track_video.h"
#include "video_options.h"

namespace {

dvm::tracking::MouthRegionPx ParseRoi(const std::string& text) {
  dvm::tracking::MouthRegionPx roi;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &roi.x, &roi.y, &roi.width, &roi.height, &tail) != 4) {
    throw dvm::app::UsageError("--roi wants x,y,w,h in pixels, got '" + text + "'");
  }
  return roi;
}

void ParseSize(const std::string& text, dvm::media::FrameSourceOptions* source) {
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &source->capture_width, &source->capture_height, &tail) != 2) {
    throw dvm::app::UsageError("--size wants WxH, got '" + text + "'");
  }
}

}  // namespace

int main(int argc, char** argv) {
  dvm::tracking::TrackVideoOptions options;
  std::string roi_text, size_text, corners = "tip", deinterlace = "frames";
  return dvm::app::RunCommand(
      argc, argv, "track",
      "Track the lips in a video with a deformable lip template: width, opening, upper and "
      "lower (px) per frame, with centre, angle, confidence and status.",
      [&](CLI::App& app) {
        app.add_option("input", options.input,
                       "video file, '-' for standard input (e.g. a y4m stream), a FIFO, or "
                       "v4l2:/dev/videoN for a camera")
            ->required();
        app.add_option("-o,--output", options.track_path, "track CSV to write")->required();
        app.add_option("--overlay", options.overlay_path,
                       "also write an MP4 with the fitted template drawn on every frame");
        app.add_option("--roi", roi_text,
                       "search the mouth in this region (x,y,w,h px) instead of below the "
                       "detected face");
        app.add_option("--corners", corners,
                       "where the mouth corners are: 'tip', the lips' extrapolated tip (as "
                       "dvm render's truth), or 'visible', where the lip colour ends (as "
                       "68-point landmark annotations)")
            ->check(CLI::IsMember({"tip", "visible"}))
            ->capture_default_str();
        dvm::app::AddStartsOption(app, options.starts);
        app.add_option("--threads", options.threads,
                       "run the starts on up to this many threads (the track is the same; "
                       "default one core)")
            ->check(CLI::Range(1, dvm::tracking::kMaxStarts))
            ->capture_default_str();
        dvm::app::AddDeinterlaceOption(app, deinterlace);
        app.add_flag("--live", options.source.live,
                     "process a pipe or FIFO as it comes, dropping frames when behind "
                     "(cameras always are)");
        app.add_option("--size", size_text, "camera capture size WxH")->default_str("640x480");
        app.add_option("--fps", options.source.capture_fps, "camera capture rate")
            ->capture_default_str();
        app.add_flag("!--single-thread-decode,--threaded-decode",
                     options.source.single_threaded_decode,
                     "let the decoder use several threads (default: one)");
      },
      [&] {
        if (!roi_text.empty()) {
          options.roi = ParseRoi(roi_text);
          options.use_roi = true;
        }
        if (!size_text.empty()) ParseSize(size_text, &options.source);
        options.corner_tips = corners == "tip";
        options.source.deinterlace = dvm::app::DeinterlaceMode(deinterlace);
        std::string why;
        if (!options.IsValid(&why)) throw dvm::app::UsageError(why);
        options.keep_frames = false;
        dvm::media::SilenceLibavLog();
        const bool terminal = dvm::app::StderrIsTerminal();
        if (terminal) {
          options.progress = [](const dvm::tracking::TrackProgress& p) {
            std::cerr << "\rtracked " << p.frames << " frames (" << p.lost_frames << " lost)"
                      << std::flush;
          };
        }
        const dvm::tracking::TrackVideoResult result = dvm::tracking::TrackVideo(options);
        if (terminal) std::cerr << "\n";
        for (const std::string& note : dvm::tracking::TrackNotes(options.input, result)) std::cerr << note << "\n";
        if (result.source.frames_damaged > 0 || result.source.frames_dropped > 0 ||
            result.lost_frames > 0 || result.backward_frames > 0 || terminal || result.live) {
          std::cerr << options.input << ": " << result.frames << " frames tracked, "
                    << result.lost_frames << " lost, " << result.source.frames_damaged
                    << " damaged and skipped, " << result.source.frames_dropped << " dropped (live)";
          if (result.backward_frames > 0) {
            std::cerr << "; " << result.backward_frames << " of them tracked backwards from where the mouth was found";
          }
          if (result.live) {
            // What a live user checks against the frame interval: a fitted frame's work,
            // apart from the searches for the mouth (the first frame, and after a loss).
            char work[160];
            std::snprintf(work, sizeof work, "; tracking work %.2f ms a frame on average, a fitted frame's at most "
                          "%.2f ms, a search for the mouth's %.1f ms", result.mean_work_ms, result.max_fit_work_ms,
                          result.max_work_ms);
            std::cerr << work;
          }
          std::cerr << "\n";
        }
        if (result.frames > 0 && result.lost_frames >= result.frames && !options.use_roi) {
          std::cerr << options.input << ": no mouth found on any frame. It is searched below a "
                    << "frontal face, which needs the eyes and chin in view; for a close-up of the "
                    << "mouth give its region with --roi x,y,w,h\n";
        }
      });
}
